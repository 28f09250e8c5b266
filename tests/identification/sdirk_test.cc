// The L-stable SDIRK2 of the full-model shooting residual (identification/internal/
// shooting_sdirk.h): its order on a closed form, L-stability where RK4 blows up, exact
// sensitivities of its discrete map, and a full-dynamics fit of a stiff arm that it makes
// affordable (identify.h, IdentificationOptions::integrator).
#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <memory>
#include <random>
#include <vector>

#include "identification/identify.h"
#include "identification/internal/residuals.h"
#include "identification/internal/shooting_rk4.h"
#include "identification/internal/shooting_sdirk.h"
#include "model_two_logs.h"
#include "problems/scenarios.h"
#include "problems/signals.h"
#include "problems/simulator.h"
#include "problems/twin.h"

namespace softdob {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// exp(A t) of a diagonalisable A, by its eigendecomposition (the closed form).
Eigen::MatrixXd Expm(const Eigen::MatrixXd& a, double t) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(a);
  const Eigen::MatrixXcd v = es.eigenvectors();
  const Eigen::VectorXcd l = (es.eigenvalues() * t).array().exp();
  return (v * l.asDiagonal() * v.inverse()).real();
}

// ShootingData for a linear test system: `samples` samples every dt; the model only sizes
// the (unused) measurements and inputs.
ShootingData LinearData(int samples, double dt, int substeps, int refresh) {
  const Model m = test::TruthModel(0.1);
  return ShootingData(m, Eigen::VectorXd::LinSpaced(samples + 1, 0.0, dt * samples),
                      Eigen::MatrixXd::Zero(samples, m.nq()),
                      Eigen::MatrixXd::Zero(samples, m.nu()), substeps, false, 1.0, refresh);
}

// x' = A x + b by SDIRK2 over `data`: the state at every sample (rows), and P = dx/dx0 at
// the last.
Eigen::MatrixXd IntegrateLinearSdirk(const ShootingData& data, const Eigen::MatrixXd& a,
                                     const Eigen::VectorXd& b, const Eigen::VectorXd& x0,
                                     Eigen::MatrixXd* p_out = nullptr) {
  const int n = static_cast<int>(x0.size());
  Eigen::MatrixXd out(data.length(), n);
  Eigen::VectorXd x = x0;
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n);
  auto rate = [&](const Eigen::VectorXd& xs, bool jac, Eigen::VectorXd* f, Eigen::MatrixXd* fx) {
    *f = a * xs + b;
    if (jac) *fx = a;
    return true;
  };
  auto reassemble = [&](const Eigen::VectorXd&, Eigen::MatrixXd* fx) {
    *fx = a;  // linear: the Jacobian does not change
    return true;
  };
  auto direct = [&](const Eigen::VectorXd&, Eigen::MatrixXd* fp) { fp->setZero(n, n); };
  auto measure = [&](int k) { out.row(k) = x.transpose(); };
  auto set_input = [](const Eigen::VectorXd&) {};
  EXPECT_TRUE(internal::IntegrateShootingIntervalSdirk(data, true, &x, &P, set_input, rate,
                                                       reassemble, direct, measure));
  if (p_out != nullptr) *p_out = P;
  return out;
}

