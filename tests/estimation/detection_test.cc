#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "estimation/cartesian_force.h"
#include "estimation/contact_detector.h"
#include "estimation/estimate_covariance.h"
#include "problems/errors.h"
#include "problems/kinematics.h"
#include "tests/estimation/test_util.h"

namespace softdob {
namespace {

// These tests are the per-sample threshold test's (contact_detector.h); the change test,
// the default method, has its own (change_test_test.cc).
DetectorOptions ThresholdOptions() {
  DetectorOptions o;
  o.method = DetectionMethod::kThreshold;
  return o;
}


// Chi-square quantiles against published tables (NIST/SEMATECH e-Handbook, 1.3.6.7.4, to
// the 3 decimals printed there) and the CDF/quantile round trip.
TEST(ChiSquare, QuantileMatchesTables) {
  EXPECT_NEAR(ChiSquareQuantile(0.99, 9), 21.666, 1e-3);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 9), 16.919, 1e-3);
  EXPECT_NEAR(ChiSquareQuantile(0.99, 1), 6.635, 1e-3);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 2), 5.991, 1e-3);
  EXPECT_NEAR(ChiSquareQuantile(0.05, 9), 3.325, 1e-3);
  EXPECT_NEAR(ChiSquareQuantile(0.999, 100), 149.449, 1e-3);
  // dof 2: CDF = 1 - e^{-x/2} in closed form.
  for (double x : {0.1, 1.0, 5.0, 30.0}) EXPECT_NEAR(ChiSquareCdf(x, 2), 1 - std::exp(-x / 2), 1e-14);
  for (int dof : {1, 3, 9, 45, 900}) {
    for (double p : {1e-4, 0.025, 0.5, 0.975, 0.9999}) {
      EXPECT_NEAR(ChiSquareCdf(ChiSquareQuantile(p, dof), dof), p, 1e-10) << dof << " " << p;
    }
  }
  // Large dof: Wilson-Hilferty, relative error ~1e-4 at 900 dof.
  const double z = 1.959963984540054, k = 900;
  const double wh = k * std::pow(1 - 2 / (9 * k) + z * std::sqrt(2 / (9 * k)), 3);
  EXPECT_NEAR(ChiSquareQuantile(0.975, 900) / wh, 1.0, 1e-3);
  double lo, hi;
  ChiSquareMeanBand(9, 100, 0.05, &lo, &hi);
  EXPECT_NEAR(lo, ChiSquareQuantile(0.025, 900) / 100, 1e-12);
  EXPECT_LT(lo, 9.0);
  EXPECT_GT(hi, 9.0);
}

// The survival function against closed forms (dof 2: e^{-x/2}; dof 5:
// erfc(sqrt(x/2)) + sqrt(2x/pi) e^{-x/2} (1 + x/3)), relative 1e-12 also deep in the tail
// where 1 - ChiSquareCdf has no digits left (x = 80: 8.39e-16), and 1 - CDF elsewhere.
TEST(ChiSquare, SurvivalKeepsItsTail) {
  const double pi = 3.14159265358979323846;
  for (double x : {0.1, 1.0, 5.0, 30.0, 80.0, 200.0}) {
    const double q2 = std::exp(-x / 2);
    const double q5 = std::erfc(std::sqrt(x / 2)) + std::sqrt(2 * x / pi) * std::exp(-x / 2) * (1 + x / 3);
    EXPECT_NEAR(ChiSquareSurvival(x, 2) / q2, 1.0, 1e-12) << x;
    EXPECT_NEAR(ChiSquareSurvival(x, 5) / q5, 1.0, 1e-12) << x;
  }
  for (int dof : {1, 4, 9, 45}) {
    for (double x : {0.5, 3.0, 9.0, 20.0, 60.0}) {
      EXPECT_NEAR(ChiSquareSurvival(x, dof), 1.0 - ChiSquareCdf(x, dof), 1e-14) << dof << " " << x;
    }
  }
  EXPECT_EQ(ChiSquareSurvival(0.0, 3), 1.0);
  EXPECT_EQ(ChiSquareSurvival(std::numeric_limits<double>::infinity(), 3), 0.0);
}

// The detector's ON threshold for a false-alarm rate alpha is the (1 - alpha) quantile of
// chi-square(nq), and OFF the (1 - release_rate) quantile.
TEST(ContactDetector, ThresholdFollowsChiSquareQuantile) {
  for (int nq : {1, 6, 9}) {
    for (double alpha : {0.001, 0.01, 0.05}) {
      DetectorOptions o = ThresholdOptions();
      o.false_alarm_rate = alpha;
      ContactDetector d(nq, o);
      EXPECT_DOUBLE_EQ(d.on_threshold(), ChiSquareQuantile(1 - alpha, nq));
      EXPECT_DOUBLE_EQ(d.off_threshold(), ChiSquareQuantile(0.5, nq));
    }
  }
  DetectorOptions bad;
  bad.false_alarm_rate = 0.7;
  EXPECT_THROW(ContactDetector(9, bad), InputError);
  bad = DetectorOptions();
  bad.release_rate = 0.001;  // below alpha: OFF above ON
  EXPECT_THROW(ContactDetector(9, bad), InputError);
}

