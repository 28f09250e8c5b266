// ContactLoadTracker (estimation/contact_load.h): the observer's lag inverted exactly, the
// plateau against the baseline, the noise covariance it reports against a Monte Carlo of
// Theorem 3's noise, the ring's limits and the options' validation.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "estimation/contact_load.h"
#include "tests/test_matchers.h"

namespace softdob {
namespace {

constexpr double kH = 0.01;     // [s] sample period
constexpr double kGamma = 0.5;  // [1/s] observer gain

// A first-order observer's output on a load L(t) + b: tau_hat_k = a tau_hat_{k-1} +
// (1 - a) (L(t_k) + b), a = exp(-gamma h), from tau_hat_0 = L(0) + b (settled), with the
// samples t_k = k h pushed into `tracker` (postures q(t_k)).
struct Trace {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> q;
};
template <typename Load, typename Posture>
Trace Simulate(int samples, double gamma, Load load, Posture posture, ContactLoadTracker* tracker,
             const std::vector<Eigen::VectorXd>* noise = nullptr) {
  const double a = std::exp(-gamma * kH);
  Trace run;
  Eigen::VectorXd tau_hat;
  for (int k = 0; k < samples; ++k) {
    const double t = k * kH;
    const Eigen::VectorXd in = load(t);
    tau_hat = k == 0 ? in : Eigen::VectorXd(a * tau_hat + (1.0 - a) * in);
    const Eigen::VectorXd out = noise ? Eigen::VectorXd(tau_hat + (*noise)[k]) : tau_hat;
    run.t.push_back(t);
    run.q.push_back(posture(t));
    tracker->Push(t, run.q.back(), out, gamma);
  }
  return run;
}

// Indices of the samples with t in [lo, hi] among the last `kept`.
std::vector<int> InWindow(const Trace& run, double lo, double hi, int kept) {
  std::vector<int> out;
  const int n = static_cast<int>(run.t.size());
  for (int k = std::max(0, n - kept); k < n; ++k) {
    if (run.t[k] >= lo && run.t[k] <= hi) out.push_back(k);
  }
  return out;
}

Eigen::VectorXd Mean(const std::vector<Eigen::VectorXd>& v, const std::vector<int>& idx) {
  Eigen::VectorXd m = Eigen::VectorXd::Zero(v[0].size());
  for (int k : idx) m += v[k];
  return m / static_cast<double>(idx.size());
}

// g = (1 + a) / (1 - a) gamma / 2: the inverted output's white-noise variance per unit W.
double NoiseGain(double gamma) {
  const double a = std::exp(-gamma * kH);
  return (1.0 + a) / (1.0 - a) * 0.5 * gamma;
}

Eigen::MatrixXd Intensity() {  // W [N^2 s], correlated
  Eigen::MatrixXd w(3, 3);
  w << 4.0, 1.0, 0.5, 1.0, 2.0, -0.3, 0.5, -0.3, 1.0;
  return 1e-4 * w;
}

// (a) Exact inversion: a step load L1 at t_on = 6.003 s on a bias b, the event
// [t_on + 0.3, t_on + 3]. The inverted output is L(t_k) + b at every sample after the first
// (the inversion is the observer's step undone), so the plateau mean is L1 + b and the
// baseline's b: tau = L1 up to rounding, which the division by 1 - a = 5e-3 amplifies to
// ~1e-13 relative; checked at 1e-9. The windows' ends are 3 ms off the sample grid, so
// which samples they hold is not a rounding question: the plateau [7.653, 8.733] s holds
// 108 samples, the baseline (2 / gamma = 4 s ending 0.5 / gamma = 1 s before t_start)
// [1.303, 5.303] s 400. q is the plain mean of the plateau's postures (to 1e-15 m).
TEST(ContactLoad, InvertsTheObserverExactly) {
  const double t_on = 6.003;
  Eigen::VectorXd l1(3), b(3), q0(3);
  l1 << 0.3, -0.2, 0.5;
  b << 0.05, 0.02, -0.04;
  q0 << 0.004, -0.002, 0.001;
  auto load = [&](double t) -> Eigen::VectorXd { return t >= t_on ? Eigen::VectorXd(l1 + b) : b; };
  auto posture = [&](double t) -> Eigen::VectorXd {
    const Eigen::Vector3d wave(std::sin(0.7 * t), std::cos(1.3 * t), std::sin(2.1 * t + 1));
    return q0 + 0.001 * wave;
  };
  ContactLoadTracker tracker(3, ContactLoadOptions{});
  const Trace run = Simulate(1001, kGamma, load, posture, &tracker);
  const double t_start = t_on + 0.3, t_end = t_on + 3.0;
  const ContactLoad r =
      tracker.Load(t_start, t_end, -std::numeric_limits<double>::infinity(), Intensity());
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.has_baseline);
  EXPECT_LT((r.tau - l1).norm(), 1e-9 * l1.norm()) << r.tau.transpose();
  EXPECT_NEAR(r.t_from, t_start + 0.5 * 2.7, 1e-12);
  EXPECT_NEAR(r.t_to, t_start + 0.9 * 2.7, 1e-12);
  EXPECT_NEAR(r.base_to, t_start - 0.5 / kGamma, 1e-12);
  EXPECT_NEAR(r.base_from, t_start - 2.5 / kGamma, 1e-12);
  const std::vector<int> plateau = InWindow(run, 7.653, 8.733, 1001);
  EXPECT_EQ(r.samples, 108);
  EXPECT_EQ(r.samples, static_cast<int>(plateau.size()));
  EXPECT_EQ(r.base_samples, 400);
  EXPECT_TRUE(testing::MatricesNear(r.q, Mean(run.q, plateau), 1e-15));
  // W (g / n_p + g / n_b): the plateau's and the baseline's means of white noise.
  const Eigen::MatrixXd cov = NoiseGain(kGamma) * (1.0 / 108 + 1.0 / 400) * Intensity();
  EXPECT_TRUE(testing::MatricesNear(r.noise_cov, cov, 1e-12 * Intensity().norm()));
  // A previous event's end cuts the baseline: [3.0005, 5.303] s, 230 samples.
  const ContactLoad cut = tracker.Load(t_start, t_end, 3.0005, Intensity());
  EXPECT_EQ(cut.base_from, 3.0005);
  EXPECT_EQ(cut.base_samples, 230);
  EXPECT_LT((cut.tau - l1).norm(), 1e-9 * l1.norm());
}

// (b) The reported noise covariance against Theorem 3's noise: tau_hat carries AR(1) noise
// n_k = a n_{k-1} + e_k, e_k ~ N(0, (1 - a^2) gamma W / 2) (stationary variance gamma W / 2),
// no load. With baseline_window = 0.55 / gamma the baseline (110 samples) weighs as much
// as the plateau (108 samples), so a covariance that dropped either term is off by ~2x.
// 2000 independent runs: a sample variance's relative sd is sqrt(2 / 1999) = 3.2 %, so the
// diagonal is checked at 12 % (3.8 sd); an off-diagonal entry normalised by
// sqrt(C_ii C_jj) has sd sqrt((1 + rho^2) / 2000) <= 0.032, checked at 0.1; the mean is 0
// within 4 sd, 4 sqrt(C_ii / 2000).
TEST(ContactLoad, NoiseCovarianceMatchesMonteCarlo) {
  ContactLoadOptions o;
  o.baseline_window = 0.55;
  const int runs = 2000, samples = 572;
  const double a = std::exp(-kGamma * kH);
  const Eigen::MatrixXd w = Intensity();
  const Eigen::MatrixXd l_e = Eigen::LLT<Eigen::MatrixXd>((1.0 - a * a) * kGamma * w / 2).matrixL();
  const Eigen::MatrixXd l_0 = Eigen::LLT<Eigen::MatrixXd>(kGamma * w / 2).matrixL();
  std::mt19937_64 rng(99);
  std::normal_distribution<double> n01;
  auto normal3 = [&] { return Eigen::Vector3d(n01(rng), n01(rng), n01(rng)); };
  auto zero = [](double) -> Eigen::VectorXd { return Eigen::VectorXd::Zero(3); };
  Eigen::MatrixXd taus(3, runs);
  Eigen::MatrixXd reported;
  ContactLoadTracker tracker(3, o);
  std::vector<Eigen::VectorXd> noise(samples);
  for (int r = 0; r < runs; ++r) {
    noise[0] = l_0 * normal3();
    for (int k = 1; k < samples; ++k) noise[k] = a * noise[k - 1] + l_e * normal3();
    tracker.Reset();
    Simulate(samples, kGamma, zero, zero, &tracker, &noise);
    const ContactLoad load = tracker.Load(3.003, 5.703, -1.0, w);
    ASSERT_EQ(load.samples, 108);
    ASSERT_EQ(load.base_samples, 110);
    taus.col(r) = load.tau;
    if (r == 0) reported = load.noise_cov;
  }
  const Eigen::VectorXd mean = taus.rowwise().mean();
  const Eigen::MatrixXd centred = taus.colwise() - mean;
  const Eigen::MatrixXd sample = centred * centred.transpose() / (runs - 1);
  std::printf("sample/reported diagonal: %.4f %.4f %.4f\n", sample(0, 0) / reported(0, 0),
              sample(1, 1) / reported(1, 1), sample(2, 2) / reported(2, 2));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(sample(i, i) / reported(i, i), 1.0, 0.12) << i;
    EXPECT_LT(std::abs(mean[i]), 4.0 * std::sqrt(reported(i, i) / runs)) << i;
    for (int j = 0; j < i; ++j) {
      const double scale = std::sqrt(reported(i, i) * reported(j, j));
      EXPECT_NEAR((sample(i, j) - reported(i, j)) / scale, 0.0, 0.1) << i << "," << j;
    }
  }
}