// Order 2 on a lightly damped oscillator under a constant force (omega = 10 1/s, zeta =
// 0.1, 1 s in 10 samples), against exp(A t): halving the step divides the largest error
// over the samples by ~4 (2^order). A first-order variant (any gamma but 1 +- 1/sqrt(2):
// the z^2 term of R(z) is then wrong; or stage 2 without the (1 - gamma) K1 term) gives 2,
// a third-order method 8. The steps h omega = 1/4 .. 1/32 are in the asymptotic range,
// where the ratio is 4 to within the next term's share, O(h omega) ~ 10 %.
TEST(Sdirk, SecondOrderOnAClosedForm) {
  Eigen::MatrixXd a(2, 2);
  a << 0.0, 1.0, -100.0, -2.0;
  Eigen::VectorXd b(2), x0(2);
  b << 0.0, 50.0;  // static deflection 0.5
  x0 << 0.1, -1.0;
  const Eigen::VectorXd x_eq = -a.inverse() * b;
  const int samples = 10;
  const double dt = 0.1;
  std::vector<double> errors;
  for (int substeps : {4, 8, 16, 32}) {
    const Eigen::MatrixXd x =
        IntegrateLinearSdirk(LinearData(samples, dt, substeps, 0), a, b, x0);
    double err = 0;
    for (int k = 0; k < samples; ++k) {
      const Eigen::VectorXd exact = x_eq + Expm(a, k * dt) * (x0 - x_eq);
      err = std::max(err, (x.row(k).transpose() - exact).cwiseAbs().maxCoeff());
    }
    errors.push_back(err);
  }
  for (size_t i = 0; i + 1 < errors.size(); ++i) {
    const double ratio = errors[i] / errors[i + 1];
    std::cout << "error " << errors[i] << " -> " << errors[i + 1] << ": ratio " << ratio << "\n";
    EXPECT_GT(ratio, 3.5);
    EXPECT_LT(ratio, 4.5);
  }
}

// L-stability: a mode with h lambda = -1e4 (lambda = -1e6 1/s, one step per 10 ms sample)
// beside a slow one. One SDIRK2 step multiplies the fast mode by exactly R(-1e4) = -4.8e-4
// (to round-off; a method that is only A-stable, e.g. the trapezoidal rule, gives ~-1, and
// the wrong gamma another value) and ten by ~1e-33, while the slow mode (h lambda = -0.01)
// follows exp(lambda t) to its 2nd-order error. The same step of RK4 multiplies the fast
// mode by R_RK4(-1e4) = 4.2e14: it blows up.
TEST(Sdirk, LStableWhereRk4BlowsUp) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2, 2);
  a(0, 0) = -1e6;
  a(1, 1) = -1.0;
  const Eigen::VectorXd b = Eigen::VectorXd::Zero(2);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Ones(2);
  const double z = -1e4, g = internal::kSdirkGamma;
  const double r = (1 + (1 - 2 * g) * z) / ((1 - g * z) * (1 - g * z));
  Eigen::MatrixXd P;
  const Eigen::MatrixXd x = IntegrateLinearSdirk(LinearData(11, 0.01, 1, 0), a, b, x0, &P);
  EXPECT_NEAR(x(1, 0) / r, 1.0, 1e-9);
  EXPECT_LT(std::abs(x(1, 0)), 1e-3);
  EXPECT_LT(std::abs(x(10, 0)), 1e-30);
  // Slow mode: local error ~0.04 (h lambda)^3 per step, 4e-7 over ten steps.
  EXPECT_NEAR(x(10, 1), std::exp(-0.1), 1e-6);
  // The sensitivity of a linear map is its matrix: R(z)^10 on the fast mode.
  EXPECT_NEAR(P(0, 0) / std::pow(r, 10), 1.0, 1e-9);

  // RK4, the same single step per sample.
  const ShootingData data = LinearData(2, 0.01, 1, 0);
  Eigen::VectorXd xr = x0;
  Eigen::MatrixXd pr = Eigen::MatrixXd::Identity(2, 2);
  auto stage = [&](const Eigen::VectorXd& xs, const Eigen::MatrixXd*, const Eigen::VectorXd&,
                   bool, Eigen::VectorXd* k, Eigen::MatrixXd* dk) {
    *k = a * xs;
    dk->setZero(2, 2);
    return true;
  };
  Eigen::VectorXd last;
  auto measure = [&](int) { last = xr; };
  ASSERT_TRUE(internal::IntegrateShootingInterval(data, false, &xr, &pr, stage, measure));
  std::cout << "one step at h lambda = -1e4: SDIRK2 " << x(1, 0) << ", RK4 " << last[0] << "\n";
  EXPECT_GT(std::abs(last[0]), 1e14);
}