// On independent N(0, Sigma) samples with the true Sigma, the fraction of samples above
// the ON threshold is alpha: 40000 samples, binomial sd sqrt(a (1 - a) / N) = 5e-4 at
// alpha = 1 %; tolerance 4 sd.
TEST(ContactDetector, PerSampleExceedanceRateIsAlphaOnWhiteNoise) {
  const int nq = 9, N = 40000;
  std::mt19937_64 rng(17);
  std::normal_distribution<double> n01;
  Eigen::MatrixXd a(nq, nq);
  for (int i = 0; i < nq * nq; ++i) a(i) = n01(rng);
  const Eigen::MatrixXd cov = 1e-3 * (a * a.transpose() + Eigen::MatrixXd::Identity(nq, nq));
  const Eigen::MatrixXd L = cov.llt().matrixL();
  ContactDetector d(nq, ThresholdOptions());
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(nq);
  Eigen::VectorXd z(nq);
  int above = 0;
  double mean_stat = 0;
  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < nq; ++i) z[i] = n01(rng);
    const DetectorSample s = d.Update(0.01 * k, q, L * z, cov, 0.5);
    above += s.above_on;
    mean_stat += s.statistic / N;
  }
  EXPECT_NEAR(above / double(N), 0.01, 4 * std::sqrt(0.01 * 0.99 / N));
  EXPECT_NEAR(mean_stat, nq, 4 * std::sqrt(2.0 * nq / N));
}

// Event logic on a scripted tau_hat: a 0.1 s blip (shorter than min_duration) is no event;
// a 2 s contact is one event with start, detection (start + min_duration), end (first
// sample of the final run below OFF) and peak; the contact part removes the baseline's
// exp(-gamma t) decay exactly for constant gamma.
TEST(ContactDetector, HysteresisMinimumDurationAndBaseline) {
  const int nq = 2;
  const double h = 0.01, gamma = 0.5;
  DetectorOptions o = ThresholdOptions();
  o.min_duration = 0.2;
  o.min_off_duration = 0.3;
  ContactDetector d(nq, o);
  const Eigen::MatrixXd cov = 0.01 * Eigen::MatrixXd::Identity(nq, nq);  // sd 0.1 N
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(nq);
  const Eigen::Vector2d big(1.0, -0.5), base(0.05, 0.02);
  // tau: baseline decaying from t = 0, a blip on [1, 1.1), a contact on [3, 5).
  auto tau_at = [&](double t) -> Eigen::VectorXd {
    Eigen::VectorXd v = base * std::exp(-gamma * t);
    if (t >= 1.0 - 1e-9 && t < 1.1 - 1e-9) v += big;
    if (t >= 3.0 - 1e-9 && t < 5.0 - 1e-9) v += big * (1 + 0.1 * std::sin(t));
    return v;
  };
  int declared = 0, ended = 0;
  for (int k = 0; k <= 800; ++k) {
    const double t = k * h;
    const DetectorSample s = d.Update(t, q, tau_at(t), cov, gamma);
    declared += s.event_declared;
    ended += s.event_ended;
  }
  d.Finish();
  ASSERT_EQ(d.events().size(), 1u);
  EXPECT_EQ(declared, 1);
  EXPECT_EQ(ended, 1);
  const ContactEvent& e = d.events()[0];
  EXPECT_NEAR(e.t_start, 3.0, 1e-9);
  EXPECT_NEAR(e.t_detect, 3.2, 1e-9);
  EXPECT_NEAR(e.t_end, 5.0, 1e-9);
  EXPECT_FALSE(e.open);
  // Peak of (1 + 0.1 sin t) on [3, 5): at t = 3 (sin 3 = 0.141 > sin t for t in (3, 5)).
  EXPECT_NEAR(e.t_peak, 3.0, 1e-9);
  EXPECT_NEAR(e.t_before, 2.99, 1e-9);
  // Contact part: tau(t_peak) - exp(-gamma (t_peak - t_before)) tau(t_before) = big (1 + 0.1 sin 3).
  EXPECT_TRUE(testing::MatricesNear(e.ContactTau(), big * (1 + 0.1 * std::sin(3.0)), 1e-12));
  EXPECT_NEAR(e.max_tau_norm, e.peak_tau_norm, 1e-12);
}

