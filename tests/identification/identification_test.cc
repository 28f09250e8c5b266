// Identification tests: gradient checks of every cost functor, exact recovery from
// noise-free simulated logs, recovery within 3 standard errors from noisy logs and a seeded
// Monte Carlo of the standard errors, unexcited coordinates reported, bad logs rejected.
#include <ceres/ceres.h>
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>

#include <Eigen/LU>

#include "identification/identify.h"
#include "identification/priors.h"
#include "identification/internal/residuals.h"
#include "model_two_logs.h"
#include "problems/dynamics.h"
#include "problems/errors.h"
#include "problems/scenarios.h"
#include "problems/signals.h"
#include "problems/simulator.h"
#include "problems/statics.h"
#include "problems/twin.h"

namespace softdob {
namespace {

using test::ToIdentLog;
using test::TruthModel;

// Steps of the paired torques, each held `hold` seconds (steps on sample times).
// With only_x, only the first torque of each segment is used.
SimulationLog SimulateSteps(const Model& model, double hold, bool only_x) {
  std::vector<Eigen::VectorXd> values;
  const std::vector<Eigen::VectorXd> steps = test::StepInputs();  // model_two_logs.h, x 0.3
  std::vector<double> times;
  for (int s = 0; s < 6; ++s) {
    Eigen::VectorXd u = steps[s];
    if (only_x) {
      for (int j = 1; j < 6; j += 2) u[j] = 0.0;
    }
    values.push_back(u);
    times.push_back(s * hold);
  }
  Scenario sc;
  sc.name = "ident_steps";
  sc.model = model;
  sc.input = SequenceSignal(times, values);
  sc.breakpoints = times;
  sc.options.duration = 6 * hold;
  sc.options.sample_period = 0.01;
  sc.options.rel_tol = 1e-11;
  sc.options.abs_tol = 1e-13;
  SimulationLog log = Simulate(sc);
  CHECK(log.ok) << log.error;
  if (std::getenv("IDENT_DIAG") != nullptr) {
    for (int s = 0; s < 6; ++s) {
      const int last = static_cast<int>((s + 1) * hold / 0.01) - 1;
      for (int back : {50, 100, 200}) {
        std::cout << "hold " << s << " last-" << back << ": "
                  << (log.q_true.row(last) - log.q_true.row(last - back)).cwiseAbs().maxCoeff()
                  << "  u jump at " << log.u.row(last + (s < 5 ? 1 : 0)) << "\n";
      }
    }
  }
  return log;
}

// Exact static equilibria (problems' SolveStaticEquilibrium) of the real-mass robot, where
// gravity matters, each held for `hold` seconds: a log of rest phases only (the simulated
// hanging arm swings like a lightly damped pendulum for tens of seconds).
SimulationLog MakeStaticLog(const Model& model, double hold, bool only_x) {
  const double a[6][6] = {{0.05, -0.05, 0.03, 0.02, -0.04, 0.05},
                          {-0.03, 0.04, 0.05, -0.05, 0.02, 0.03},
                          {0.02, 0.05, -0.04, 0.03, 0.05, -0.02},
                          {0.04, -0.02, 0.02, 0.05, -0.03, -0.05},
                          {-0.05, -0.03, -0.02, -0.04, 0.04, 0.02},
                          {0.01, 0.02, 0.04, -0.02, -0.05, 0.04}};
  const int per = static_cast<int>(hold / 0.01);
  SimulationLog log;
  log.t.resize(6 * per);
  log.q_true.resize(6 * per, 6);
  log.u.resize(6 * per, 6);
  Eigen::VectorXd q_prev = Eigen::VectorXd::Zero(6);
  for (int s = 0; s < 6; ++s) {
    Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(a[s], 6);
    if (only_x) {
      for (int j = 1; j < 6; j += 2) u[j] = 0.0;
    }
    const StaticSolution sol = SolveStaticEquilibrium(model, u, Eigen::VectorXd(), q_prev);
    CHECK(sol.converged) << sol.message;
    CHECK_LT(sol.residual_norm, 1e-12);
    q_prev = sol.q;
    for (int k = 0; k < per; ++k) {
      log.t[s * per + k] = 0.01 * (s * per + k);
      log.q_true.row(s * per + k) = sol.q.transpose();
      log.u.row(s * per + k) = u.transpose();
    }
  }
  log.q = log.q_true;
  return log;
}

const SimulationLog& HeavyLog() {  // real masses: gravity matters in the statics
  static const SimulationLog log = MakeStaticLog(TruthModel(0.1), 2.0, false);
  return log;
}
// Real masses (0.1 kg per segment), where inertia matters: damping ratios 0.1 to 1.7,
// printed by the test that uses it. The full model (1), CVODE at tight tolerances; 3 s
// holds (the arm still swings at each step: the damping stage needs no rest).
constexpr double kInertialMass = 0.1;  // [kg] per segment
const SimulationLog& InertialLog() {
  static const SimulationLog log = SimulateSteps(TruthModel(kInertialMass), 3.0, false);
  return log;
}
const SimulationLog& ModelTwoLog() {  // model (2) exactly, real masses (gravity matters)
  static const SimulationLog log = test::IntegrateModelTwo(TruthModel(0.1), test::StepInputs(), 4.0);
  return log;
}

Model InitialGuess(const Model& truth) {
  Model m = truth;
  m.stiffness = 3.0 * Eigen::MatrixXd::Identity(6, 6);
  m.damping = 0.5 * Eigen::MatrixXd::Identity(6, 6);
  return m;
}

IdentificationOptions ExactOptions() {
  IdentificationOptions o;
  o.rest.q_threshold = 1e-9;
  o.rest.dwell = 0.5;
  o.transient_window = 1.0;
  return o;
}

double RelErr(double a, double b) { return std::abs(a - b) / std::abs(b); }

// ---------------------------------------------------------------- gradient checks
void ExpectGradientsOk(ceres::CostFunction* f, const std::vector<Eigen::VectorXd>& x,
                       double tol = 1e-7) {
  std::vector<const double*> ptrs;
  for (const auto& v : x) ptrs.push_back(v.data());
  ceres::NumericDiffOptions nd;
  const std::vector<const ceres::Manifold*>* manifolds = nullptr;
  ceres::GradientChecker checker(f, manifolds, nd);
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(ptrs.data(), tol, &results)) << results.error_log;
  EXPECT_GT(results.jacobians[0].norm(), 0.0);
  delete f;
}

TEST(GradientCheck, StaticRestResidualPairedTorques) {
  const Model m = TruthModel(0.1);
  std::string note;
  for (auto p : {StiffnessParametrisation::kPerCoordinate,
                 StiffnessParametrisation::kPerSegment}) {
    const ParameterMap map = MakeParameterMap(m, p, ActuationParametrisation::kFixed, &note);
    Eigen::VectorXd q(6), u(6);
    q << 0.02, -0.01, 0.03, 0.015, -0.02, 0.01;
    u << 0.05, -0.05, 0.03, 0.02, -0.04, 0.05;
    Eigen::VectorXd theta = InitialLogStiffness(m, map).array() + 0.1;
    for (bool whiten : {false, true}) {
      ExpectGradientsOk(StaticRestResidual::Create(m, map, q, u, 3.0, whiten), {theta});
    }
  }
}

TEST(GradientCheck, StaticRestResidualChambersWithStiffening) {
  Model m = MakePaperArmModel();
  for (auto& s : m.segments) s.stiffening = 2.0;
  std::string note;
  for (auto a : {ActuationParametrisation::kGlobalSlope, ActuationParametrisation::kPerChamber}) {
    const ParameterMap map =
        MakeParameterMap(m, StiffnessParametrisation::kPerSegment, a, &note);
    Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(9, -0.004, 0.005);
    Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(12, 0.0, 1e5);
    Eigen::VectorXd theta_k = InitialLogStiffness(m, map);
    Eigen::VectorXd theta_a = Eigen::VectorXd::LinSpaced(map.num_a(), -0.1, 0.1);
    for (bool whiten : {false, true}) {
      ExpectGradientsOk(StaticRestResidual::Create(m, map, q, u, 1.0, whiten),
                        {theta_k, theta_a});
    }
  }
}

// The shooting functor's Jacobian (DynamicAutoDiffCostFunction, three Jet passes of
// stride 8 over 3 nq parameters) against central differences of its double evaluation,
// every block, with and without the continuity residual. Step h = 1e-6 (state [m] and
// log-damping alike): truncation h^2 |r'''| / 6 and round-off eps |r| / h are both below
// 1e-9 here (measured: max |AD - FD| ~ 1e-11 with max |J| ~ 1), so 1e-7 of the block's
// largest entry separates a wrong derivative from difference noise.
// ceres::GradientChecker is not used for this functor: its entry-wise relative test fails
// on entries of 1e-14 (pure difference noise), and with real masses and on the arm its
// finite differences disagreed with these central differences by up to 10 % on O(1)
// entries (Ceres 2.1; the reason was not found).
void ExpectShootingJacobianMatchesCentralDifferences(ceres::CostFunction* f,
                                                     std::vector<Eigen::VectorXd> x,
                                                     double tol = 1e-7) {
  const int nr = f->num_residuals();
  const int nb = static_cast<int>(x.size());
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jac(nb);
  std::vector<double*> jp(nb);
  std::vector<const double*> p(nb);
  for (int b = 0; b < nb; ++b) {
    jac[b].resize(nr, x[b].size());
    jp[b] = jac[b].data();
    p[b] = x[b].data();
  }
  Eigen::VectorXd r(nr);
  ASSERT_TRUE(f->Evaluate(p.data(), r.data(), jp.data()));
  const double h = 1e-6;
  for (int b = 0; b < nb; ++b) {
    Eigen::MatrixXd fd(nr, x[b].size());
    for (int c = 0; c < x[b].size(); ++c) {
      const double x0 = x[b][c];
      Eigen::VectorXd rp(nr), rm(nr);
      x[b][c] = x0 + h;
      ASSERT_TRUE(f->Evaluate(p.data(), rp.data(), nullptr));
      x[b][c] = x0 - h;
      ASSERT_TRUE(f->Evaluate(p.data(), rm.data(), nullptr));
      x[b][c] = x0;
      fd.col(c) = (rp - rm) / (2 * h);
    }
    const double scale = fd.cwiseAbs().maxCoeff();
    EXPECT_GT(scale, 0.0) << "block " << b;
    EXPECT_LT((Eigen::MatrixXd(jac[b]) - fd).cwiseAbs().maxCoeff(), tol * scale)
        << "block " << b;
  }
  delete f;
}

TEST(GradientCheck, ShootingResidual) {
  for (int which = 0; which < 3; ++which) {
    SCOPED_TRACE(which);
    const bool arm = which == 2;
    const Model m = arm ? MakePaperArmModel() : TruthModel(which == 0 ? 1e-6 : 0.1);
    const int nq = m.nq();
    const int len = 4;
    Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(len + 1, 0.0, 0.01 * len);
    Eigen::MatrixXd q = Eigen::MatrixXd::Constant(len, nq, 0.01);
    Eigen::MatrixXd u = Eigen::MatrixXd::Constant(len, m.nu(), arm ? 5e4 : 0.03);
    Eigen::VectorXd s0 = Eigen::VectorXd::LinSpaced(nq, -0.01, 0.02) * (arm ? 0.1 : 1.0);
    Eigen::VectorXd theta_d = m.damping.diagonal().array().log();
    Eigen::VectorXd s1 = s0 * 0.9;
    ExpectShootingJacobianMatchesCentralDifferences(
        ShootingResidual::Create(m, t, q, u, 2, true, 10.0), {s0, theta_d, s1});
    ExpectShootingJacobianMatchesCentralDifferences(
        ShootingResidual::Create(m, t, q, u, 1, false, 10.0), {s0, theta_d});
    // The held rate Jacobian of the identification default (here refreshed every 2 of
    // the 4 samples): same residuals to round-off, Jacobian within the
    // O(N h |d(dF/dx)/dt|) it trades for speed (measured: 6e-3 of the largest entry with
    // paired torques, whose A(q) turns along the steps; 2e-4 on the chamber arm, where
    // only gravity's Jacobian changes).
    std::unique_ptr<ceres::CostFunction> exact(ShootingResidual::Create(m, t, q, u, 2, true, 10.0));
    std::unique_ptr<ceres::CostFunction> held(
        ShootingResidual::Create(m, t, q, u, 2, true, 10.0, /*sensitivity_refresh=*/2));
    const int nr = exact->num_residuals();
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    RowMajor je[3], jh[3];
    double* pe[3];
    double* ph[3];
    for (int b = 0; b < 3; ++b) {
      je[b].resize(nr, nq);
      jh[b].resize(nr, nq);
      pe[b] = je[b].data();
      ph[b] = jh[b].data();
    }
    const double* x[] = {s0.data(), theta_d.data(), s1.data()};
    Eigen::VectorXd re(nr), rh(nr);
    ASSERT_TRUE(exact->Evaluate(x, re.data(), pe));
    ASSERT_TRUE(held->Evaluate(x, rh.data(), ph));
    EXPECT_LT((re - rh).cwiseAbs().maxCoeff(), 1e-15 * (1 + re.cwiseAbs().maxCoeff()));
    for (int b = 0; b < 3; ++b) {
      const double diff = (je[b] - jh[b]).cwiseAbs().maxCoeff() / je[b].cwiseAbs().maxCoeff();
      std::cout << "held Jacobian, model " << which << " block " << b << ": " << diff << "\n";
      EXPECT_LT(diff, 1e-2) << "block " << b;
    }
  }
}

// The full-model shooting functor's Jacobian against central differences of its double
// evaluation (as for ShootingResidual), on the masses of InertialLog (inertia matters) with
// a moving start state, with and without continuity.
// Tolerance 1e-6 of the block's largest entry: the Coriolis part of the rate's Jacobian is
// itself a central difference inside the functor (residuals.h; ~1e-10 relative), and the
// outer difference adds ~1e-9.
TEST(GradientCheck, FullShootingResidual) {
  const Model m = TruthModel(kInertialMass);
  const SimulationLog& log = InertialLog();
  for (bool has_next : {false, true}) {
    SCOPED_TRACE(has_next);
    const int k0 = 205, len = 10;
    ceres::CostFunction* f = FullShootingResidual::Create(
        m, log.t.segment(k0, len + 1), log.q_true.middleRows(k0, len), log.u.middleRows(k0, len),
        2, has_next, 3.0, 0);
    Eigen::VectorXd s0(12), s1(12);
    s0 << log.q_true.row(k0).transpose(), log.qd.row(k0).transpose();
    s1 << log.q_true.row(k0 + len).transpose(), log.qd.row(k0 + len).transpose();
    s0.tail(6).array() += 0.01;
    Eigen::VectorXd theta = m.damping.diagonal().array().log() + 0.1;
    std::vector<Eigen::VectorXd> x = {s0, theta};
    if (has_next) x.push_back(s1);
    ExpectShootingJacobianMatchesCentralDifferences(f, x, 1e-6);
  }
}

// CachingCostFunction (residuals.h), the shooting residuals' base: a toy of two blocks
// that counts its evaluations and fails for p0[0] < 0. A residual-only evaluation followed
// by a Jacobian one at the same values (Ceres' trial, then its accepted point) integrates
// once and gives what a fresh object gives; a change of one bit in the second block
// evaluates again (a key over the first block only, or a tolerance, would return the
// stale residuals); a failure is remembered as a failure; a constant block (null Jacobian
// pointer) leaves the other's filled.
class CountingToy : public CachingCostFunction {
 public:
  CountingToy() {
    mutable_parameter_block_sizes()->assign({2, 1});
    set_num_residuals(2);
  }
  mutable int calls = 0;