// Jacobian of `f` at x against central differences of its residuals (step 1e-6 on every
// parameter: states ~1e-2 m, log-dampings ~1). Tolerance 1e-6 of the block's largest entry:
// the differences' truncation (~1e-12) and round-off (~1e-12) errors are far below; the
// Coriolis part of the rate's Jacobian is itself a central difference (~1e-10 relative,
// residuals.h); and a change of a Newton iteration count between the two evaluations moves
// a residual by at most the Newton tolerance, 1e-11 of a state of 1e-2 m, i.e. 5e-8 after
// dividing by 2e-6. Using the previous stage's Jacobian in the sensitivity instead of the
// converged stage's is off by ~h |dJ/dt| (1e-3 here); dropping the direct damping term or
// stage 1's share in stage 2 by O(1).
void ExpectJacobianMatchesCentralDifferences(const ceres::CostFunction& f,
                                             std::vector<Eigen::VectorXd> x) {
  const int nr = f.num_residuals();
  const int nb = static_cast<int>(x.size());
  std::vector<RowMajor> jac(nb);
  std::vector<double*> jp(nb);
  std::vector<const double*> p(nb);
  for (int b = 0; b < nb; ++b) {
    jac[b].resize(nr, x[b].size());
    jp[b] = jac[b].data();
    p[b] = x[b].data();
  }
  Eigen::VectorXd r(nr);
  ASSERT_TRUE(f.Evaluate(p.data(), r.data(), jp.data()));
  const double h = 1e-6;
  for (int b = 0; b < nb; ++b) {
    Eigen::MatrixXd fd(nr, x[b].size());
    for (int c = 0; c < x[b].size(); ++c) {
      const double x0 = x[b][c];
      Eigen::VectorXd rp(nr), rm(nr);
      x[b][c] = x0 + h;
      ASSERT_TRUE(f.Evaluate(p.data(), rp.data(), nullptr));
      x[b][c] = x0 - h;
      ASSERT_TRUE(f.Evaluate(p.data(), rm.data(), nullptr));
      x[b][c] = x0;
      fd.col(c) = (rp - rm) / (2 * h);
    }
    const double scale = fd.cwiseAbs().maxCoeff();
    const double err = (Eigen::MatrixXd(jac[b]) - fd).cwiseAbs().maxCoeff();
    std::cout << "block " << b << ": |J - fd| / max|fd| = " << err / scale << "\n";
    EXPECT_GT(scale, 0.0) << "block " << b;
    EXPECT_LT(err, 1e-6 * scale) << "block " << b;
  }
}

// A shooting interval of `len` samples of `m` from a moving, bent state (measurements and
// inputs constant: the Jacobian does not need a physical log).
struct Interval {
  Eigen::VectorXd t;
  Eigen::MatrixXd q, u;
  Eigen::VectorXd s0, s1, theta;
};
Interval MakeInterval(const Model& m, int len, double u_level) {
  const int nq = m.nq();
  Interval iv;
  iv.t = Eigen::VectorXd::LinSpaced(len + 1, 0.0, 0.01 * len);
  iv.q = Eigen::MatrixXd::Constant(len, nq, 0.01);
  iv.u = Eigen::MatrixXd::Constant(len, m.nu(), u_level);
  iv.s0 = Eigen::VectorXd::Zero(2 * nq);
  for (int i = 0; i < nq; ++i) {
    iv.s0[i] = 0.01 * std::sin(1.0 + i);
    iv.s0[nq + i] = 0.05 * std::cos(2.0 + i);
  }
  iv.s1 = iv.s0;
  iv.theta = m.damping.diagonal().array().log() + 0.1;
  return iv;
}