// Two pushes 3.8 s apart through a first-order observer (tau_hat' = gamma (tau_ext -
// tau_hat), gamma = 0.5, sampled exactly): after the first release tau_hat decays with
// time constant 2 s and is still far above OFF when the second push starts, so without
// the split test the two would be one event. The split test (free decay from the
// least-loaded sample) starts a second event near the second onset, and its contact part
// is the second load's own response.
TEST(ContactDetector, SplitsANewContactInsideADecayingEvent) {
  const int nq = 3;
  const double h = 0.01, gamma = 0.5;
  ContactDetector d(nq, ThresholdOptions());
  const Eigen::MatrixXd cov = 1e-4 * Eigen::MatrixXd::Identity(nq, nq);  // sd 0.01 N
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(nq);
  const Eigen::Vector3d f1(1.0, 0.0, 0.5), f2(0.0, -0.8, 0.3);
  auto load = [&](double t) -> Eigen::Vector3d {
    if (t >= 1.0 && t < 3.0) return f1;
    if (t >= 6.8 && t < 8.8) return f2;
    return Eigen::Vector3d::Zero();
  };
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(nq);
  const double a = std::exp(-gamma * h);
  for (int k = 0; k <= 1600; ++k) {
    const double t = k * h;
    if (k > 0) tau = a * tau + (1 - a) * load(t - h);  // ZOH of the load over the step
    d.Update(t, q, tau, cov, gamma);
  }
  d.Finish();
  ASSERT_EQ(d.events().size(), 2u);
  const ContactEvent& e1 = d.events()[0];
  const ContactEvent& e2 = d.events()[1];
  // tau_hat rises as (1 - e^{-gamma t}) f ~ gamma t f: d2 = 21.7 (0.047 N at sd 0.01 N)
  // after 0.047 / (gamma ||f||) = 0.08 s (f1) and 0.11 s (f2).
  EXPECT_GT(e1.t_start, 1.0);
  EXPECT_LT(e1.t_start, 1.12);
  EXPECT_GT(e2.t_start, 6.8);
  EXPECT_LT(e2.t_start, 6.95);
  EXPECT_LE(e1.t_end, e2.t_start);
  // Contact part at the second peak: (1 - e^{-gamma (t_peak - 6.8)}) f2 up to the sample
  // alignment (one step, 0.5 % of the response).
  const double reached = 1 - std::exp(-gamma * (e2.t_peak - 6.8));
  EXPECT_TRUE(testing::MatricesNear(e2.ContactTau(), reached * f2, 0.01));
}

// A second, larger load rising while a split is pending (gamma = 5: tau_hat passes the
// first event's peak within the split's min_duration): those samples are the new
// contact's, so every event keeps t_start <= t_peak <= t_end (the split once ended the
// first event at its minimum, before a peak it had taken from the second; events.csv then
// had t_peak outside the event, found on the MuJoCo soft arm's random motion).
TEST(ContactDetector, PendingSplitSamplesDoNotBecomeTheOldEventsPeak) {
  const int nq = 3;
  const double h = 0.01, gamma = 5.0;
  ContactDetector d(nq, ThresholdOptions());
  const Eigen::MatrixXd cov = 1e-4 * Eigen::MatrixXd::Identity(nq, nq);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(nq);
  const Eigen::Vector3d f1(1.0, 0.0, 0.5), f2(0.0, -3.0, 0.3);
  auto load = [&](double t) -> Eigen::Vector3d {
    if (t >= 1.0 && t < 2.0) return f1;
    if (t >= 2.4 && t < 4.0) return f2;
    return Eigen::Vector3d::Zero();
  };
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(nq);
  const double a = std::exp(-gamma * h);
  for (int k = 0; k <= 800; ++k) {
    const double t = k * h;
    if (k > 0) tau = a * tau + (1 - a) * load(t - h);
    d.Update(t, q, tau, cov, gamma);
  }
  d.Finish();
  ASSERT_EQ(d.events().size(), 2u);
  for (const ContactEvent& e : d.events()) {
    EXPECT_LE(e.t_start, e.t_peak);
    EXPECT_LE(e.t_peak, e.t_end);
  }
  // The first event's peak is the first load's (before its release at 2 s), the second's
  // the second load's.
  EXPECT_LT(d.events()[0].t_peak, 2.01);
  EXPECT_GT(d.events()[1].t_peak, 2.4);
  EXPECT_NEAR(d.events()[1].peak_tau_norm, f2.norm(), 0.01 * f2.norm());
}


// --- Events that end when the contact ends (issue 18) ------------------------------------
//
// tau_hat simulated from Theorem 1 with Theorem 3's noise, sampled exactly (h = 0.01 s):
// tau_hat = y + n, y' = gamma (tau_ext + b - y) with the load held over each step, n an
// Ornstein-Uhlenbeck process of stationary covariance S = gamma W / 2 (started from its
// stationary law), b the posture's model bias. The detector gets Sigma = S + B (B the
// model-error term, diagonal) and, through the new overload, the noise covariance S.
struct ReleaseSim {
  static constexpr int nq = 6;
  static constexpr double h = 0.01;
  double gamma;
  Eigen::MatrixXd S, Sigma, Ls;
  Eigen::VectorXd y, n, q = Eigen::VectorXd::Zero(nq);
  std::mt19937_64 rng;
  std::normal_distribution<double> n01;
  // noise_sd: sd of S's diagonal at gamma = 2 (W fixed, S grows with gamma); bias_sd: B's.
  ReleaseSim(double g, uint64_t seed, double noise_sd = 0.01, double bias_sd = 0.01)
      : gamma(g), y(Eigen::VectorXd::Zero(nq)), n(nq), rng(seed) {
    std::mt19937_64 shape(5);  // the same W for every seed
    Eigen::MatrixXd a(nq, nq);
    for (int i = 0; i < nq * nq; ++i) a(i) = n01(shape);
    Eigen::MatrixXd W = a * a.transpose() / nq + Eigen::MatrixXd::Identity(nq, nq);
    W *= noise_sd * noise_sd / W.diagonal().mean();  // S = W at gamma = 2
    S = 0.5 * gamma * W;
    Sigma = S + bias_sd * bias_sd * Eigen::MatrixXd::Identity(nq, nq);
    Ls = S.llt().matrixL();
    n = Ls * Gaussian();
  }
  Eigen::VectorXd Gaussian() {
    Eigen::VectorXd z(nq);
    for (int i = 0; i < nq; ++i) z[i] = n01(rng);
    return z;
  }
  // A load of norm `norm` in a random direction.
  Eigen::VectorXd Load(double norm) { return norm * Gaussian().normalized(); }
  // Advances from sample k - 1 to k with load + bias held over the step.
  const Eigen::VectorXd& Tau(int k, const Eigen::VectorXd& load_and_bias) {
    const double a = std::exp(-gamma * h);
    if (k > 0) {
      y = a * y + (1 - a) * load_and_bias;
      n = a * n + std::sqrt(1 - a * a) * (Ls * Gaussian());
    }
    tau = y + n;
    return tau;
  }
  Eigen::VectorXd tau;
};