// (c) The ring: capacity 64 and 200 samples keep t in [1.36, 1.99] s. The inverted output
// is v_k = (k, -2k, k / 2) / 100 exactly (to ~1e-13, checked at 1e-10).
class ContactLoadRing : public ::testing::Test {
 protected:
  static Eigen::VectorXd V(double t) {
    const double k = std::round(t / kH);
    return Eigen::Vector3d(k, -2.0 * k, 0.5 * k) / 100.0;
  }
  Trace Fill(double gamma, ContactLoadTracker* tracker) {
    auto posture = [](double) -> Eigen::VectorXd { return Eigen::VectorXd::Zero(3); };
    return Simulate(200, gamma, V, posture, tracker);
  }
  std::vector<Eigen::VectorXd> Values(const Trace& run) {
    std::vector<Eigen::VectorXd> v;
    for (double t : run.t) v.push_back(V(t));
    return v;
  }
  ContactLoadOptions options_ = [] {
    ContactLoadOptions o;
    o.capacity = 64;
    return o;
  }();
};

// A window entirely before the kept samples: no kept sample lies at or before its end, so
// the fallback (the latest sample at or before t_to) finds none and the load is invalid
// rather than made of overwritten samples or later ones.
TEST_F(ContactLoadRing, WindowBeforeTheKeptSamplesIsInvalid) {
  ContactLoadTracker tracker(3, options_);
  Fill(kGamma, &tracker);
  const ContactLoad r = tracker.Load(0.2033, 1.0033, -1.0, Intensity());
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.samples, 0);
  EXPECT_FALSE(r.has_baseline);
  EXPECT_EQ(r.tau.norm(), 0.0);
}

