// The sandwich standard errors and the consistency check (identify.h 3b and 4), on logs of
// model (2) itself for one segment of the paper's robot (OneSegmentModel: 2 coordinates,
// cheap enough to repeat fits): with white noise the sandwich agrees with the classic
// error; with low-pass filtered noise the classic one under-reports the spread of seeded
// repeats and the sandwich does not; the flag fires on a log of two different arms
// concatenated and not on a log of one arm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "identification/identify.h"
#include "model_two_logs.h"

namespace softdob {
namespace {

constexpr double kNoise = 1e-4;  // [m] posture noise per sample

// 30 random steps held 1 s (30 s, 31 windows of ~5 time constants D / K ~ 0.1 s each).
const SimulationLog& StepLog() {
  static const SimulationLog log = test::IntegrateModelTwo(
      test::OneSegmentModel(0.1), test::AlternatingSteps(30, 2, 0.015, 3), 1.0, 16);
  return log;
}

// The damping stage alone on the true stiffness, from D = 0.5 I.
IdentificationResult FitDamping(const IdentLog& log) {
  IdentificationResult r;
  r.model = test::OneSegmentModel(0.1);
  r.model.damping = 0.5 * Eigen::MatrixXd::Identity(2, 2);
  IdentificationOptions o;
  IdentifyDamping({log}, o, &r);
  CHECK_EQ(r.parameters.size(), 2u);
  return r;
}

// White noise and a true model: the two standard errors estimate the same thing, so their
// ratio is 1 up to the sandwich's own sampling error. With G = 30 windows that inform each
// damping alike (alternating steps), the sandwich's variance has a relative standard
// deviation of about sqrt(2 / G) = 0.26, its standard error half that, 0.13: each ratio
// within [0.6, 1.5] is about 3 of those (measured 0.78..1.21 over 3 seeds x 2 dampings),
// their mean within [0.85, 1.2] about 3 of its 0.05.
TEST(SandwichStandardErrors, AgreeWithClassicOnWhiteNoise) {
  double sum = 0;
  int n = 0;
  for (int seed = 1; seed <= 3; ++seed) {
    const IdentificationResult r = FitDamping(test::ToIdentLog(StepLog(), kNoise, seed));
    EXPECT_EQ(r.stages.back().sandwich_groups, 30);
    for (const auto& p : r.parameters) {
      const double ratio = p.std_error_sandwich / p.std_error;
      std::cout << p.name << " seed " << seed << ": classic " << p.std_error << ", sandwich "
                << p.std_error_sandwich << ", ratio " << ratio << "\n";
      EXPECT_GT(ratio, 0.6) << p.name << " seed " << seed;
      EXPECT_LT(ratio, 1.5) << p.name << " seed " << seed;
      sum += ratio;
      ++n;
    }
  }
  EXPECT_GT(sum / n, 0.85);
  EXPECT_LT(sum / n, 1.2);
}

// The statics stage's sandwich (one group per rest phase) on the same log: 30 holds give
// 30 rest phases (dwell 0.3 s, the last 0.5 - 0.7 s of each hold), white noise, so the
// ratio to the classic error is 1 up to the sandwich's sampling error, the same bands as
// above (measured 0.95..1.06: both errors come from the same 60 residuals, which
// correlates them).
TEST(SandwichStandardErrors, StaticsAgreeWithClassicOnWhiteNoise) {
  Model init = test::OneSegmentModel(0.1);
  init.stiffness = 3.0 * Eigen::MatrixXd::Identity(2, 2);
  IdentificationOptions o;
  o.rest.q_threshold = 1e-3;
  o.rest.dwell = 0.3;
  o.transients = false;
  double sum = 0;
  int n = 0;
  for (int seed = 1; seed <= 3; ++seed) {
    const IdentificationResult r =
        IdentifyStatics(init, {test::ToIdentLog(StepLog(), kNoise, seed)}, o);
    EXPECT_EQ(r.stages[0].sandwich_groups, static_cast<int>(r.rest_phases.size()));
    EXPECT_GE(r.rest_phases.size(), 29u);
    for (const auto& p : r.parameters) {
      const double ratio = p.std_error_sandwich / p.std_error;
      std::cout << p.name << " seed " << seed << ": classic " << p.std_error << ", sandwich "
                << p.std_error_sandwich << ", ratio " << ratio << "\n";
      EXPECT_GT(ratio, 0.6) << p.name << " seed " << seed;
      EXPECT_LT(ratio, 1.5) << p.name << " seed " << seed;
      sum += ratio;
      ++n;
    }
  }
  EXPECT_GT(sum / n, 0.85);
  EXPECT_LT(sum / n, 1.2);
}

// Low-pass filtered posture noise (AR(1), pole 0.9: a correlation time of 10 samples, 0.1
// s, against windows of ~1 s), seeded repeats of the same log: the classic error assumes
// independent samples and under-reports the repeats' spread (by ~3x: 3.3 and 3.0 measured
// over 40 repeats), the sandwich does not (spread / sandwich 1.10 and 0.97 over 40).
// 12 repeats (3 under ASan, where only the code paths matter): their spread is uncertain by
// ~1 / sqrt(2 x 11) = 21 %, so spread / sandwich within [0.5, 2] is over 3 of those from
// 1, and spread / classic > 1.8 over 2 below the 3 measured. The mean sandwich error over
// twice the mean classic one tells the same without the repeats' noise (3.1 measured).
TEST(SandwichStandardErrors, CoverTheSpreadUnderCorrelatedNoise) {
#if defined(__SANITIZE_ADDRESS__)
  const int repeats = 3;
#else
  const int repeats = 12;
#endif
  std::vector<Eigen::Vector2d> est, classic, sandwich;
  for (int seed = 1; seed <= repeats; ++seed) {
    const IdentificationResult r =
        FitDamping(test::ToIdentLog(StepLog(), kNoise, 100 + seed, 0.9));
    Eigen::Vector2d e, c, s;
    for (int i = 0; i < 2; ++i) {
      e[i] = r.parameters[i].value;
      c[i] = r.parameters[i].std_error;
      s[i] = r.parameters[i].std_error_sandwich;
    }
    est.push_back(e);
    classic.push_back(c);
    sandwich.push_back(s);
  }
  for (int i = 0; i < 2; ++i) {
    double mean = 0, mc = 0, ms = 0;
    for (int k = 0; k < repeats; ++k) {
      mean += est[k][i] / repeats;
      mc += classic[k][i] / repeats;
      ms += sandwich[k][i] / repeats;
    }
    double var = 0;
    for (int k = 0; k < repeats; ++k) var += std::pow(est[k][i] - mean, 2) / (repeats - 1);
    const double spread = std::sqrt(var);
    std::cout << "d" << i << ": spread " << spread << ", mean classic " << mc
              << ", mean sandwich " << ms << ", spread/classic " << spread / mc
              << ", spread/sandwich " << spread / ms << "\n";
    EXPECT_GT(ms / mc, 2.0) << i;
    if (repeats < 12) continue;
    EXPECT_GT(spread / mc, 1.8) << i;
    EXPECT_GT(spread / ms, 0.5) << i;
    EXPECT_LT(spread / ms, 2.0) << i;
  }
}

// b's samples after a's (b's times shifted to follow a's by one sample interval).
IdentLog Concatenate(const IdentLog& a, const IdentLog& b) {
  IdentLog c;
  c.name = "concatenated";
  const int na = a.samples(), nb = b.samples();
  c.t.resize(na + nb);
  c.t.head(na) = a.t;
  c.t.tail(nb) = b.t.array() - b.t[0] + a.t[na - 1] + (a.t[1] - a.t[0]);
  c.q.resize(na + nb, a.q.cols());
  c.q << a.q, b.q;
  c.u.resize(na + nb, a.u.cols());
  c.u << a.u, b.u;
  return c;
}

// One log of 16 alternating steps (1.5 s each) of arm A followed by the same of arm B,
// whose damping is 1.3 x A's (the same stiffness): the whole identification with the
// consistency check (the log cut in halves at the junction) flags both dampings and
// neither stiffness. The same with arm A twice (other noise) flags nothing. Measured:
// Q ~ 1e5 for the dampings of the two arms (their standard errors are ~5e-4 relative),
// Q <= 0.26 for every other parameter (chi-square with 1 dof: 9 is its 3-sigma point).
// With 1 s holds and 1.5 x the damping, arm B's slower settling biased its rest phases:
// Q = 5.7 for a stiffness (so the holds are long enough to settle here).
TEST(Consistency, FlagsTwoArmsInOneLogNotOneArm) {
  const Model a = test::OneSegmentModel(0.1);
  Model b = a;
  b.damping *= 1.3;
  const std::vector<Eigen::VectorXd> steps = test::AlternatingSteps(16, 2, 0.015, 5);
  const SimulationLog la = test::IntegrateModelTwo(a, steps, 1.5, 16);
  const SimulationLog lb = test::IntegrateModelTwo(b, steps, 1.5, 16);
  Model init = a;
  init.stiffness = 3.0 * Eigen::MatrixXd::Identity(2, 2);
  init.damping = 0.5 * Eigen::MatrixXd::Identity(2, 2);
  IdentificationOptions o;
  o.rest.q_threshold = 1e-3;
  o.rest.dwell = 0.3;
  o.check_consistency = true;
  for (bool two_arms : {false, true}) {
    SCOPED_TRACE(two_arms);
    const IdentLog log = Concatenate(test::ToIdentLog(la, kNoise, 1),
                                     test::ToIdentLog(two_arms ? lb : la, kNoise, 2));
    const IdentificationResult r = Identify(init, {log}, o);
    ASSERT_EQ(r.parameters.size(), 4u);
    EXPECT_NE(r.consistency_groups.find("halves"), std::string::npos) << r.consistency_groups;
    int warned = 0;
    for (const auto& w : r.warnings) warned += w.find("disagree far beyond") != std::string::npos;
    for (const auto& p : r.parameters) {
      std::cout << (two_arms ? "two arms: " : "one arm: ") << p.name << " = " << p.value
                << ", halves " << p.group_values[0] << " +- " << p.group_std_errors[0] << " and "
                << p.group_values[1] << " +- " << p.group_std_errors[1] << ", Q "
                << p.consistency_statistic << "\n";
      ASSERT_TRUE(std::isfinite(p.consistency_statistic)) << p.name;
      EXPECT_EQ(p.consistency_threshold, 9.0);  // 1 dof
      const bool damping = p.name.rfind("damping", 0) == 0;
      EXPECT_EQ(p.inconsistent, two_arms && damping) << p.name;
    }
    EXPECT_EQ(warned, two_arms ? 2 : 0);
  }
}

}  // namespace
}  // namespace softdob