// Runs a detector over `duration` s of the simulation with the load+bias given by `input`;
// the online end times (the sample at which event_ended was reported) go to ended_at.
struct ReleaseRun {
  std::vector<ContactEvent> events;
  std::vector<double> ended_at;
  long samples = 0, above_on = 0, in_contact = 0;
};
ReleaseRun RunRelease(ReleaseSim* sim, const DetectorOptions& o, double duration,
                      const std::function<Eigen::VectorXd(double)>& input) {
  ContactDetector d(ReleaseSim::nq, o);
  ReleaseRun r;
  for (int k = 0; k * ReleaseSim::h <= duration + 1e-9; ++k) {
    const double t = k * ReleaseSim::h;
    const Eigen::VectorXd& tau = sim->Tau(k, input(t - ReleaseSim::h));
    const DetectorSample s = d.Update(t, sim->q, tau, sim->Sigma, sim->S, sim->gamma);
    if (s.event_ended) r.ended_at.push_back(t);
    r.above_on += s.above_on;
    r.in_contact += s.in_contact;
    ++r.samples;
  }
  d.Finish();
  r.events = d.events();
  return r;
}

std::string DescribeEvents(const ReleaseRun& r) {
  std::string out;
  for (const ContactEvent& e : r.events) {
    out += "\n  event [" + std::to_string(e.t_start) + ", " + std::to_string(e.t_end) +
           "] peak " + std::to_string(e.t_peak) + " end " +
           std::to_string(static_cast<int>(e.end_reason));
  }
  return out;
}

// The events that overlap [t0, t1].
std::vector<const ContactEvent*> Overlapping(const ReleaseRun& r, double t0, double t1) {
  std::vector<const ContactEvent*> out;
  for (const ContactEvent& e : r.events) {
    if (e.t_start <= t1 && e.t_end >= t0) out.push_back(&e);
  }
  return out;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? std::nan("") : v[v.size() / 2];
}

DetectorOptions OldLogic() {
  DetectorOptions o = ThresholdOptions();
  o.end_by_load = false;
  return o;
}

// (1) A push held 1-4 s, then released, 40 seeded pushes per gain (|f| 0.2-1 N in a random
// direction; noise sd 0.005-0.022 N as gamma goes 0.5-10, model-error sd 0.01 N): one
// event per push that ends within 3 / gamma + 0.5 s of the release, both its t_end (what
// the evaluation scores) and the sample at which the end was reported online. The old
// logic's end is reported beside it (the decay of tau_hat below OFF plus min_off_duration).
TEST(ContactDetectorRelease, EventEndsWithinThreeTimeConstantsOfTheRelease) {
  for (double gamma : {0.5, 2.0, 10.0}) {
    std::vector<double> err_new, online_new, err_old;
    int others = 0;
    for (int seed = 0; seed < 40; ++seed) {
      for (const bool old : {false, true}) {
        ReleaseSim sim(gamma, 1000 + seed);
        std::uniform_real_distribution<double> u01;
        const double t_on = 4 / gamma + 1 + u01(sim.rng), t_off = t_on + 1 + 3 * u01(sim.rng);
        const Eigen::VectorXd f = sim.Load(0.2 + 0.8 * u01(sim.rng));
        const Eigen::VectorXd zero = Eigen::VectorXd::Zero(ReleaseSim::nq);
        auto input = [&](double t) { return t >= t_on - 1e-9 && t < t_off - 1e-9 ? f : zero; };
        const ReleaseRun r = RunRelease(&sim, old ? OldLogic() : ThresholdOptions(),
                                        t_off + 8 / gamma + 2, input);
        if (old) {  // the old logic's event that overlaps the push
          for (const ContactEvent& e : r.events) {
            if (e.t_start <= t_off && e.t_end >= t_on) err_old.push_back(e.t_end - t_off);
          }
          continue;
        }
        // One event over the push and none starting in the 5 / gamma after it ends: a split,
        // or an early end followed by a re-detection of the decay (the rest gate failing),
        // would give two. A false alarm before the push (noise) is counted, not failed.
        const std::vector<const ContactEvent*> on = Overlapping(r, t_on, t_off);
        ASSERT_EQ(on.size(), 1u) << "gamma " << gamma << " seed " << seed << DescribeEvents(r);
        const ContactEvent& e = *on[0];
        EXPECT_TRUE(Overlapping(r, e.t_end + 1e-9, e.t_end + 5 / gamma).empty())
            << "gamma " << gamma << " seed " << seed << DescribeEvents(r);
        others += static_cast<int>(r.events.size()) - 1;
        EXPECT_GE(e.t_start, t_on);
        // The target: ends within 3 / gamma + 0.5 s. The old logic fails it at gamma = 0.5
        // for the larger pushes (tau_hat needs ln(SNR) / gamma to fall below OFF).
        EXPECT_LE(e.t_end - t_off, 3 / gamma + 0.5) << "gamma " << gamma << " seed " << seed;
        // The sample at which this event's end was reported.
        const double reported =
            *std::lower_bound(r.ended_at.begin(), r.ended_at.end(), e.t_end - 1e-9);
        EXPECT_LE(reported - t_off, 3 / gamma + 0.5) << "gamma " << gamma << " seed " << seed;
        // Not before the release (a window test that passed with the load still in the
        // window, or a wrong noise weight, would end it early): at most one block early.
        EXPECT_GE(e.t_end - t_off, -0.2 / gamma - ReleaseSim::h) << "gamma " << gamma << " seed " << seed;
        err_new.push_back(e.t_end - t_off);
        online_new.push_back(reported - t_off);
      }
    }
    std::printf("gamma %4.1f: t_end - t_release median %.3f s [min %.3f, max %.3f], reported "
                "online after %.3f s (max %.3f); old logic %.3f s (max %.3f); %d other events\n",
                gamma, Median(err_new), *std::min_element(err_new.begin(), err_new.end()),
                *std::max_element(err_new.begin(), err_new.end()), Median(online_new),
                *std::max_element(online_new.begin(), online_new.end()), Median(err_old),
                *std::max_element(err_old.begin(), err_old.end()), others);
  }
}