// Exact sensitivities (refresh 0) of the full-model residual integrated by SDIRK2, on the
// paper's simulated robot with real masses (inertia matters; fastest mode ~4e3 1/s) at 2
// steps per sample, and on the paper's arm (fastest mode ~4e4 1/s) at 1 step per sample,
// where RK4 diverges (nonfinite_test); with and without continuity. And the held Jacobian
// (refresh 10) leaves the residuals as they are, to the Newton tolerance (a method whose
// map depends on the Jacobian, e.g. one Newton iteration per stage, would change them by
// its O(h^2 |dJ|) error, ~1e-6 here).
TEST(Sdirk, SensitivitiesMatchCentralDifferences) {
  struct Case {
    Model model;
    int substeps;
    double u;
  };
  const std::vector<Case> cases = {{test::TruthModel(0.1), 2, 0.02},
                                   {MakePaperArmModel(), 1, 3e4}};
#if defined(__SANITIZE_ADDRESS__)
  const std::vector<bool> nexts = {true};  // all three blocks; ASan at -O1 costs ~20x
#else
  const std::vector<bool> nexts = {false, true};
#endif
  for (const Case& c : cases) {
    for (bool has_next : nexts) {
      SCOPED_TRACE(testing::Message() << c.model.nq() << " coordinates, next " << has_next);
#if defined(__SANITIZE_ADDRESS__)
      const Interval iv = MakeInterval(c.model, 4, c.u);  // ASan at -O1 costs ~15x
#else
      const Interval iv = MakeInterval(c.model, 10, c.u);
#endif
      std::unique_ptr<ceres::CostFunction> f(FullShootingResidual::Create(
          c.model, iv.t, iv.q, iv.u, c.substeps, has_next, 3.0, 0, ShootingIntegrator::kSdirk2));
      std::vector<Eigen::VectorXd> x = {iv.s0, iv.theta};
      if (has_next) x.push_back(iv.s1);
      ExpectJacobianMatchesCentralDifferences(*f, x);
      std::unique_ptr<ceres::CostFunction> held(FullShootingResidual::Create(
          c.model, iv.t, iv.q, iv.u, c.substeps, has_next, 3.0, 10, ShootingIntegrator::kSdirk2));
      const int nr = f->num_residuals();
      std::vector<const double*> p;
      for (const auto& v : x) p.push_back(v.data());
      Eigen::VectorXd re(nr), rh(nr);
      ASSERT_TRUE(f->Evaluate(p.data(), re.data(), nullptr));
      ASSERT_TRUE(held->Evaluate(p.data(), rh.data(), nullptr));
      EXPECT_LT((re - rh).cwiseAbs().maxCoeff(), 1e-10 * re.cwiseAbs().maxCoeff());
    }
  }
}

