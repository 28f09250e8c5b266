// Tests of the general observer (3) and its instances (11), (12) on the quasi-static
// model (2), where Theorem 1 gives the closed form (7).

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "estimation/disturbance_observer.h"
#include "estimation/quasi_static_plant.h"
#include "problems/errors.h"
#include "tests/estimation/test_util.h"

namespace softdob {

// Test access to the observer's scaled residual s = D^-1 r(q, u).
class DisturbanceObserverTestPeer {
 public:
  static void CalcScaledResidual(DisturbanceObserver* o, const Eigen::VectorXd& q,
                                 const Eigen::VectorXd& u, Eigen::VectorXd* s) {
    o->CalcScaledResidual(q, u, s);
  }
};

namespace {

using testing::MatricesNear;
using testing::MaxClosedFormError;
using testing::PaperInput;
using testing::PaperLoad;
using testing::PaperModel;

// Plant (2) with the paper's input (a step at t = 0) and load (a step at t_contact).
QuasiStaticLog PaperQuasiStaticLog(const Model& model, double sample_period, double duration,
                                   double t_contact) {
  QuasiStaticOptions o;
  o.duration = duration;
  o.sample_period = sample_period;
  o.step = std::min(1e-3, sample_period);
  const Eigen::VectorXd u = PaperInput(), tau = PaperLoad();
  return SimulateQuasiStatic(
      model, Eigen::VectorXd::Zero(model.nq()), [u](double) { return u; },
      [tau, t_contact](double t) {
        return t >= t_contact - 1e-12 ? tau : Eigen::VectorXd::Zero(tau.size()).eval();
      },
      o);
}

double ClosedFormErrorConstant(double dt) {
  const Model model = PaperModel();
  const QuasiStaticLog plant = PaperQuasiStaticLog(model, dt, 10.0, 4.0);
  auto obs = MakeConstantGainObserver(model, 10.0);
  const EstimateLog est = RunObserver(obs.get(), plant.t, plant.q, plant.u);
  EXPECT_EQ(est.rejected, 0);
  return MaxClosedFormError(est, plant.tau_ext);
}

double ClosedFormErrorVariable(double dt) {
  const Model model = PaperModel();
  const QuasiStaticLog plant = PaperQuasiStaticLog(model, dt, 10.0, 0.0);
  auto obs = MakeVariableGainObserver(model, VariableGainParams{});
  const EstimateLog est = RunObserver(obs.get(), plant.t, plant.q, plant.u);
  EXPECT_EQ(est.rejected, 0);
  // The gain must really vary for this to test the correction.
  EXPECT_LT(est.gamma.minCoeff(), 0.5 * est.gamma.maxCoeff());
  return MaxClosedFormError(est, plant.tau_ext);
}

// Theorem 1, eq. (11): the estimate follows eq. (7). The observer is exact for q linear
// between samples; the remaining error is the first-order-hold interpolation error of the
// smooth q(t), O(dt^2): measured 5.3e-5 N at 100 Hz and 1.3e-5 N at 200 Hz for
// |tau_ext| = 0.25 N (the plant's RK4 error, ~1e-12, is negligible). The bound is 2x the
// measured value; halving dt must divide the error by about 4 (second order).
TEST(Theorem1, ConstantGainFollowsClosedForm) {
  const double e1 = ClosedFormErrorConstant(0.01);
  const double e2 = ClosedFormErrorConstant(0.005);
  RecordProperty("error_100Hz", std::to_string(e1));
  EXPECT_LT(e1, 1e-4);
  EXPECT_GT(e1 / e2, 3.5) << "e(0.01) = " << e1 << ", e(0.005) = " << e2;
}

// Theorem 1 with the time-varying gain of eq. (12): tau_hat' = gamma (tau_ext - tau_hat)
// holds because of the correction factor; eq. (7) with int gamma from the logged gamma
// (trapezoid, itself O(dt^2)). Load on from t = 0, so the estimate rises while the robot
// moves and gamma drops (by more than 2x here). Measured: 9.2e-4 N at 100 Hz, 2.2e-4 N
// at 200 Hz (second order; the frozen-gain hold and the trapezoid of gamma in eq. (7)
// both contribute O(dt^2)); bound 2x the measured value.
TEST(Theorem1, VariableGainFollowsClosedForm) {
  const double e1 = ClosedFormErrorVariable(0.01);
  const double e2 = ClosedFormErrorVariable(0.005);
  EXPECT_LT(e1, 2e-3);
  EXPECT_GT(e1 / e2, 3.0) << "e(0.01) = " << e1 << ", e(0.005) = " << e2;
}

// A gain that depends on u (gamma' has a grad_u . u' term, u' from the held samples).
struct InputScheduledGain {
  double gamma0 = 4.0;
  double a = 50.0;  // [1 / (N m)^2]
  int nu = 6;
  template <typename T>
  T operator()(const T* /*eta*/, const T* u) const {
    T s(0.0);
    for (int i = 0; i < nu; ++i) s += u[i] * u[i];
    return T(gamma0) * (T(1.0) + T(a) * s);
  }
};

double ClosedFormErrorInputGain(double dt, int64_t* fallbacks) {
  const Model model = PaperModel();
  QuasiStaticOptions o;
  o.duration = 8.0;
  o.sample_period = dt;
  const Eigen::VectorXd u0 = PaperInput(), tau = PaperLoad();
  const QuasiStaticLog plant = SimulateQuasiStatic(
      model, Eigen::VectorXd::Zero(6),
      [u0](double t) { return (u0 * (1.0 + 0.8 * std::sin(2.0 * t))).eval(); },
      [tau](double) { return tau; }, o);
  auto gain = std::make_unique<AutoDiffGain<InputScheduledGain>>(InputScheduledGain{}, 0, 6,
                                                                 "input scheduled");
  DisturbanceObserver obs(model, std::make_unique<NullFilter>(), std::move(gain));
  const EstimateLog est = RunObserver(&obs, plant.t, plant.q, plant.u);
  *fallbacks = est.fallback_steps;
  return MaxClosedFormError(est, plant.tau_ext);
}

TEST(Theorem1, InputDependentGainFollowsClosedForm) {
  int64_t f1 = 0, f2 = 0;
  const double e1 = ClosedFormErrorInputGain(0.01, &f1);
  const double e2 = ClosedFormErrorInputGain(0.005, &f2);
  EXPECT_EQ(f1, 0);  // smooth u: the autodiff trapezoid is always consistent
  EXPECT_LT(e1, 2e-4);  // measured 8.5e-5 N at 100 Hz, 2.1e-5 N at 200 Hz
  EXPECT_GT(e1 / e2, 3.0) << "e(0.01) = " << e1 << ", e(0.005) = " << e2;
}

// A wrapper that replaces the correction factor, to show that eq. (3)'s correction is
// what makes Theorem 1 hold: mode 0 drops it (c = 1), mode 1 uses the factor printed
// in eq. (12), 1 + w^2 gamma0 eta3^T eta3' / (1 + ||w eta3||^2)^2 = 1 - gamma'.
class ReplacedCorrectionGain final : public GainFunction {
 public:
  ReplacedCorrectionGain(std::unique_ptr<GainFunction> inner, int mode)
      : inner_(std::move(inner)), mode_(mode) {}
  int eta_size() const override { return inner_->eta_size(); }
  int u_size() const override { return inner_->u_size(); }
  double Evaluate(const double* eta, const double* u, const double* eta_dot, const double* u_dot,
                  double* gamma_dot) override {
    double gd;
    const double g = inner_->Evaluate(eta, u, eta_dot, u_dot, &gd);
    // The observer computes c = 1 + gamma_dot / gamma^2 from what we report.
    *gamma_dot = mode_ == 0 ? 0.0 : -gd * g * g;
    return g;
  }
  double Gradient(const double* eta, const double* u, double* ge, double* gu) override {
    return inner_->Gradient(eta, u, ge, gu);
  }
  std::string Describe() const override { return "replaced correction"; }