// (2) A posture's bias: at t_b the arm moves (no contact) to a posture where the model is
// wrong by b, d2(b; Sigma) = 10 (between OFF 5.35 and ON 16.8 for 6 coordinates, so the
// step itself is no detection but keeps d2 above OFF); tau_hat relaxes to b. A push
// starts 3 / gamma later (tau_hat 95 % of the way: the bias is in the pre-contact level),
// held 2 s; a second push 4 / gamma after the first release, held 2 s. Both pushes are
// separate events, each ending within 3 / gamma + 0.5 s of its release, the second too
// (not open to the end of the log). The old logic keeps the first event open past the
// release (d2 of the bias stays above OFF); 10 seeds per gain (noise sd 0.001-0.0067 N,
// model-error sd 0.02 N: the bias dominates the noise, as on the arm).
TEST(ContactDetectorRelease, PostureBiasNeitherKeepsAnEventOpenNorMasksTheNextContact) {
  for (double gamma : {0.5, 2.0, 10.0}) {
    int old_failures = 0;
    std::vector<double> err;
    for (int seed = 0; seed < 10; ++seed) {
      for (const bool old : {false, true}) {
        ReleaseSim sim(gamma, 2000 + seed, 0.003, 0.02);
        std::uniform_real_distribution<double> u01;
        Eigen::VectorXd b = sim.Load(1.0);
        b *= std::sqrt(10.0 / b.dot(sim.Sigma.llt().solve(b)));
        const Eigen::VectorXd f1 = sim.Load(0.2 + 0.8 * u01(sim.rng));
        const Eigen::VectorXd f2 = sim.Load(0.2 + 0.8 * u01(sim.rng));
        const double t_b = 4 / gamma + 1, t1 = t_b + 3 / gamma, r1 = t1 + 2;
        const double t2 = r1 + 4 / gamma, r2 = t2 + 2;
        auto input = [&](double t) {
          Eigen::VectorXd v = Eigen::VectorXd::Zero(ReleaseSim::nq);
          if (t >= t_b - 1e-9) v += b;
          if (t >= t1 - 1e-9 && t < r1 - 1e-9) v += f1;
          if (t >= t2 - 1e-9 && t < r2 - 1e-9) v += f2;
          return v;
        };
        const ReleaseRun r =
            RunRelease(&sim, old ? OldLogic() : ThresholdOptions(), r2 + 8 / gamma + 2, input);
        const bool ok = r.events.size() == 2 && r.events[0].t_end - r1 <= 3 / gamma + 0.5 &&
                        r.events[1].end_reason != EventEnd::kLogEnd;
        if (old) {
          old_failures += !ok;
          continue;
        }
        // Two events: one would mean the bias kept the first open over the second push
        // (or the second was not detected); three, that the bias or the decay toward it
        // started an event of its own after the release (the rest test not working).
        ASSERT_EQ(r.events.size(), 2u) << "gamma " << gamma << " seed " << seed << DescribeEvents(r);
        const ContactEvent &e1 = r.events[0], &e2 = r.events[1];
        EXPECT_GE(e1.t_start, t1);
        EXPECT_LT(e1.t_start, r1);
        EXPECT_GE(e2.t_start, t2);
        EXPECT_LT(e2.t_start, r2);
        // Ends near the releases: with the baseline at zero instead of the pre-contact
        // level (or the Sigma test instead of the noise test) the first would not end
        // before the second push and the second not at all (kLogEnd).
        for (const auto& [e, release] : {std::pair{&e1, r1}, std::pair{&e2, r2}}) {
          EXPECT_EQ(e->end_reason, EventEnd::kLoad) << "gamma " << gamma << " seed " << seed;
          EXPECT_LE(e->t_end - release, 3 / gamma + 0.5) << "gamma " << gamma << " seed " << seed;
          EXPECT_GE(e->t_end - release, -0.2 / gamma - ReleaseSim::h) << "gamma " << gamma;
          err.push_back(e->t_end - release);
        }
      }
    }
    std::printf("gamma %4.1f, biased posture: t_end - t_release median %.3f s; old logic "
                "failed %d of 10 runs\n", gamma, Median(err), old_failures);
  }
}