 protected:
  bool EvaluateUncached(double const* const* p, double* r, double** jac) const override {
    ++calls;
    EXPECT_TRUE(jac != nullptr && jac[0] != nullptr && jac[1] != nullptr);
    if (p[0][0] < 0) return false;
    r[0] = p[0][0] * p[1][0];
    r[1] = p[0][1] + p[1][0] * p[1][0];
    const double j0[4] = {p[1][0], 0.0, 0.0, 1.0}, j1[2] = {p[0][0], 2 * p[1][0]};
    std::copy(j0, j0 + 4, jac[0]);
    std::copy(j1, j1 + 2, jac[1]);
    return true;
  }
};

TEST(CachingCostFunction, OneEvaluationPerPointAndNoStaleValues) {
  CountingToy f, fresh;
  double a[2] = {2.0, 3.0}, b[1] = {5.0};
  const double* p[2] = {a, b};
  double r[2], rf[2], ja[4], jb[2], jaf[4], jbf[2];
  double* jac[2] = {ja, jb};
  double* jacf[2] = {jaf, jbf};
  ASSERT_TRUE(f.Evaluate(p, r, nullptr));
  ASSERT_TRUE(f.Evaluate(p, r, jac));
  EXPECT_EQ(f.calls, 1);
  ASSERT_TRUE(fresh.Evaluate(p, rf, jacf));
  for (int i = 0; i < 2; ++i) EXPECT_EQ(r[i], rf[i]);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(ja[i], jaf[i]);
  for (int i = 0; i < 2; ++i) EXPECT_EQ(jb[i], jbf[i]);

  b[0] = std::nextafter(5.0, 6.0);  // one bit, in the second block
  ASSERT_TRUE(f.Evaluate(p, r, nullptr));
  EXPECT_EQ(f.calls, 2);
  EXPECT_EQ(r[0], 2.0 * b[0]);

  jb[0] = jb[1] = -1;
  double* only_first[2] = {ja, nullptr};
  ASSERT_TRUE(f.Evaluate(p, r, only_first));
  EXPECT_EQ(f.calls, 2);
  EXPECT_EQ(ja[0], b[0]);
  EXPECT_EQ(jb[0], -1);  // not written

  a[0] = -1.0;
  EXPECT_FALSE(f.Evaluate(p, r, nullptr));
  EXPECT_FALSE(f.Evaluate(p, r, jac));
  EXPECT_EQ(f.calls, 3);
}

// Where inertia matters (InertialLog: damping ratios from 0.1, printed below), the
// quasi-static fit of a noise-free full-model (1) log is biased and says
// so in a warning, while the full-model fit recovers the damping: with the integrator
// chosen automatically (SDIRK2 here, identify.h) to 3e-3 relative, the bound its rule
// states for SDIRK2's bias (0.04 z^2 at z <= 1/4; measured 9.8e-4), and with RK4 forced to
// 1e-4 (the CVODE log's tolerance and RK4's ~z^4 / 120 error; measured below).
TEST(Recovery, FullDynamicsDampingWhereInertiaMatters) {
  const Model truth = TruthModel(kInertialMass);
  Eigen::MatrixXd b;
  CalcMassMatrix<double, double>(truth, Eigen::VectorXd::Zero(6), &b);
  for (int i = 0; i < 6; ++i) {
    std::cout << "q" << i << ": zeta = "
              << truth.damping(i, i) / (2 * std::sqrt(truth.stiffness(i, i) * b(i, i))) << "\n";
  }
  // The damping stage alone, on the true stiffness (the holds are too short to settle).
  // The first two steps, 2 s of each (the fit's cost is in the stiff inertial modes: ~20
  // RK4 substeps per sample).
  IdentificationOptions o = ExactOptions();
  o.transient_window = 2.0;
  IdentLog log = ToIdentLog(InertialLog(), 0, 0);
#if defined(__SANITIZE_ADDRESS__)
  const int samples = 120;  // 1.2 s of the first step: ASan costs ~15x here
#else
  const int samples = 600;
#endif
  log.t.conservativeResize(samples);
  log.q.conservativeResize(samples, Eigen::NoChange);
  log.u.conservativeResize(samples, Eigen::NoChange);
  auto fit = [&](bool full_dynamics, IdentificationOptions::Integrator integrator) {
    IdentificationResult r;
    r.model = InitialGuess(truth);
    r.model.stiffness = truth.stiffness;
    o.full_dynamics = full_dynamics;
    o.integrator = integrator;
    IdentifyDamping({log}, o, &r);
    return r;
  };
  using Integrator = IdentificationOptions::Integrator;
  const IdentificationResult qs = fit(false, Integrator::kAuto);
  const IdentificationResult full = fit(true, Integrator::kAuto);
  const IdentificationResult rk4 = fit(true, Integrator::kRk4);
  auto worst = [&](const IdentificationResult& r) {
    double err = 0;
    for (int i = 0; i < 6; ++i) err = std::max(err, RelErr(r.model.damping(i, i), truth.damping(i, i)));
    const StageReport& s = r.stages.back();
    std::cout << "damping, worst relative error " << err << " (" << s.integrator << " x"
              << s.substeps << ", " << s.iterations << " iterations, " << s.seconds << " s)\n";
    return err;
  };
  const double qs_err = worst(qs), full_err = worst(full), rk4_err = worst(rk4);
  EXPECT_EQ(full.stages.back().integrator, "sdirk2");
  EXPECT_LT(full_err, 3e-3);
  EXPECT_LT(rk4_err, 1e-4);
  EXPECT_GT(qs_err, 0.05);
  bool warned = false;
  for (const auto& w : qs.warnings) warned |= w.find("inertia matters") != std::string::npos;
  EXPECT_TRUE(warned);
  for (const auto& w : full.warnings) EXPECT_EQ(w.find("inertia matters"), std::string::npos) << w;
}

// The statics functor at the true parameters is K q + G - A u of problems/ (sqrt-weighted).
TEST(StaticRestResidual, MatchesProblemsDynamics) {
  const Model m = TruthModel(0.1);
  const ParameterMap map = MakeParameterMap(m, StiffnessParametrisation::kPerCoordinate,
                                            ActuationParametrisation::kFixed, nullptr);
  Eigen::VectorXd q(6), u(6);
  q << 0.02, -0.01, 0.03, 0.015, -0.02, 0.01;
  u << 0.05, -0.05, 0.03, 0.02, -0.04, 0.05;
  Eigen::VectorXd f, g;
  Eigen::MatrixXd a;
  CalcElasticForces<double, double>(m, q, &f);
  CalcGravityForces<double, double>(m, q, &g);
  CalcActuationMatrix<double, double>(m, q, &a);
  const Eigen::VectorXd expected = 2.0 * (f + g - a * u);
  std::unique_ptr<ceres::CostFunction> cf(StaticRestResidual::Create(m, map, q, u, 2.0));
  Eigen::VectorXd theta = InitialLogStiffness(m, map);
  const double* p[] = {theta.data()};
  Eigen::VectorXd r(6);
  ASSERT_TRUE(cf->Evaluate(p, r.data(), nullptr));
  EXPECT_LT((r - expected).norm(), 1e-14 * (1 + expected.norm()));
}

// ---------------------------------------------------------------- exact recovery
// The whitened statics residual is J_q^-1 f at the functor's parameters, f = K q + f_stiff
// + G - A u of problems/ for the model with those parameters applied (ApplyStatics), J_q
// its q-Jacobian by central differences (h = 1e-6 m: truncation ~h^2 |f'''| ~ 1e-12 of J,
// round-off eps |f| / h ~ 1e-10; 1e-6 of |r| separates a wrong term, e.g. a missing
// stiffening or actuation derivative, which changes r by > 1e-3 here). The arm with
// stiffening and per-chamber gains at theta_a != 0, so that every precomputed term counts.
TEST(StaticRestResidual, WhitenedIsFirstOrderOutputError) {
  Model m = MakePaperArmModel();
  for (auto& s : m.segments) s.stiffening = 2.0;
  const ParameterMap map = MakeParameterMap(m, StiffnessParametrisation::kPerSegment,
                                            ActuationParametrisation::kPerChamber, nullptr);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(9, -0.004, 0.005);
  const Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(12, 0.0, 1e5);
  const Eigen::VectorXd theta_k = InitialLogStiffness(m, map).array() + 0.2;
  const Eigen::VectorXd theta_a = Eigen::VectorXd::LinSpaced(map.num_a(), -0.3, 0.3);
  const Model applied = ApplyStatics(m, map, theta_k, theta_a);
  auto force = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd f, g;
    Eigen::MatrixXd a;
    CalcElasticForces<double, double>(applied, x, &f);
    CalcGravityForces<double, double>(applied, x, &g);
    CalcActuationMatrix<double, double>(applied, x, &a);
    return Eigen::VectorXd(f + g - a * u);
  };
  Eigen::MatrixXd jq(9, 9);
  const double h = 1e-6;
  for (int c = 0; c < 9; ++c) {
    Eigen::VectorXd xp = q, xm = q;
    xp[c] += h;
    xm[c] -= h;
    jq.col(c) = (force(xp) - force(xm)) / (2 * h);
  }
  const Eigen::VectorXd expected = 3.0 * jq.partialPivLu().solve(force(q));
  std::unique_ptr<ceres::CostFunction> cf(StaticRestResidual::Create(m, map, q, u, 3.0, true));
  const double* p[] = {theta_k.data(), theta_a.data()};
  Eigen::VectorXd r(9);
  ASSERT_TRUE(cf->Evaluate(p, r.data(), nullptr));
  EXPECT_GT(expected.norm(), 1e-4);
  EXPECT_LT((r - expected).norm(), 1e-6 * expected.norm()) << r.transpose() << "\n"
                                                          << expected.transpose();
}

