#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>

#include "estimation/cartesian_force.h"
#include "estimation/contact_detector.h"
#include "estimation/estimate_covariance.h"
#include "problems/errors.h"
#include "problems/kinematics.h"
#include "tests/estimation/test_util.h"

namespace softdob {
namespace {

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

// The detector's ON threshold for a false-alarm rate alpha is the (1 - alpha) quantile of
// chi-square(nq), and OFF the (1 - release_rate) quantile.
TEST(ContactDetector, ThresholdFollowsChiSquareQuantile) {
  for (int nq : {1, 6, 9}) {
    for (double alpha : {0.001, 0.01, 0.05}) {
      DetectorOptions o;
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
  ContactDetector d(nq);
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
  DetectorOptions o;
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
  ContactDetector d(nq);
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
  ContactDetector d(nq);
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