// (3) A load held 10 s (|f| 0.2-1 N) at a posture with a bias b ~ N(0, B), 10 seeds per
// gain: one event, which is not reported ended before the release, and whose t_end is at
// the release. A test on the change of tau_hat, or a window test with the wrong
// baseline, would end a held load once tau_hat stopped moving (after ~3 / gamma).
TEST(ContactDetectorRelease, HeldLoadIsOneEventUntilItsRelease) {
  for (double gamma : {0.5, 2.0, 10.0}) {
    int others = 0;
    for (int seed = 0; seed < 10; ++seed) {
      ReleaseSim sim(gamma, 3000 + seed);
      std::uniform_real_distribution<double> u01;
      const Eigen::VectorXd b = 0.01 * sim.Gaussian();
      const Eigen::VectorXd f = sim.Load(0.2 + 0.8 * u01(sim.rng));
      const double t_on = 4 / gamma + 1, t_off = t_on + 10;
      auto input = [&](double t) -> Eigen::VectorXd {
        return t >= t_on - 1e-9 && t < t_off - 1e-9 ? (b + f).eval() : b;
      };
      const ReleaseRun r = RunRelease(&sim, ThresholdOptions(), t_off + 8 / gamma + 2, input);
      // One event over the hold (an early end and a re-detection would give two) ...
      const std::vector<const ContactEvent*> on = Overlapping(r, t_on, t_off);
      ASSERT_EQ(on.size(), 1u) << "gamma " << gamma << " seed " << seed << DescribeEvents(r);
      const ContactEvent& e = *on[0];
      // ... reported ended only after the release (no end of any kind during the hold) ...
      for (double t : r.ended_at) {
        if (t >= e.t_start && t <= e.t_end + 5 / gamma) {
          EXPECT_GE(t, t_off) << "gamma " << gamma << " seed " << seed;
        }
      }
      // ... with t_end at the release.
      EXPECT_GE(e.t_end, t_off - 0.3 / gamma - ReleaseSim::h) << "gamma " << gamma << " seed " << seed;
      EXPECT_LE(e.t_end, t_off + 3 / gamma + 0.5) << "gamma " << gamma << " seed " << seed;
      others += static_cast<int>(r.events.size()) - 1;
    }
    std::printf("gamma %4.1f, held 10 s: %d other (false) events in 10 runs\n", gamma, others);
  }
}

// (4) Contact-free data, old and new logic on the same seeds: (a) Theorem 3's OU noise
// alone with Sigma = S (the detector's model exact); (b) the OU noise plus a bias that
// changes every 10 / gamma s ("postures"), b ~ N(0, B), Sigma = S + B. The raw per-sample
// test is the same (above_on counts equal) and, on (a), at alpha (1 %); the new logic
// declares no more events than the old (an end by load followed by a re-detection of the
// same excursion would add events: the rest test must stop it).
TEST(ContactDetectorRelease, ContactFreeFalseAlarmsDoNotRise) {
  for (double gamma : {0.5, 2.0, 10.0}) {
    for (const bool biased : {false, true}) {
      long events_new = 0, events_old = 0, above_new = 0, above_old = 0, samples = 0;
      long contact_new = 0, contact_old = 0;
      for (int seed = 0; seed < 3; ++seed) {
        for (const bool old : {false, true}) {
          ReleaseSim sim(gamma, 4000 + seed, 0.01, biased ? 0.01 : 0.0);
          if (!biased) sim.Sigma = sim.S;
          const double hold = 10 / gamma;
          std::vector<Eigen::VectorXd> biases;
          for (int i = 0; i < 2000; ++i) biases.push_back((biased ? 0.01 : 0.0) * sim.Gaussian());
          auto input = [&](double t) -> Eigen::VectorXd {
            return biases[std::min<size_t>(static_cast<size_t>(std::max(t, 0.0) / hold), 1999)];
          };
          const ReleaseRun r = RunRelease(&sim, old ? OldLogic() : ThresholdOptions(), 900, input);
          (old ? events_old : events_new) += r.events.size();
          (old ? above_old : above_new) += r.above_on;
          (old ? contact_old : contact_new) += r.in_contact;
          if (!old) samples += r.samples;
        }
      }
      // The raw test is untouched by the event logic (a change to above_on fails this).
      EXPECT_EQ(above_new, above_old);
      const double rate = double(above_new) / samples;
      // (a): 2700 s of OU noise, correlation time 1 / gamma: the rate's sampling error is
      // ~sqrt(alpha / (gamma T)) ~ 0.3 % at gamma = 0.5; tolerance a factor 1.6.
      if (!biased) {
        EXPECT_GT(rate, 0.01 / 1.6) << gamma;
        EXPECT_LT(rate, 0.01 * 1.6) << gamma;
      }
      // No more false events than the old logic, and no more samples in a (false) event.
      EXPECT_LE(events_new, events_old) << "gamma " << gamma << " biased " << biased;
      EXPECT_LE(contact_new, contact_old) << "gamma " << gamma << " biased " << biased;
      std::printf("gamma %4.1f %s: per-sample rate %.4f, events new %ld old %ld, in_contact "
                  "fraction new %.4f old %.4f (%.0f s)\n",
                  gamma, biased ? "OU + posture biases" : "OU noise           ", rate,
                  events_new, events_old, double(contact_new) / samples,
                  double(contact_old) / samples, samples * ReleaseSim::h);
    }
  }
}