TEST(Recovery, ExactStiffnessFromNoiseFreeLog) {
  const Model truth = TruthModel(0.1);
  IdentificationOptions o = ExactOptions();
  o.transients = false;
  const IdentificationResult r =
      IdentifyStatics(InitialGuess(truth), {ToIdentLog(HeavyLog(), 0, 0)}, o);
  EXPECT_EQ(r.rest_phases.size(), 6u);
  ASSERT_EQ(r.parameters.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_LT(RelErr(r.model.stiffness(i, i), truth.stiffness(i, i)), 1e-6) << i;
    EXPECT_TRUE(r.parameters[i].identifiable);
  }
  EXPECT_LT(r.stages[0].rms_after, 1e-3 * r.stages[0].rms_before);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings[0];
}

// Statics and damping to 1e-6 from a noise-free log of model (2) (ModelTwoLog). The fit
// integrates with 16 RK4 substeps (h = 0.625 ms; worst damping error measured 1.5e-7)
// against the log's 64: with 8 substeps the worst is 2.6e-6 and with the default 2 it is
// larger still, the fit's own RK4 discretisation error (the same with exact
// sensitivities, which converge in 3 iterations instead of 9), not a fitting error.
TEST(Recovery, ExactStiffnessAndDampingFromModelTwo) {
  const Model truth = TruthModel(0.1);
  IdentificationOptions o = ExactOptions();
  o.substeps = 16;
  const IdentificationResult r =
      Identify(InitialGuess(truth), {ToIdentLog(ModelTwoLog(), 0, 0)}, o);
  ASSERT_EQ(r.parameters.size(), 12u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_LT(RelErr(r.model.stiffness(i, i), truth.stiffness(i, i)), 1e-6) << i;
    EXPECT_LT(RelErr(r.model.damping(i, i), truth.damping(i, i)), 1e-6) << i;
  }
  ASSERT_EQ(r.stages.size(), 2u);
  EXPECT_LT(r.stages[1].rms_after, 1e-3 * r.stages[1].rms_before);
  EXPECT_TRUE(r.stages[1].converged) << r.stages[1].termination;
}