 private:
  std::unique_ptr<GainFunction> inner_;
  int mode_;
};

double ClosedFormErrorReplaced(int mode, double dt) {
  const Model model = PaperModel();
  const QuasiStaticLog plant = PaperQuasiStaticLog(model, dt, 10.0, 0.0);
  auto filter = std::make_unique<ThirdOrderFilter>(6, 10.0);
  auto inner = std::make_unique<AutoDiffGain<DesensitizedGain>>(
      DesensitizedGain{10.0, 10.0, 6, filter->eta3_offset()}, 18, 6, "eq12");
  DisturbanceObserver obs(model, std::move(filter),
                          std::make_unique<ReplacedCorrectionGain>(std::move(inner), mode));
  const EstimateLog est = RunObserver(&obs, plant.t, plant.q, plant.u);
  return MaxClosedFormError(est, plant.tau_ext);
}

TEST(Theorem1, CorrectionFromEq3IsNeededAndPrintedEq12IsWrong) {
  const double derived = ClosedFormErrorVariable(0.001);
  const double none = ClosedFormErrorReplaced(0, 0.001);
  const double printed = ClosedFormErrorReplaced(1, 0.001);
  RecordProperty("no_correction_error", std::to_string(none));
  RecordProperty("printed_eq12_error", std::to_string(printed));
  // At 1 kHz: derived 1.6e-5 N (discretisation), no correction 3.8e-2 N, printed (12)
  // 3.2e-2 N: model errors that do not shrink with dt, 15% of |tau_ext| = 0.25 N.
  EXPECT_LT(derived, 5e-5);
  EXPECT_GT(none, 100 * derived) << "no correction: " << none << ", derived: " << derived;
  EXPECT_GT(printed, 100 * derived) << "printed: " << printed << ", derived: " << derived;
}

// The autodiff directional derivative and gradient against central finite differences
// (step h: truncation error ~ h^2 |gamma'''| ~ 1e-12 relative, rounding ~ eps/h ~ 1e-10),
// and the correction against the closed form derived in disturbance_observer.h.
TEST(AutoDiffCorrection, MatchesFiniteDifferencesAndDerivedFormula) {
  const int nq = 6;
  ThirdOrderFilter filter(nq, 10.0);
  DesensitizedGain g{10.0, 10.0, nq, filter.eta3_offset()};
  AutoDiffGain<DesensitizedGain> gain(g, 3 * nq, nq, "eq12");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(-0.2, 0.2);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd eta(3 * nq), q(nq), u(nq), eta_dot;
    for (int i = 0; i < eta.size(); ++i) eta[i] = uni(rng);
    for (int i = 0; i < nq; ++i) q[i] = uni(rng), u[i] = uni(rng);
    filter.CalcDerivative(eta, q, u, &eta_dot);
    double gd = 0.0;
    const double gamma = gain.Evaluate(eta.data(), u.data(), eta_dot.data(), nullptr, &gd);
    const double h = 1e-6 / std::max(1.0, eta_dot.norm());
    const Eigen::VectorXd ep = eta + h * eta_dot, em = eta - h * eta_dot;
    const double fd = (g(ep.data(), u.data()) - g(em.data(), u.data())) / (2 * h);
    EXPECT_NEAR(gd, fd, 1e-7 * std::max(1.0, std::abs(fd)));
    // Full gradient (chunked Jets) against per-coordinate central differences.
    Eigen::VectorXd ge(3 * nq), gu(nq);
    EXPECT_DOUBLE_EQ(gain.Gradient(eta.data(), u.data(), ge.data(), gu.data()), gamma);
    for (int i = 0; i < eta.size(); ++i) {
      Eigen::VectorXd a = eta, b = eta;
      a[i] += 1e-6;
      b[i] -= 1e-6;
      EXPECT_NEAR(ge[i], (g(a.data(), u.data()) - g(b.data(), u.data())) / 2e-6, 1e-6);
    }
    EXPECT_EQ(gu.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_NEAR(gd, ge.dot(eta_dot), 1e-10 * std::max(1.0, std::abs(gd)));
    // c = 1 + gamma'/gamma^2 = 1 - (4 w^2 / gamma0) eta3^T eta3'
    const double c = 1.0 + gd / (gamma * gamma);
    const double derived =
        1.0 - 4.0 * 100.0 / 10.0 * eta.tail(nq).dot(eta_dot.tail(nq));
    EXPECT_NEAR(c, derived, 1e-10 * std::max(1.0, std::abs(derived)));
  }
}

// Along an observer run the logged correction equals 1 + gamma'/gamma^2 with gamma' a
// central difference of the logged gamma samples (error O(dt^2) |gamma'''|: bounded at
// 1e-3 relative at 1 kHz, measured ~1e-5).
TEST(AutoDiffCorrection, ObserverCorrectionMatchesDifferenceOfLoggedGain) {
  const Model model = PaperModel();
  const double dt = 1e-3;
  const QuasiStaticLog plant = PaperQuasiStaticLog(model, dt, 3.0, 0.0);
  auto obs = MakeVariableGainObserver(model, VariableGainParams{});
  const EstimateLog est = RunObserver(obs.get(), plant.t, plant.q, plant.u);
  double max_dev = 0.0, max_c = 0.0;
  for (int k = 1; k + 1 < est.t.size(); ++k) {
    const double gdot = (est.gamma[k + 1] - est.gamma[k - 1]) / (2 * dt);
    const double c_fd = 1.0 + gdot / (est.gamma[k] * est.gamma[k]);
    max_dev = std::max(max_dev, std::abs(c_fd - est.correction[k]));
    max_c = std::max(max_c, std::abs(est.correction[k] - 1.0));
  }
  EXPECT_GT(max_c, 0.1);  // the correction is far from 1 in this transient
  EXPECT_LT(max_dev, 1e-3 * std::max(1.0, max_c));
}

// Eq. (11) with gamma0 = 10 at dt = 0.5 s (gamma0 dt = 5: explicit Euler would diverge, it
// needs gamma0 dt < 2): the exact ZOH/FOH update stays bounded and converges to tau_ext.
TEST(Stability, ConstantGainAtHalfSecondSteps) {
  const Model model = PaperModel();
  const QuasiStaticLog plant = PaperQuasiStaticLog(model, 0.5, 40.0, 15.0);
  for (SampleHold hold : {SampleHold::kFirstOrder, SampleHold::kZeroOrder}) {
    ObserverOptions options;
    options.hold = hold;
    auto obs = MakeConstantGainObserver(model, 10.0, options);
    const EstimateLog est = RunObserver(obs.get(), plant.t, plant.q, plant.u);
    EXPECT_EQ(est.rejected, 0);
    EXPECT_TRUE(est.tau_hat.allFinite());
    // Bounded by a few times the load during the transient...
    EXPECT_LT(est.tau_hat.cwiseAbs().maxCoeff(), 1.0);
    // ...and converged at the end (25 s after the load step, the plant at rest).
    const int last = static_cast<int>(plant.t.size()) - 1;
    EXPECT_TRUE(MatricesNear(est.tau_hat.row(last), plant.tau_ext.row(last), 1e-6));
  }
}

// Eq. (12) at large and irregular steps: the filter's exact discretisation and the gain
// fallback keep everything bounded.
TEST(Stability, VariableGainAtLargeAndIrregularSteps) {
  const Model model = PaperModel();
  const QuasiStaticLog fine = PaperQuasiStaticLog(model, 0.01, 40.0, 15.0);
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> skip(1, 120);  // dt in [0.01, 1.2] s
  std::vector<int> rows = {0};
  while (rows.back() + 120 < fine.t.size()) rows.push_back(rows.back() + skip(rng));
  rows.push_back(static_cast<int>(fine.t.size()) - 1);
  const int n = static_cast<int>(rows.size());
  Eigen::VectorXd t(n);
  Eigen::MatrixXd q(n, 6), u(n, 6), tau(n, 6);
  for (int i = 0; i < n; ++i) {
    t[i] = fine.t[rows[i]];
    q.row(i) = fine.q.row(rows[i]);
    u.row(i) = fine.u.row(rows[i]);
    tau.row(i) = fine.tau_ext.row(rows[i]);
  }
  auto obs = MakeVariableGainObserver(model, VariableGainParams{});
  const EstimateLog est = RunObserver(obs.get(), t, q, u);
  EXPECT_EQ(est.rejected, 0);
  EXPECT_TRUE(est.tau_hat.allFinite());
  EXPECT_LT(est.tau_hat.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_TRUE(MatricesNear(est.tau_hat.row(n - 1), tau.row(n - 1), 1e-4));
}

void ExpectSameEstimate(const Estimate& a, const Estimate& b) {
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.tau_hat, b.tau_hat);
  EXPECT_EQ(a.qhat, b.qhat);
  EXPECT_EQ(a.qhat_dot, b.qhat_dot);
  EXPECT_EQ(a.eta, b.eta);
  EXPECT_EQ(a.gamma, b.gamma);
  EXPECT_EQ(a.gamma_dot, b.gamma_dot);
  EXPECT_EQ(a.correction, b.correction);
  EXPECT_EQ(a.step_gain, b.step_gain);
}

TEST(RejectedSamples, LeaveStateUnchanged) {
  const Model model = PaperModel();
  const QuasiStaticLog plant = PaperQuasiStaticLog(model, 0.01, 2.0, 1.0);
  for (int variable = 0; variable < 2; ++variable) {
    auto obs = variable ? MakeVariableGainObserver(model, VariableGainParams{})
                        : MakeConstantGainObserver(model, 10.0);
    auto ref = variable ? MakeVariableGainObserver(model, VariableGainParams{})
                        : MakeConstantGainObserver(model, 10.0);
    const Eigen::VectorXd q0 = plant.q.row(0).transpose(), u0 = plant.u.row(0).transpose();
    EXPECT_EQ(obs->Update(0.01, q0, u0), UpdateStatus::kNotReset);
    ASSERT_EQ(obs->Reset(0.0, q0, u0), UpdateStatus::kOk);
    ASSERT_EQ(ref->Reset(0.0, q0, u0), UpdateStatus::kOk);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (int k = 1; k < plant.t.size(); ++k) {
      const Eigen::VectorXd q = plant.q.row(k).transpose(), u = plant.u.row(k).transpose();
      if (k % 10 == 0) {
        const Estimate before = obs->estimate();
        Eigen::VectorXd qbad = q, ubad = u;
        qbad[k % 6] = nan;
        ubad[(k + 1) % 6] = -inf;
        EXPECT_EQ(obs->Update(plant.t[k], qbad, u), UpdateStatus::kNonFiniteSample);
        EXPECT_EQ(obs->Update(plant.t[k], q, ubad), UpdateStatus::kNonFiniteSample);
        EXPECT_EQ(obs->Update(nan, q, u), UpdateStatus::kNonFiniteSample);
        EXPECT_EQ(obs->Update(before.t, q, u), UpdateStatus::kNonIncreasingTime);
        EXPECT_EQ(obs->Update(before.t - 0.5, q, u), UpdateStatus::kNonIncreasingTime);
        ExpectSameEstimate(obs->estimate(), before);
      }
      ASSERT_EQ(obs->Update(plant.t[k], q, u), UpdateStatus::kOk);
      ASSERT_EQ(ref->Update(plant.t[k], q, u), UpdateStatus::kOk);
      // Bit-identical to an observer that never saw the bad samples.
      ExpectSameEstimate(obs->estimate(), ref->estimate());
    }
    EXPECT_EQ(obs->Reset(nan, q0, u0), UpdateStatus::kNonFiniteSample);
  }
}

TEST(Batch, EqualsOnline) {
  const Model model = PaperModel();
  const QuasiStaticLog plant = PaperQuasiStaticLog(model, 0.01, 3.0, 1.5);
  for (int variable = 0; variable < 2; ++variable) {
    auto batch = variable ? MakeVariableGainObserver(model, VariableGainParams{})
                          : MakeConstantGainObserver(model, 10.0);
    auto online = variable ? MakeVariableGainObserver(model, VariableGainParams{})
                           : MakeConstantGainObserver(model, 10.0);
    const EstimateLog est = RunObserver(batch.get(), plant.t, plant.q, plant.u);
    for (int k = 0; k < plant.t.size(); ++k) {
      const Eigen::VectorXd q = plant.q.row(k).transpose(), u = plant.u.row(k).transpose();
      const UpdateStatus s = k == 0 ? online->Reset(plant.t[k], q, u)
                                    : online->Update(plant.t[k], q, u);
      ASSERT_EQ(s, UpdateStatus::kOk);
      ASSERT_EQ(est.tau_hat.row(k).transpose(), online->estimate().tau_hat) << "row " << k;
      ASSERT_EQ(est.gamma[k], online->estimate().gamma);
    }
  }
}

// Full (non-block-diagonal) K and D and a segment with an elongation coordinate: the dense
// paths of SegmentBlockMatrix; Theorem 1 still holds (same O(dt^2) bounds as above;
// measured 8.1e-4 N for eq. (12)).
TEST(Theorem1, DenseStiffnessAndDamping) {
  Model model;
  model.segments = {{0.1, 0.1, 0.1, false}, {0.12, 0.08, 0.12, true}};
  const int nq = model.nq();
  ASSERT_EQ(nq, 5);
  Eigen::MatrixXd k = 3.0 * Eigen::MatrixXd::Identity(nq, nq);
  k(4, 4) = 30.0;
  Eigen::MatrixXd d = 3.0 * Eigen::MatrixXd::Identity(nq, nq);
  for (int i = 0; i + 1 < nq; ++i) d(i, i + 1) = d(i + 1, i) = 0.5, k(i, i + 1) = k(i + 1, i) = 0.3;
  model.stiffness = k;
  model.damping = d;
  ChooseQuadrature(&model);
  QuasiStaticOptions o;
  o.duration = 6.0;
  Eigen::VectorXd u(4), tau(5);
  u << 0.03, -0.02, 0.04, 0.01;
  tau << 0.1, -0.2, 0.15, 0.05, 0.3;
  const QuasiStaticLog plant = SimulateQuasiStatic(
      model, Eigen::VectorXd::Zero(nq), [u](double) { return u; }, [tau](double) { return tau; }, o);
  for (int variable = 0; variable < 2; ++variable) {
    auto obs = variable ? MakeVariableGainObserver(model, VariableGainParams{})
                        : MakeConstantGainObserver(model, 10.0);
    const EstimateLog est = RunObserver(obs.get(), plant.t, plant.q, plant.u);
    EXPECT_LT(MaxClosedFormError(est, plant.tau_ext), variable ? 2e-3 : 1e-4);
    // s = D^-1 r against a dense solve.
    Eigen::VectorXd q = plant.q.row(100).transpose(), s;
    DisturbanceObserverTestPeer::CalcScaledResidual(obs.get(), q, u, &s);
    Eigen::VectorXd g;
    Eigen::MatrixXd a;
    CalcGravityForces(model, q, &g);
    CalcActuationMatrix(model, q, &a);
    const Eigen::VectorXd expected = d.llt().solve(-k * q - g + a * u);
    EXPECT_TRUE(MatricesNear(s, expected, 1e-13));
  }
}

TEST(Options, Validation) {
  const Model model = PaperModel();
  EXPECT_THROW(MakeConstantGainObserver(model, 0.0), InputError);
  EXPECT_THROW(MakeConstantGainObserver(model, std::nan("")), InputError);
  VariableGainParams p;
  p.pole = -1;
  EXPECT_THROW(MakeVariableGainObserver(model, p), InputError);
  ObserverOptions o;
  o.max_log_gain_mismatch = 0;
  EXPECT_THROW(MakeConstantGainObserver(model, 10.0, o), InputError);
}

}  // namespace
}  // namespace softdob