// Calibration on synthetic contact-free data with the structure of the observer's output:
// an Ornstein-Uhlenbeck process of Theorem 3's form (tau' = -gamma tau + gamma xi, xi white
// of intensity W: stationary covariance gamma W / 2) plus a constant bias per hold, holds of
// 30 s with u constant. The noise term comes back to the OU covariance and the total
// predicted covariance to the data's second moment.
TEST(EstimateCovariance, CalibrationRecoversTheorem3NoiseAndTotal) {
  const int nq = 2;
  const double h = 0.01, gamma = 0.5, hold = 30.0;
  const int holds = 40, per_hold = static_cast<int>(hold / h);
  const int N = holds * per_hold;
  Eigen::Matrix2d W;
  W << 4e-3, 1e-3, 1e-3, 2e-3;  // [N^2 s]
  const Eigen::Matrix2d S = 0.5 * gamma * W;
  std::mt19937_64 rng(23);
  std::normal_distribution<double> n01;
  Eigen::VectorXd t(N);
  Eigen::MatrixXd u(N, 1), tau(N, nq);
  // Exact OU step: x1 = a x0 + sqrt(1 - a^2) S^{1/2} z.
  const double a = std::exp(-gamma * h);
  const Eigen::Matrix2d Ls = S.llt().matrixL();
  Eigen::Vector2d x = Eigen::Vector2d::Zero(), bias;
  for (int k = 0; k < N; ++k) {
    const int hh = k / per_hold;
    if (k % per_hold == 0) bias = Eigen::Vector2d(0.05 * n01(rng), 0.03 * n01(rng));
    x = a * x + std::sqrt(1 - a * a) * Ls * Eigen::Vector2d(n01(rng), n01(rng));
    t[k] = k * h;
    u(k, 0) = 10.0 * hh;  // a change beyond u_tolerance (1) starts a new hold
    tau.row(k) = (x + bias).transpose();
  }
  const CovarianceCalibration c =
      CalibrateTauCovariance(t, u, tau, Eigen::MatrixXd(N, 0), gamma);
  EXPECT_EQ(c.windows, holds);
  // Noise: ~40 windows x 20 s / (2 / gamma) ~ 200 correlation times: ~10 % sampling error
  // on a variance; tolerance 25 % of the largest entry.
  EXPECT_TRUE(testing::MatricesNear(c.noise_cov, S, 0.25 * S.maxCoeff()));
  EXPECT_TRUE(testing::MatricesNear(c.model.noise_intensity, W, 0.25 * W.maxCoeff()));
  // The predicted variances = those of the data after the settle time (exact by
  // construction when no clipping was needed; the model-error term is diagonal).
  Eigen::MatrixXd total;
  CalcTauCovariance(c.model, gamma, Eigen::VectorXd(), &total);
  // Nothing needs clipping here: diag(M) - diag(Sigma_noise) is the bias variance, ~2.5e-3
  // and 9e-4 N^2, far from 0. So the identity must hold, not only when clipped_trace is 0.
  EXPECT_EQ(c.clipped_trace, 0.0);
  EXPECT_TRUE(testing::MatricesNear(Eigen::VectorXd(total.diagonal()),
                                    Eigen::VectorXd(c.second_moment.diagonal()), 1e-12));
  // Model error ~ the bias covariance diag(0.05^2, 0.03^2) (40 holds: ~22 % sd).
  EXPECT_NEAR(c.model.model_error(0, 0), 0.0025, 0.0015);
  EXPECT_NEAR(c.model.model_error(1, 1), 0.0009, 0.0006);
  std::string err;
  EXPECT_TRUE(c.model.IsValid(&err)) << err;
  // No hold long enough: an InputError, not a silent zero.
  Eigen::MatrixXd u_changing(N, 1);
  for (int k = 0; k < N; ++k) u_changing(k, 0) = k;
  EXPECT_THROW(CalibrateTauCovariance(t, u_changing, tau, Eigen::MatrixXd(N, 0), gamma),
               InputError);
}