// The equation-error start alone: on the noise-free log its trapezoid rule (10 ms steps
// against time constants D/K >= 0.06 s, the first intervals after a step carrying most of
// the increment and of the curvature) is accurate to a few percent (3.7 % measured at
// worst), close enough for the output-error fit to converge in a few iterations.
TEST(Recovery, EquationErrorDampingIsAGoodStart) {
  const Model truth = TruthModel(0.1);
  const IdentLog log = ToIdentLog(ModelTwoLog(), 0, 0);
  std::vector<std::pair<int, int>> windows;
  for (int s = 0; s < 6; ++s) windows.emplace_back(s * 400, s * 400 + 100);
  const Eigen::VectorXd d = EquationErrorDamping(truth, {&log}, {windows}, 1000);
  for (int i = 0; i < 6; ++i) EXPECT_LT(RelErr(d[i], truth.damping(i, i)), 5e-2) << i;
}

// ---------------------------------------------------------------- noisy logs
// Over Monte Carlo runs of parameter i: the sample standard deviation of the estimates
// over the mean reported standard error, and the two means.
struct SpreadOverSigma {
  double ratio = 0, mean = 0, mean_se = 0;
};
SpreadOverSigma CalcSpreadOverSigma(const std::vector<Eigen::VectorXd>& est,
                                    const std::vector<Eigen::VectorXd>& se, int i) {
  const int runs = static_cast<int>(est.size());
  SpreadOverSigma m;
  for (int run = 0; run < runs; ++run) {
    m.mean += est[run][i] / runs;
    m.mean_se += se[run][i] / runs;
  }
  double var = 0;
  for (int run = 0; run < runs; ++run) var += std::pow(est[run][i] - m.mean, 2) / (runs - 1);
  m.ratio = std::sqrt(var) / m.mean_se;
  return m;
}