// The held Jacobian (refresh 10, the default) against the exact one (refresh 0) on the
// paper's arm, over 30 samples from rest, straight, as the pressures step to 0..100 kPa:
// the first stage's acceleration is the step's unbalanced force over 135 g, gone within a
// fraction of a sample, and the posture then moves by millimetres. The held parts (dB/dq,
// dA/dq, d(f + G)/dq, the Coriolis terms) re-assembled at every converged stage with the
// stage's acceleration, input and B^-1 (RateJacobianParts) follow the exact Jacobian to
// 2.3e-2 of the worst column's size here (measured, printed; what is left is mostly the
// Coriolis terms, held from the velocity at rest), 1e-4..9e-4 on a window of the cost
// ratio's 60 s log; tolerance 5e-2. Holding the whole state Jacobian from the interval's
// first state instead (before this test), which carries that acceleration's dB/dq a over
// 10 samples, gives 1.28 here, and made the paper's arm's Gauss-Newton fit take 22
// iterations instead of 5 (docs/identification.md). Gauss-Newton converges at about the
// Jacobian's relative error per iteration.
TEST(Sdirk, HeldJacobianFollowsTheExactOneAfterAnInputStep) {
  const Model arm = MakePaperArmModel();
  const int nq = arm.nq();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pressure(0.0, 1e5);
#if defined(__SANITIZE_ADDRESS__)
  const int len = 12;  // ASan at -O1 costs ~15x; still past the first refresh
#else
  const int len = 30;
#endif
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(len + 1, 0.0, 0.01 * len);
  const Eigen::MatrixXd q = Eigen::MatrixXd::Zero(len, nq);  // residuals need no real data
  Eigen::MatrixXd u(len, arm.nu());
  for (int j = 0; j < arm.nu(); ++j) u.col(j).setConstant(pressure(rng));
  const Eigen::VectorXd s0 = Eigen::VectorXd::Zero(2 * nq);
  const Eigen::VectorXd theta = arm.damping.diagonal().array().log();
  std::vector<RowMajor> jac[2];
  Eigen::VectorXd r[2];
  const int refresh[2] = {0, 10};
  for (int c = 0; c < 2; ++c) {
    std::unique_ptr<ceres::CostFunction> f(FullShootingResidual::Create(
        arm, t, q, u, 2, false, 1.0, refresh[c], ShootingIntegrator::kSdirk2));
    const int nr = f->num_residuals();
    jac[c] = {RowMajor(nr, 2 * nq), RowMajor(nr, nq)};
    r[c].resize(nr);
    const double* p[2] = {s0.data(), theta.data()};
    double* jp[2] = {jac[c][0].data(), jac[c][1].data()};
    ASSERT_TRUE(f->Evaluate(p, r[c].data(), jp));
  }
  EXPECT_LT((r[1] - r[0]).cwiseAbs().maxCoeff(), 1e-10 * r[0].cwiseAbs().maxCoeff());
  double worst = 0;
  for (int b = 0; b < 2; ++b) {
    for (int col = 0; col < jac[0][b].cols(); ++col) {
      const double size = jac[0][b].col(col).norm();
      ASSERT_GT(size, 0.0) << "block " << b << " column " << col;
      worst = std::max(worst, (jac[1][b].col(col) - jac[0][b].col(col)).norm() / size);
    }
  }
  std::cout << "held against exact Jacobian, worst column: " << worst << "\n";
  EXPECT_LT(worst, 5e-2);
}