// kappa by the tail: the bias of each hold is N(0, v_h I) with v_h spread over two decades,
// and the "GP variance" reported is 2 v_h, so kappa = 0.5 makes the normalised error
// Gaussian (and Sigma_model ~ 0), while a constant Sigma (kappa = 0) has the right second
// moment but a heavy tail. 400 holds (the tail rates are per hold, not per sample; with 200
// the calibration chose kappa = 0.4 and Sigma_model ~5e-4 N^2, and new data then had a
// 0.57 % rate): the chosen kappa is within 0.2 of 0.5, and on HELD-OUT data of the same
// process (new holds, never seen by the calibration) the 1 % rate is within a factor 2 of
// 1 % (for Gaussian biases, noise neglected, the rate is exp(-kappa q99): a factor 2 is
// kappa off by ln 2 / q99 = 0.075).
TEST(EstimateCovariance, KappaMatchesTheTail) {
  const int nq = 2;
  const double h = 0.1, gamma = 0.5, hold = 30.0;
  const int holds = 400, per_hold = static_cast<int>(hold / h);
  const int N = holds * per_hold;
  std::mt19937_64 rng(29);
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> u01;
  Eigen::VectorXd t(N);
  Eigen::MatrixXd u(N, 1), tau(N, nq), gp_var(N, nq);
  const double a = std::exp(-gamma * h);
  Eigen::Vector2d x = Eigen::Vector2d::Zero(), bias;
  double v = 0.0;
  for (int k = 0; k < N; ++k) {
    const int hh = k / per_hold;
    if (k % per_hold == 0) {
      v = 1e-4 * std::pow(100.0, u01(rng));  // 1e-4 .. 1e-2 [N^2]
      bias = std::sqrt(v) * Eigen::Vector2d(n01(rng), n01(rng));
    }
    x = a * x + std::sqrt((1 - a * a) * 1e-5) * Eigen::Vector2d(n01(rng), n01(rng));
    t[k] = k * h;
    u(k, 0) = 10.0 * hh;
    tau.row(k) = (x + bias).transpose();
    gp_var.row(k).setConstant(2.0 * v);
  }
  const CovarianceCalibration c = CalibrateTauCovariance(t, u, tau, gp_var, gamma);
  EXPECT_NEAR(c.model.gp_variance_scale, 0.5, 0.2) << "tail mismatch " << c.tail_mismatch;
  // Held-out: 20000 new holds (seed 31), one sample each, the OU part drawn from its
  // stationary law N(0, 1e-5 I) (the calibration data's samples after the settle time):
  // one sample per hold because a hold's bias is constant, so its samples are one draw of
  // the tail, not many. Binomial sd of a 1 % rate over 20000 holds: 0.07 %; the factor 2
  // leaves room for the calibration's own error (measured: kappa 0.5, Sigma_model 0,
  // held-out rate 1.015 %).
  std::mt19937_64 heldout_rng(31);
  const int heldout_holds = 20000;
  int64_t above = 0;
  Eigen::MatrixXd cov;
  const double q99 = ChiSquareQuantile(0.99, nq);
  for (int k = 0; k < heldout_holds; ++k) {
    const double vh = 1e-4 * std::pow(100.0, u01(heldout_rng));
    const double b0 = n01(heldout_rng), b1 = n01(heldout_rng);
    const double x0 = n01(heldout_rng), x1 = n01(heldout_rng);
    const Eigen::Vector2d b = std::sqrt(vh) * Eigen::Vector2d(b0, b1);
    const Eigen::Vector2d ou = std::sqrt(1e-5) * Eigen::Vector2d(x0, x1);
    CalcTauCovariance(c.model, gamma, Eigen::Vector2d::Constant(2.0 * vh), &cov);
    above += CalcNees(b + ou, cov) > q99;
  }
  const double rate = double(above) / heldout_holds;
  EXPECT_GT(rate, 0.005);
  EXPECT_LT(rate, 0.02);
  // With a constant Sigma (kappa = 0) the same data has a heavy tail: the likelihood
  // criterion is offered as well and gives a valid model.
  CovarianceCalibrationOptions o;
  o.match_tail = false;
  std::string err;
  EXPECT_TRUE(CalibrateTauCovariance(t, u, tau, gp_var, gamma, o).model.IsValid(&err)) << err;
}

// The force covariance through the pseudo-inverse: with Jc of full rank 3 (bent robot,
// segment 3), the mapper's P equals pinv(Jc^T), so Sigma_f = P Sigma P^T.
TEST(EstimateCovariance, ForceCovarianceThroughPseudoInverse) {
  const Model model = testing::PaperModel();
  Eigen::VectorXd q(6);
  q << 0.03, -0.02, 0.05, 0.01, -0.04, 0.03;
  Kinematics kin;
  CalcKinematics(model, q, &kin);
  Eigen::Matrix3Xd jv;
  CalcBodyPoint(model, q, kin, 2, 0.5, &jv);
  const Eigen::MatrixXd jt = jv.transpose();  // 6 x 3
  const Eigen::MatrixXd P = jt.completeOrthogonalDecomposition().pseudoInverse();  // 3 x 6
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(6, 6);
  const Eigen::MatrixXd cov = a * a.transpose() + 0.1 * Eigen::MatrixXd::Identity(6, 6);
  CartesianForceMapper mapper(model);
  const Eigen::Matrix3d got = CalcForceCovariance(&mapper, q, 2, 0.5, cov);
  const Eigen::Matrix3d want = P * cov * P.transpose();
  EXPECT_TRUE(testing::MatricesNear(got, want, 1e-9 * want.norm()));
  EXPECT_NEAR(CalcNees(Eigen::Vector2d(1.0, 2.0), 4.0 * Eigen::Matrix2d::Identity()), 1.25, 1e-15);
}

}  // namespace
}  // namespace softdob