TEST(Recovery, NoisyStiffnessWithinThreeSigmaAndMonteCarlo) {
  const Model truth = TruthModel(0.1);
  IdentificationOptions o;
  o.transients = false;
  o.rest.q_threshold = 1e-3;
  const double noise = 1e-4;
  const int runs = 30;
  std::vector<Eigen::VectorXd> est, se;
  int within1 = 0, beyond3 = 0, total = 0;
  for (int run = 0; run < runs; ++run) {
    const IdentificationResult r =
        IdentifyStatics(InitialGuess(truth), {ToIdentLog(HeavyLog(), noise, 100 + run)}, o);
    ASSERT_EQ(r.rest_phases.size(), 6u);
    Eigen::VectorXd e(6), s(6);
    for (int i = 0; i < 6; ++i) {
      e[i] = r.parameters[i].value;
      s[i] = r.parameters[i].std_error;
      ASSERT_TRUE(std::isfinite(s[i]));
      const double z = std::abs(e[i] - truth.stiffness(i, i)) / s[i];
      within1 += z < 1.0;
      beyond3 += z > 3.0;
      ++total;
      if (run == 0) {
        EXPECT_LT(z, 3.0) << "parameter " << i;
      }
    }
    est.push_back(e);
    se.push_back(s);
  }
  const double frac1 = static_cast<double>(within1) / total;
  std::cout << "Monte Carlo (" << runs << " runs): fraction within 1 sigma " << frac1
            << ", beyond 3 sigma " << beyond3 << "/" << total << "\n";
  EXPECT_GT(frac1, 0.55);
  EXPECT_LT(frac1, 0.82);
  EXPECT_LE(beyond3, 3);
  for (int i = 0; i < 6; ++i) {
    const SpreadOverSigma m = CalcSpreadOverSigma(est, se, i);
    const double ratio = m.ratio;
    std::cout << "  k" << i << ": spread/sigma = " << ratio << "\n";
    EXPECT_GT(ratio, 0.6) << i;
    EXPECT_LT(ratio, 1.6) << i;
  }
}