// A window shorter than a sample ([1.5033, 1.5049] s, between t = 1.50 and 1.51) falls back
// to the latest sample at or before t_to (k = 150); its baseline ([-3.4987, 0.5013] s at
// gamma = 0.5) is out of the ring: has_baseline false and tau the sample's value.
TEST_F(ContactLoadRing, ShortWindowFallsBackToTheLatestSampleAndBaselineOutOfRingIsMissing) {
  ContactLoadTracker tracker(3, options_);
  const Trace run = Fill(kGamma, &tracker);
  const ContactLoad r = tracker.Load(1.5013, 1.5053, -1.0, Intensity());
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.samples, 1);
  EXPECT_EQ(r.t_from, run.t[150]);
  EXPECT_EQ(r.t_to, run.t[150]);
  EXPECT_FALSE(r.has_baseline);
  EXPECT_EQ(r.base_samples, 0);
  EXPECT_TRUE(testing::MatricesNear(r.tau, V(run.t[150]), 1e-10));
  EXPECT_TRUE(testing::MatricesNear(r.noise_cov, NoiseGain(kGamma) * Intensity(), 1e-12));
}

// A plateau inside the ring ([1.7483, 1.9443] s: k = 175..194) with its baseline
// ([-3.4967, 0.5033] s) outside: the plateau's mean, no baseline.
TEST_F(ContactLoadRing, PlateauInRingWithBaselineOutOfRing) {
  ContactLoadTracker tracker(3, options_);
  const Trace run = Fill(kGamma, &tracker);
  const ContactLoad r = tracker.Load(1.5033, 1.9933, -1.0, Intensity());
  ASSERT_TRUE(r.valid);
  EXPECT_FALSE(r.has_baseline);
  EXPECT_EQ(r.samples, 20);
  const Eigen::VectorXd want = Mean(Values(run), InWindow(run, 1.7483, 1.9443, 64));
  EXPECT_TRUE(testing::MatricesNear(r.tau, want, 1e-10));
  EXPECT_TRUE(testing::MatricesNear(r.noise_cov, NoiseGain(kGamma) / 20 * Intensity(), 1e-12));
}