// The paper's arm (9 coordinates, 12 chambers, fastest mode ~4e4 1/s: ~1600 RK4 steps per
// 10 ms sample, capped at 1000) under two pressure steps, 1 s each at 100 Hz, simulated
// with CVODE at tight tolerances, noise-free. The full-dynamics damping fit (the true
// stiffness, the damping from the equation-error start) picks SDIRK2 by itself with a few
// steps per sample and recovers every damping. Tolerance 3e-3 relative: the bound the rule
// states for SDIRK2's bias (a relative error ~0.04 z^2 in a mode's decay rate, 2.5e-3 at
// z = 1/4 on the fastest surviving mode; measured 1.4e-3, printed), where a first-order
// method would be off by ~z / 2 ~ 10 %. A fit at twice the steps must cut the worst error
// by > 2.5x (4 for a second-order bias; measured 8) unless both are already at the CVODE
// log's own accuracy (1e-6), so the error is the integrator's and not, e.g., a wrong
// sensitivity that stops the fit early.
TEST(Sdirk, FullDynamicsFitOfAStiffArm) {
  const Model truth = MakePaperArmModel();
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> pressure(0.0, 1e5);
#if defined(__SANITIZE_ADDRESS__)
  const double hold = 0.25;  // ASan at -O1 costs ~20x; the finer fit is Release only
  const bool finer_fit = false;
#else
  const double hold = 1.0;
  const bool finer_fit = true;
#endif
  std::vector<double> times;
  std::vector<Eigen::VectorXd> values;
  for (int s = 0; s < 2; ++s) {
    Eigen::VectorXd u(12);
    for (int j = 0; j < 12; ++j) u[j] = pressure(rng);
    times.push_back(hold * s);
    values.push_back(u);
  }
  Scenario sc;
  sc.name = "sdirk_arm_steps";
  sc.model = truth;
  sc.input = SequenceSignal(times, values);
  sc.breakpoints = times;
  sc.options.duration = 2 * hold;
  sc.options.sample_period = 0.01;
  sc.options.rel_tol = 1e-10;
  sc.options.abs_tol = 1e-12;
  const SimulationLog sim = Simulate(sc);
  ASSERT_TRUE(sim.ok) << sim.error;
  IdentLog log;
  log.name = "arm_steps";
  log.t = sim.t;
  log.q = sim.q_true;
  log.u = sim.u;
  auto fit = [&](IdentificationOptions::Integrator integrator, int substeps) {
    IdentificationOptions o;
    o.full_dynamics = true;
    o.transient_window = hold;
    o.integrator = integrator;
    o.substeps = substeps;
    IdentificationResult r;
    r.model = truth;
    r.model.damping = 250.0 * Eigen::MatrixXd::Identity(9, 9);
    IdentifyDamping({log}, o, &r);
    double worst = 0;
    for (int i = 0; i < 9; ++i) {
      worst = std::max(worst, std::abs(r.model.damping(i, i) / truth.damping(i, i) - 1));
    }
    std::cout << r.stages.back().integrator << " x" << r.stages.back().substeps
              << ": worst damping error " << worst << ", " << r.stages.back().iterations
              << " iterations (" << r.stages.back().rejected_steps << " rejected), "
              << r.stages.back().seconds << " s\n";
    return std::make_pair(r, worst);
  };
  const auto [chosen, err] = fit(IdentificationOptions::Integrator::kAuto, 0);
  EXPECT_EQ(chosen.stages.back().integrator, "sdirk2");
  EXPECT_LE(chosen.stages.back().substeps, 4);
  EXPECT_LT(err, 3e-3);
  if (!finer_fit) return;
  const auto [finer, err_finer] =
      fit(IdentificationOptions::Integrator::kSdirk2, 2 * chosen.stages.back().substeps);
  EXPECT_TRUE(err_finer < err / 2.5 || err < 1e-6) << err << " -> " << err_finer;
}

// The automatic choice keeps RK4 where it is cheaper: the paper's simulated robot with 10 kg
// per segment (no fast inertial modes: RK4 needs 1 step per 10 ms sample, SDIRK2 1 step of
// twice the cost) gets RK4; with the real 0.1 kg (fastest mode ~4e3 1/s: ~20 RK4 steps
// against 2 SDIRK2 steps) SDIRK2. A rule that always picked one of them fails one case.
TEST(Sdirk, AutomaticChoiceKeepsRk4WhereItIsCheaper) {
  for (double mass : {10.0, 0.1}) {
    SCOPED_TRACE(mass);
    const Model truth = test::TruthModel(mass);
    Scenario sc;
    sc.name = "choice";
    sc.model = truth;
    sc.input = SequenceSignal({0.0}, {test::StepInputs()[0]});
    sc.breakpoints = {0.0};
#if defined(__SANITIZE_ADDRESS__)
    sc.options.duration = 0.2;  // ASan at -O1 costs ~20x
#else
    sc.options.duration = 0.5;
#endif
    sc.options.sample_period = 0.01;
    const SimulationLog sim = Simulate(sc);
    ASSERT_TRUE(sim.ok) << sim.error;
    IdentLog log;
    log.name = "step";
    log.t = sim.t;
    log.q = sim.q_true;
    log.u = sim.u;
    IdentificationOptions o;
    o.full_dynamics = true;
    o.transient_window = sc.options.duration;
    o.max_iterations = 1;  // the choice is made before the fit
    IdentificationResult r;
    r.model = truth;
    IdentifyDamping({log}, o, &r);
    ASSERT_FALSE(r.stages.empty());
    std::cout << mass << " kg: " << r.stages.back().integrator << " x" << r.stages.back().substeps
              << "\n";
    EXPECT_EQ(r.stages.back().integrator, mass > 1 ? "rk4" : "sdirk2");
  }
}

}  // namespace
}  // namespace softdob