// Damping from noisy logs (0.1 mm on q, seeded), statics then damping on each: every run's
// estimates within 3 standard errors, and over the runs the standard errors match the
// spread (the damping's standard errors come from the Schur complement of the nuisance
// states, identify.cc, and are conditional on the identified K; K's own spread here is
// ~0.1 %, well below the damping's). 20 runs (3 under ASan, where one run costs ~10x; the
// first 3 runs' RMS z is checked in every build, below). Bands: with 20 runs the sample
// spread is uncertain by ~1/sqrt(2 * 19) = 16 %, so spread/sigma in [0.55, 1.6] is ~3
// of those; within 1 sigma 68 % expected, [0.5, 0.85] for 120 values.
TEST(Recovery, NoisyDampingMonteCarlo) {
  const Model truth = TruthModel(0.1);
  IdentificationOptions o;
  o.rest.q_threshold = 1e-3;
#if defined(__SANITIZE_ADDRESS__)
  const int runs = 3;
#else
  const int runs = 20;
#endif
  std::vector<Eigen::VectorXd> est, se;
  std::vector<double> z_first3;  // the first 3 runs' z, every build (below)
  int within1 = 0, beyond3 = 0, total = 0;
  for (int run = 0; run < runs; ++run) {
    const IdentificationResult r =
        Identify(InitialGuess(truth), {ToIdentLog(ModelTwoLog(), 1e-4, 500 + run)}, o);
    ASSERT_EQ(r.parameters.size(), 12u);
    if (run == 0) std::cout << "RK4 substeps chosen: " << r.stages[1].rk4_substeps << "\n";
    Eigen::VectorXd e(6), s(6);
    for (int i = 0; i < 6; ++i) {
      const auto& p = r.parameters[6 + i];
      ASSERT_TRUE(std::isfinite(p.std_error)) << p.name;
      EXPECT_LT(p.std_error, 0.05 * p.value) << p.name;
      e[i] = p.value;
      s[i] = p.std_error;
      const double z = std::abs(p.value - truth.damping(i, i)) / p.std_error;
      within1 += z < 1.0;
      beyond3 += z > 3.0;
      ++total;
      if (run < 3) z_first3.push_back(z);
      EXPECT_LT(z, 4.0) << p.name << " run " << run;
    }
    est.push_back(e);
    se.push_back(s);
  }
  const double frac1 = static_cast<double>(within1) / total;
  std::cout << "damping Monte Carlo (" << runs << " runs): within 1 sigma " << frac1
            << ", beyond 3 sigma " << beyond3 << "/" << total << "\n";
  // The standard errors' calibration on the 3 runs every build has (the ASan stage's only
  // runs; the same seeds in Release): rms_z3 = sqrt(mean z^2) over their 18 values, against
  // the truth (no degree of freedom lost to a sample mean, unlike spread/sigma, which 3
  // runs cannot test). For calibrated errors and independent z it is sqrt(chi2_18 / 18):
  // below 0.6 with probability 0.6 %, above 1.9 with 2e-7 (sampled, 2e7 draws). Measured
  // 1.127 (Release; the seeds are fixed, so one number). Standard errors off by 2x either
  // way give 0.56 or 2.25: outside [0.6, 1.9].
  double sum_z2 = 0;
  for (double z : z_first3) sum_z2 += z * z;
  ASSERT_EQ(z_first3.size(), 18u);
  const double rms_z3 = std::sqrt(sum_z2 / 18);
  std::cout << "  first 3 runs: RMS of z = (estimate - truth) / se over 18 values " << rms_z3 << "\n";
  EXPECT_GT(rms_z3, 0.6);
  EXPECT_LT(rms_z3, 1.9);
  // With 20 runs (Release) the spread of the estimates itself, per parameter. Under ASan
  // the 3 runs above are the statistical check (a spread over 3 runs has 2 degrees of
  // freedom: sigma uncertain by a factor of ~2).
  if (runs < 20) return;
  EXPECT_GT(frac1, 0.5);
  EXPECT_LT(frac1, 0.85);
  EXPECT_LE(beyond3, 3);
  for (int i = 0; i < 6; ++i) {
    const SpreadOverSigma m = CalcSpreadOverSigma(est, se, i);
    const double ratio = m.ratio;
    std::cout << "  d" << i << ": spread/sigma = " << ratio << ", sigma/value = "
              << m.mean_se / m.mean << "\n";
    EXPECT_GT(ratio, 0.55) << i;
    EXPECT_LT(ratio, 1.6) << i;
  }
}