// At gamma = 5 the baseline [1.2033, 1.6033] s straddles the ring's start (1.36 s): only
// the kept samples count (k = 136..160, 25 of the window's 40).
TEST_F(ContactLoadRing, BaselineUsesOnlyKeptSamples) {
  ContactLoadTracker tracker(3, options_);
  const Trace run = Fill(5.0, &tracker);
  const ContactLoad r = tracker.Load(1.7033, 1.9933, -1.0, Intensity());
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.has_baseline);
  EXPECT_EQ(r.base_samples, 25);
  EXPECT_EQ(r.samples, 12);
  const std::vector<Eigen::VectorXd> v = Values(run);
  const Eigen::VectorXd want =
      Mean(v, InWindow(run, 1.8483, 1.9643, 64)) - Mean(v, InWindow(run, 1.2033, 1.6033, 64));
  EXPECT_TRUE(testing::MatricesNear(r.tau, want, 1e-10));
}

// (d) Options: each bound on its own, and the defaults.
TEST(ContactLoad, OptionsValidation) {
  std::string e;
  EXPECT_TRUE(ContactLoadOptions{}.IsValid(&e)) << e;
  auto rejects = [](auto change, const std::string& field) {
    ContactLoadOptions o;
    change(&o);
    std::string error;
    EXPECT_FALSE(o.IsValid(&error)) << field;
    EXPECT_NE(error.find(field), std::string::npos) << error;
  };
  rejects([](ContactLoadOptions* o) { o->capacity = 15; }, "capacity");
  rejects([](ContactLoadOptions* o) { o->settle_fraction = -0.1; }, "settle_fraction");
  rejects([](ContactLoadOptions* o) { o->settle_fraction = 0.9; }, "settle_fraction");  // = release
  rejects([](ContactLoadOptions* o) { o->release_fraction = 1.1; }, "release_fraction");
  rejects([](ContactLoadOptions* o) { o->release_fraction = NAN; }, "release_fraction");
  rejects([](ContactLoadOptions* o) { o->baseline_window = 0.0; }, "baseline_window");
  rejects([](ContactLoadOptions* o) { o->baseline_window = INFINITY; }, "baseline_window");
  rejects([](ContactLoadOptions* o) { o->baseline_guard = -0.1; }, "baseline_guard");
  rejects([](ContactLoadOptions* o) { o->baseline_guard = NAN; }, "baseline_guard");
  rejects([](ContactLoadOptions* o) { o->refine_interval = 0.0; }, "refine_interval");
  ContactLoadOptions edge;  // the boundaries that are allowed
  edge.capacity = 16;
  edge.settle_fraction = 0.0;
  edge.release_fraction = 1.0;
  edge.baseline_guard = 0.0;
  EXPECT_TRUE(edge.IsValid(&e)) << e;
}

}  // namespace
}  // namespace softdob
