// The change test (estimation/change_test.h) on the observer's own noise model: tau_hat =
// x + v, x the first-order response to the load (Theorem 1) driven by white noise of
// stationary covariance P = gamma W / 2 (Theorem 3), v white of variance V (the motion
// capture's noise passed straight through). On that model the test's covariance is exact,
// so its statistic, its onset and release times and its calibration can be checked
// against closed forms.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <random>
#include <tuple>

#include "estimation/change_test.h"
#include "estimation/contact_detector.h"
#include "estimation/estimator_io.h"

namespace softdob {
namespace {

constexpr int kNq = 3;
constexpr double kH = 0.01, kGamma = 2.0;

struct Sim {
  Eigen::MatrixXd P = 1e-4 * Eigen::MatrixXd::Identity(kNq, kNq);  // gamma W / 2 [N^2]
  Eigen::VectorXd V = Eigen::VectorXd::Constant(kNq, 2e-5);        // white [N^2]
  std::mt19937_64 rng;
  std::normal_distribution<double> n01{0.0, 1.0};
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kNq);
  explicit Sim(uint64_t seed) : rng(seed) {}
  // tau_hat at the next sample under `load` held over the step.
  Eigen::VectorXd Step(const Eigen::VectorXd& load) {
    const double a = std::exp(-kGamma * kH);
    for (int i = 0; i < kNq; ++i) {
      x[i] = a * x[i] + (1 - a) * load[i] + std::sqrt((1 - a * a) * P(i, i)) * n01(rng);
    }
    Eigen::VectorXd tau = x;
    for (int i = 0; i < kNq; ++i) tau[i] += std::sqrt(V[i]) * n01(rng);
    return tau;
  }
};

DetectorOptions ChangeOptions(const Sim& sim) {
  DetectorOptions o;
  o.method = DetectionMethod::kChange;
  o.white_noise = sim.V;
  o.motion_settle = 0.0;
  return o;
}

// Runs the detector for `seconds` with load(t); returns the events.
std::vector<ContactEvent> RunDetector(Sim* sim, const DetectorOptions& o, double seconds,
                              const std::function<Eigen::VectorXd(double)>& load) {
  ContactDetector d(kNq, o);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(kNq);
  for (int k = 0; k * kH < seconds; ++k) {
    const double t = k * kH;
    d.Update(t, q, sim->Step(load(t)), sim->P, sim->P, kGamma);
  }
  d.Finish();
  return d.events();
}

// A load held from 10 s to 13 s whose 0.2 s window gives z = 27 against the union bound's
// threshold 20 (the window's covariance: 5e-4 from x, 2.7e-4 from v, 5e-5 from the
// reference, per coordinate): one event whose onset (the GLR's change time) and end (the CUSUM's) lie within a
// block or two of the truth, detected within the shortest window. Wrong sums or a
// covariance that ignores the white part would give false events before 10 s or miss the
// timing.
TEST(ChangeTest, FindsTheOnsetAndTheReleaseOfAHeldLoad) {
  Sim sim(7);
  DetectorOptions o = ChangeOptions(sim);
  const Eigen::Vector3d f(0.12, -0.075, 0.045);
  const std::vector<ContactEvent> e =
      RunDetector(&sim, o, 20.0, [&](double t) { return (t >= 10.0 && t < 13.0 ? f : Eigen::Vector3d::Zero()).eval(); });
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NEAR(e[0].t_start, 10.0, 0.1);
  EXPECT_GT(e[0].t_detect, 10.0);
  EXPECT_LT(e[0].t_detect, 10.25);  // the 0.2 s window, one block late at most
  EXPECT_NEAR(e[0].t_end, 13.0, 0.1);
  EXPECT_FALSE(e[0].open);
  EXPECT_EQ(e[0].end_reason, EventEnd::kLoad);
  EXPECT_GE(e[0].t_peak, e[0].t_start);
  EXPECT_LE(e[0].t_peak, e[0].t_end);
  EXPECT_DOUBLE_EQ(e[0].t_hold_end, e[0].t_end);
}

// Without the white-noise term the 0.2 s windows' covariance is several times too small
// (the load's inversion amplifies v by 1 / (1 - a)): on pure noise the test then fires
// many times a minute; with it, at most about its union bound.
TEST(ChangeTest, TheWhiteNoiseTermKeepsPureNoiseQuiet) {
  Sim with(11), without(11);
  const auto zero = [](double) { return Eigen::Vector3d::Zero().eval(); };
  DetectorOptions o = ChangeOptions(with);
  const double minutes = 10.0;
  const size_t quiet = RunDetector(&with, o, 60.0 * minutes, zero).size();
  o.white_noise.resize(0);
  const size_t loud = RunDetector(&without, o, 60.0 * minutes, zero).size();
  // The union bound allows 1 per minute (the windows overlap: fewer in fact).
  RecordProperty("quiet", static_cast<int>(quiet));
  RecordProperty("loud", static_cast<int>(loud));
  EXPECT_LE(quiet, minutes);
  EXPECT_GT(loud, 4 * minutes);
}

// Calibrated on 10 minutes of noise for 3 events per minute, the thresholds hold on 20
// other minutes within a factor 2 (the rule the claims enforce).
TEST(ChangeTest, ACalibratedThresholdHoldsItsRateOnNewData) {
  Sim cal(21), eval(22);
  DetectorOptions o = ChangeOptions(cal);
  DetectorTrace trace;
  const int n = static_cast<int>(600.0 / kH);
  trace.q.setZero(n, kNq);
  trace.u.setZero(n, 0);
  trace.tau_hat.resize(n, kNq);
  trace.noise_intensity = 2.0 * cal.P / kGamma;
  for (int k = 0; k < n; ++k) {
    trace.t.push_back(k * kH);
    trace.gamma.push_back(kGamma);
    trace.tau_hat.row(k) = cal.Step(Eigen::Vector3d::Zero()).transpose();
    trace.cov.push_back(cal.P);
  }
  const ChangeCalibration c = CalibrateChangeThreshold(trace, o, 5.0, 24);
  EXPECT_NEAR(c.minutes, 595.0 / 60.0, 0.01);
  EXPECT_EQ(c.motion_minutes, 0.0);
  // The white noise is recovered from the second differences (median-based: within 10 %).
  for (int i = 0; i < kNq; ++i) EXPECT_NEAR(c.white_noise[i], cal.V[i], 0.1 * cal.V[i]);
  const double rate = 3.0;
  o.change_threshold = c.ThresholdFor(rate).first;
  o.white_noise = c.white_noise;
  o.load_model = c.load_model;
  const double minutes = 20.0;
  const double measured =
      RunDetector(&eval, o, 60.0 * minutes, [](double) { return Eigen::Vector3d::Zero().eval(); }).size() / minutes;
  EXPECT_GT(measured, rate / 2.0);
  EXPECT_LT(measured, rate * 2.0);
}

// ThresholdFor on hand-made counts: interpolation inside the counted range, the exponential
// tail below one event, and each regime from its own counts.
TEST(ChangeTest, ThresholdForInterpolatesCountsAndExtrapolatesTheirTail) {
  ChangeCalibration c;
  c.thresholds = {10, 20, 30, 40, 50};
  c.counts = {5, 40, 20, 10, 0};  // merged below the peak at 20
  c.motion_counts = {60, 60, 60, 30, 10};
  c.minutes = 10.0;
  c.motion_minutes = 10.0;
  bool extrapolated = true;
  // Rest: 2 per minute = 20 events, exactly the count at 30.
  auto [rest, motion] = c.ThresholdFor(2.0, &extrapolated);
  EXPECT_NEAR(rest, 30.0, 1e-9);
  // Motion: 20 events over 10 min lie between 30 (at 40) and 10 (at 50).
  EXPECT_GT(motion, 40.0);
  EXPECT_LT(motion, 50.0);
  EXPECT_FALSE(extrapolated);
  // 0.01 per minute at rest (0.1 events): beyond the counted 40, by the fitted tail.
  std::tie(rest, motion) = c.ThresholdFor(0.01, &extrapolated);
  EXPECT_TRUE(extrapolated);
  EXPECT_GT(rest, 40.0);
  EXPECT_GT(motion, 50.0);
}

// The load model's fit: the mean excess per coordinate, clipped at 0.
TEST(ChangeTest, FitLoadModelIsTheMeanExcessClippedAtZero) {
  std::vector<Eigen::VectorXd> rows;
  for (int r = 0; r < 400; ++r) {
    Eigen::VectorXd excess(2);
    excess[0] = 2.0 + (r % 2 ? 1.0 : -1.0);
    excess[1] = -3.0 + (r % 2 ? 1.0 : -1.0);  // noise larger than predicted: no negative variance
    rows.push_back(excess);
  }
  const Eigen::MatrixXd m = FitLoadModel(rows, 2);
  EXPECT_NEAR(m(0, 0), 2.0, 1e-9);
  EXPECT_EQ(m(1, 0), 0.0);
  EXPECT_EQ(FitLoadModel({rows.begin(), rows.begin() + 5}, 2).norm(), 0.0);  // under 10 rows
}

// covariance.json keeps the calibration: written and read back, the same counts.
TEST(ChangeTest, CovarianceFileKeepsTheCalibration) {
  TauCovarianceModel m;
  m.gamma = 2.0;
  m.noise_intensity = 1e-4 * Eigen::MatrixXd::Identity(kNq, kNq);
  m.model_error = 1e-5 * Eigen::MatrixXd::Identity(kNq, kNq);
  m.change.thresholds = {10, 20};
  m.change.counts = {3, 1};
  m.change.motion_counts = {5, 2};
  m.change.minutes = 4.0;
  m.change.motion_minutes = 1.5;
  m.change.white_noise = Eigen::Vector3d(1e-5, 2e-5, 3e-5);
  m.change.load_model = Eigen::MatrixXd::Constant(kNq, 1, 0.5);
  m.change.inputs = 6;
  const std::string path = ::testing::TempDir() + "/change_cov.json";
  {
    std::ofstream out(path);
    out << FormatCovarianceJson(m);
  }
  const TauCovarianceModel r = ReadCovarianceFile(path, kNq);
  EXPECT_EQ(r.change.counts, m.change.counts);
  EXPECT_EQ(r.change.motion_counts, m.change.motion_counts);
  EXPECT_EQ(r.change.thresholds, m.change.thresholds);
  EXPECT_EQ(r.change.minutes, 4.0);
  EXPECT_EQ(r.change.motion_minutes, 1.5);
  EXPECT_TRUE(r.change.white_noise.isApprox(m.change.white_noise));
  EXPECT_TRUE(r.change.load_model.isApprox(m.change.load_model));
  EXPECT_EQ(r.change.inputs, 6);
  EXPECT_TRUE(r.change.Matches(DetectorOptions()) == m.change.Matches(DetectorOptions()));
}

}  // namespace
}  // namespace softdob