// ---------------------------------------------------------------- identifiability
TEST(Identifiability, UnexcitedCoordinateIsReported) {
  const Model truth = TruthModel(1e-6);
  static const SimulationLog sim = SimulateSteps(TruthModel(1e-6), 4.0, true);
  std::vector<int> unexcited;
  for (int i = 0; i < 6; ++i) {
    if (sim.q_true.col(i).cwiseAbs().maxCoeff() < 1e-12) unexcited.push_back(i);
  }
  ASSERT_EQ(unexcited.size(), 3u);  // one bending direction of every segment
  IdentificationOptions o = ExactOptions();
  o.shooting_interval = 20;
  const IdentificationResult r = Identify(InitialGuess(truth), {ToIdentLog(sim, 0, 0)}, o);
  ASSERT_EQ(r.parameters.size(), 12u);
  for (int i = 0; i < 6; ++i) {
    const bool un = std::find(unexcited.begin(), unexcited.end(), i) != unexcited.end();
    EXPECT_EQ(r.parameters[i].identifiable, !un) << r.parameters[i].name;
    EXPECT_EQ(std::isnan(r.parameters[i].std_error), un) << r.parameters[i].name;
    EXPECT_EQ(r.parameters[6 + i].identifiable, !un) << r.parameters[6 + i].name;
    if (un) {  // an undetermined damping keeps the initial model's value
      EXPECT_EQ(r.model.damping(i, i), InitialGuess(truth).damping(i, i));
      EXPECT_EQ(r.parameters[6 + i].value, r.parameters[6 + i].initial);
    }
    if (!un) {
      EXPECT_LT(RelErr(r.model.stiffness(i, i), truth.stiffness(i, i)), 1e-6);
    }
  }
  bool warned = false;
  for (const auto& w : r.warnings) {
    if (w.find("not identifiable") != std::string::npos &&
        w.find("stiffness.q" + std::to_string(unexcited[0])) != std::string::npos) {
      warned = true;
    }
  }
  EXPECT_TRUE(warned);
}

// ---------------------------------------------------------------- priors
// Noise-free log with one bending direction of every segment unexcited (as above), every
// parameter given a prior (default_sd 0.2): the undetermined ones are flagged as before and
// take their prior's value with its standard error (se(ln v) = sd: the data add nothing),
// with a warning that says so; the determined ones are those of the fit without priors
// to 1e-6 (with a noise-free fit the prior weight s / sd is ~0).
TEST(Priors, UndeterminedParametersTakeTheirPriors) {
  const Model truth = TruthModel(1e-6);
  static const SimulationLog sim = SimulateSteps(TruthModel(1e-6), 4.0, true);
  IdentificationOptions o = ExactOptions();
  o.shooting_interval = 20;
  const Model init = InitialGuess(truth);
  const IdentificationResult plain = Identify(init, {ToIdentLog(sim, 0, 0)}, o);
  o.priors.default_sd = 0.2;
  const IdentificationResult r = Identify(init, {ToIdentLog(sim, 0, 0)}, o);
  ASSERT_EQ(r.parameters.size(), 12u);
  int undetermined = 0;
  for (int i = 0; i < 12; ++i) {
    const auto& p = r.parameters[i];
    EXPECT_EQ(p.prior_sd, 0.2) << p.name;
    EXPECT_EQ(p.prior_value, p.initial) << p.name;
    EXPECT_EQ(p.identifiable, plain.parameters[i].identifiable) << p.name;
    if (p.identifiable) {
      EXPECT_LT(RelErr(p.value, plain.parameters[i].value), 1e-6) << p.name;
    } else {
      ++undetermined;
      EXPECT_LT(RelErr(p.value, p.initial), 1e-9) << p.name;
      EXPECT_NEAR(p.std_error / p.value, 0.2, 1e-12) << p.name;
    }
  }
  EXPECT_EQ(undetermined, 6);  // 3 stiffnesses, 3 dampings
  int prior_warnings = 0;
  for (const auto& w : r.warnings) prior_warnings += w.find("come from its prior") != std::string::npos;
  EXPECT_GE(prior_warnings, 2) << "one per stage at least";
}

// The same log with 0.1 mm posture noise. Without priors an unexcited coordinate's
// stiffness is not flat under noise: the first-order output error couples it to the
// excited coordinates through J_q^-1, and the fit drifts it to ~0 (measured: 0.015 N/m
// against the initial 3; only the data-level "not excited" warning flags it), which then
// spoils the damping of the excited coordinates (0.265 against a true 0.3, 0.8 se) and
// makes the unexcited ones 0.0013 and 7e4. With priors (default_sd 0.2) every parameter is
// finite, the unexcited coordinates stay within half a prior sd of the prior's value with
// standard errors close to the prior's, and the excited ones are within 4 of their
// standard errors of the truth (measured <= 1.8).
TEST(Priors, NoisyUnexcitedCoordinatesStayAtTheirPriors) {
  const Model truth = TruthModel(1e-6);
  static const SimulationLog sim = SimulateSteps(TruthModel(1e-6), 4.0, true);
  std::vector<bool> unexcited(6);
  for (int i = 0; i < 6; ++i) unexcited[i] = sim.q_true.col(i).cwiseAbs().maxCoeff() < 1e-12;
  IdentificationOptions o;
  o.rest.q_threshold = 1e-3;
  o.priors.default_sd = 0.2;
  const IdentificationResult r = Identify(InitialGuess(truth), {ToIdentLog(sim, 1e-4, 9)}, o);
  ASSERT_EQ(r.parameters.size(), 12u);
  for (int i = 0; i < 12; ++i) {
    const auto& p = r.parameters[i];
    const double truth_value = i < 6 ? truth.stiffness(i, i) : truth.damping(i - 6, i - 6);
    std::cout << p.name << ": " << p.value << " +- " << p.std_error << " (truth " << truth_value
              << (p.identifiable ? ")" : ", not identifiable from the log)") << "\n";
    ASSERT_TRUE(std::isfinite(p.value) && std::isfinite(p.std_error)) << p.name;
    if (unexcited[i % 6]) {
      EXPECT_LT(std::abs(std::log(p.value / p.prior_value)), 0.5 * 0.2) << p.name;
      EXPECT_GT(p.std_error / p.value, 0.8 * 0.2) << p.name;
      EXPECT_LE(p.std_error / p.value, 0.2 * (1 + 1e-9)) << p.name;
    } else {
      EXPECT_LT(std::abs(p.value - truth_value), 4 * p.std_error) << p.name;
    }
  }
}

// A prior with the data's own precision halfway away: for a Gaussian posterior the
// marginal update of one parameter is the scalar one whatever the correlations (a Kalman
// update with H = e_i), so ln v moves to the midpoint of the data-only estimate and the
// prior mean and its standard error shrinks by sqrt(2). Noisy statics (0.1 mm, 6 holds)
// and noisy damping (model (2) log); the residual is nonlinear in ln v only through terms
// of relative size (shift) ~ 3 se ~ 1e-2 here, hence 5 % of se as the tolerance.
TEST(Priors, EqualPrecisionPriorMovesHalfway) {
  const Model truth = TruthModel(0.1);
  struct Case {
    const SimulationLog* log;
    bool transients;
    int parameter;
  };
  for (const Case& c : {Case{&HeavyLog(), false, 2}, Case{&ModelTwoLog(), true, 6 + 1}}) {
    SCOPED_TRACE(c.parameter);
    IdentificationOptions o;
    o.rest.q_threshold = 1e-3;
    o.transients = c.transients;
    const std::vector<IdentLog> logs = {ToIdentLog(*c.log, 1e-4, 77)};
    const IdentificationResult data = Identify(InitialGuess(truth), logs, o);
    const auto& p0 = data.parameters[c.parameter];
    ASSERT_TRUE(p0.identifiable);
    const double s = p0.std_error / p0.value;  // se of ln v
    ASSERT_GT(s, 0.0);
    const std::string key = p0.name.substr(0, p0.name.find(' '));
    o.priors.by_name[key] = {p0.value * std::exp(3 * s), s};
    const IdentificationResult post = Identify(InitialGuess(truth), logs, o);
    const auto& p1 = post.parameters[c.parameter];
    const double shift = std::log(p1.value / p0.value) / s;
    std::cout << p0.name << ": shift " << shift << " se (expected 1.5), se ratio "
              << (p1.std_error / p1.value) / s << " (expected 0.7071)\n";
    EXPECT_NEAR(shift, 1.5, 0.05);
    EXPECT_NEAR((p1.std_error / p1.value) / s, std::sqrt(0.5), 0.05 * std::sqrt(0.5));
    // Parameters without a prior report none.
    EXPECT_EQ(post.parameters[0].prior_sd == 0, c.parameter != 0);
  }
}

TEST(Priors, ParseAndNameErrors) {
  auto parse = [](const std::string& text) {
    return ParsePriors(YAML::Load(text), "arm.yaml", "identification.priors");
  };
  const Priors ok = parse("default_sd: 0.3\nstiffness.q0: {value: 4000, sd: 0.1}\n"
                          "damping.q2: {sd: 0.5}\n");
  EXPECT_EQ(ok.default_sd, 0.3);
  ASSERT_EQ(ok.by_name.size(), 2u);
  EXPECT_EQ(ok.by_name.at("stiffness.q0").value, 4000);
  EXPECT_EQ(FindPrior(ok, "damping.q2 (segment 2, dx)", 480).value, 480);
  EXPECT_EQ(FindPrior(ok, "damping.q2 (segment 2, dx)", 480).sd, 0.5);
  EXPECT_EQ(FindPrior(ok, "damping.q1 (segment 1, dy)", 480).sd, 0.3);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"[1, 2]", "identification.priors"},
      {"stiffness.q0: {sd: -1}", "identification.priors.stiffness.q0.sd"},
      {"stiffness.q0: {value: 0, sd: 1}", "identification.priors.stiffness.q0.value"},
      {"stiffness.q0: {value: 10}", "identification.priors.stiffness.q0.sd"},
      {"stiffness.q0: {sd: abc}", "identification.priors.stiffness.q0.sd"},
      {"stiffness.q0: {sd: 1, mean: 3}", "identification.priors.stiffness.q0"},
      {"stiffness.q0: 3", "identification.priors.stiffness.q0"},
      {"default_sd: -0.1", "identification.priors.default_sd"},
      {"\ndefault_sd: .nan", "identification.priors.default_sd"},
  };
  for (const auto& [text, field] : bad) {
    try {
      parse(text);
      ADD_FAILURE() << "no throw: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << text << ": " << e.what();
      EXPECT_EQ(e.file(), "arm.yaml");
    }
  }
  // A prior on a parameter the identification does not have.
  IdentificationOptions o;
  o.rest.q_threshold = 1e-3;
  o.transients = false;
  o.priors = parse("stiffness.q9: {sd: 0.1}");
  try {
    IdentifyStatics(InitialGuess(TruthModel(0.1)), {ToIdentLog(HeavyLog(), 0, 0)}, o);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "identification.priors.stiffness.q9");
    EXPECT_NE(std::string(e.what()).find("stiffness.q5"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------- bad logs
TEST(BadLogs, NoRestPhaseThrows) {
  IdentLog log = ToIdentLog(HeavyLog(), 0, 0);
  log.t.conservativeResize(50);
  log.q.conservativeResize(50, Eigen::NoChange);
  log.u.conservativeResize(50, Eigen::NoChange);
  IdentificationOptions o = ExactOptions();
  try {
    IdentifyStatics(InitialGuess(TruthModel(0.1)), {log}, o);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no rest phase"), std::string::npos) << e.what();
  }
}

TEST(BadLogs, ColumnsAndLength) {
  const std::string path = ::testing::TempDir() + "/ident_bad.csv";
  {
    std::ofstream f(path);
    f << "t,q0,q1,u0\n0,0,0,0\n0.01,0,0,0\n";
  }
  try {
    ReadIdentLog(path, 2, 2, 1);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected 2"), std::string::npos) << e.what();
  }
  try {
    ReadIdentLog(path, 3, 1, 1);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("q columns: expected 3"), std::string::npos);
  }
  try {
    ReadIdentLog(path, 2, 1, 10);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("too short"), std::string::npos);
  }
  EXPECT_EQ(ReadIdentLog(path, 2, 1, 1).samples(), 2);
}

}  // namespace
}  // namespace softdob
