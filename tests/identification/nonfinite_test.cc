// Every cost function of identification/ returns false (a rejected step) instead of handing
// Ceres a non-finite residual or Jacobian (residuals.h, EvaluationIsFinite): diverging
// trial steps of both shooting residuals and an overflowing statics residual are rejected,
// Ceres prints no "Error in evaluating the ResidualBlock" table, and a fit started far
// away converges through rejected steps.
#include <ceres/ceres.h>
#include <glog/logging.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "identification/internal/residuals.h"
#include "identification/parametrisation.h"
#include "model_two_logs.h"

namespace softdob {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Counts glog messages (any severity) that contain Ceres' table header.
class ResidualBlockErrorSink : public google::LogSink {
 public:
  ResidualBlockErrorSink() { google::AddLogSink(this); }
  ~ResidualBlockErrorSink() override { google::RemoveLogSink(this); }
  void send(google::LogSeverity, const char*, const char*, int, const google::LogMessageTime&,
            const char* message, size_t length) override {
    if (std::string(message, length).find("Error in evaluating the ResidualBlock") !=
        std::string::npos) {
      ++count;
    }
  }
  std::atomic<int> count{0};
};

// One evaluation of f at x, with every Jacobian block when `jacobians`.
struct Evaluation {
  bool ok = false;
  bool finite = true;  // residuals and Jacobians
};
Evaluation EvaluateAt(const ceres::CostFunction& f, const std::vector<Eigen::VectorXd>& x,
                      bool jacobians) {
  const int nr = f.num_residuals();
  std::vector<const double*> p;
  std::vector<RowMajor> jac;
  std::vector<double*> jp;
  for (const auto& v : x) {
    p.push_back(v.data());
    jac.emplace_back(nr, v.size());
    jp.push_back(jac.back().data());
  }
  Eigen::VectorXd r(nr);
  Evaluation e;
  e.ok = f.Evaluate(p.data(), r.data(), jacobians ? jp.data() : nullptr);
  e.finite = r.allFinite();
  for (size_t b = 0; jacobians && b < jac.size(); ++b) e.finite = e.finite && jac[b].allFinite();
  return e;
}

// Evaluates `f` (taking ownership) in a ceres::Problem at x: whether it could, and how many
// "Error in evaluating the ResidualBlock" tables Ceres logged.
std::pair<bool, int> EvaluateInProblem(ceres::CostFunction* f, std::vector<Eigen::VectorXd> x) {
  ResidualBlockErrorSink sink;
  ceres::Problem problem;
  std::vector<double*> p;
  for (auto& v : x) p.push_back(v.data());
  problem.AddResidualBlock(f, nullptr, p);
  double cost = 0;
  std::vector<double> r, g;
  ceres::CRSMatrix jac;
  const bool ok = problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, &r, &g, &jac);
  return {ok, sink.count.load()};
}

// A cost function that hands Ceres a NaN and returns true, as the shooting residuals did
// before residuals.h's check.
class NanButTrue : public ceres::SizedCostFunction<1, 1> {
 public:
  bool Evaluate(double const* const*, double* r, double** j) const override {
    r[0] = std::numeric_limits<double>::quiet_NaN();
    if (j != nullptr && j[0] != nullptr) j[0][0] = 1.0;
    return true;
  }
};

// The control for every "tables == 0" below: Ceres does print its table, once, for a NaN
// returned as a success, and the sink sees it (glog's minloglevel at WARNING or below).
TEST(NonFinite, TheSinkSeesCeresTableForANanReturnedAsSuccess) {
  ASSERT_LE(FLAGS_minloglevel, google::GLOG_WARNING);
  const auto [ok, tables] = EvaluateInProblem(new NanButTrue, {Eigen::VectorXd::Ones(1)});
  EXPECT_FALSE(ok);
  EXPECT_EQ(tables, 1);
}

// Six 1.5 s holds of model (2) (16 RK4 substeps per sample: ~1e-9 relative), and 20
// samples of it from the second step.
struct ModelTwoWindow {
  ModelTwoWindow() {
    const SimulationLog& log = Log();
    t = log.t.segment(k0, len + 1);
    q = log.q_true.middleRows(k0, len);
    u = log.u.middleRows(k0, len);
    s0 = q.row(0).transpose();
    s1 = log.q_true.row(k0 + len).transpose();
    theta_d = model.damping.diagonal().array().log();
  }
  static const SimulationLog& Log() {
    static const SimulationLog log =
        test::IntegrateModelTwo(test::TruthModel(0.1), test::StepInputs(), 1.5, 16);
    return log;
  }
  static constexpr int k0 = 150, len = 20;
  Model model = test::TruthModel(0.1);
  Eigen::VectorXd t;
  Eigen::MatrixXd q, u;
  Eigen::VectorXd s0, s1, theta_d;
};

// Model (2): a damping 1e-17 of the truth (theta_d - 40) makes the rate ~1e18 1/s, and a
// sample interval of 1000 s makes h |lambda| ~ 1e4 for the true damping: both overflow the
// RK4 chain (each step multiplies by ~z^4 / 24). At the truth the residual evaluates.
// Across a sweep of damping offsets no evaluation that returns true has a non-finite
// value; through a ceres::Problem the rejected one is a plain failure, without Ceres'
// table (which it printed for each such block before residuals.h's check).
TEST(NonFinite, DivergingModelTwoShootingIsRejected) {
  const ModelTwoWindow w;
  auto make = [&](const Eigen::VectorXd& t, bool has_next) {
    return std::unique_ptr<ceres::CostFunction>(
        ShootingResidual::Create(w.model, t, w.q, w.u, 1, has_next, 10.0, 0));
  };
  const Eigen::VectorXd theta_bad = w.theta_d.array() - 40.0;
  for (bool has_next : {false, true}) {
    SCOPED_TRACE(has_next);
    const auto f = make(w.t, has_next);
    std::vector<Eigen::VectorXd> x = {w.s0, w.theta_d};
    if (has_next) x.push_back(w.s1);
    for (bool jac : {false, true}) {
      EXPECT_TRUE(EvaluateAt(*f, x, jac).ok);
      x[1] = theta_bad;
      EXPECT_FALSE(EvaluateAt(*f, x, jac).ok);
      x[1] = w.theta_d;
      const auto huge = make(Eigen::VectorXd(w.t * 1e5), has_next);
      EXPECT_FALSE(EvaluateAt(*huge, x, jac).ok);
    }
    int rejected = 0;
    for (double offset = 0; offset >= -40; offset -= 2.5) {
      x[1] = w.theta_d.array() + offset;
      const Evaluation e = EvaluateAt(*f, x, true);
      rejected += !e.ok;
      EXPECT_TRUE(!e.ok || e.finite) << "offset " << offset;
    }
    EXPECT_GT(rejected, 3);  // the sweep reaches the diverging region
    std::vector<Eigen::VectorXd> bad = {w.s0, theta_bad};
    if (has_next) bad.push_back(w.s1);
    const auto [ok, tables] = EvaluateInProblem(make(w.t, has_next).release(), bad);
    EXPECT_FALSE(ok);
    EXPECT_EQ(tables, 0);
  }
}

// The full model (1) on the paper's robot with real masses: its fastest inertial mode needs
// hundreds of RK4 substeps per 10 ms sample (identify.cc ChooseSubsteps), so one substep
// diverges over 20 samples, with and without continuity (and through a ceres::Problem
// without Ceres' table). No accepted evaluation of a substep sweep (1..8) is non-finite.
TEST(NonFinite, DivergingFullShootingIsRejected) {
  const Model m = MakePaperSimulationModel();
  const int nq = m.nq(), len = 20;
  const Eigen::MatrixXd q = Eigen::MatrixXd::Constant(len, nq, 0.01);
  const Eigen::MatrixXd u = Eigen::MatrixXd::Constant(len, m.nu(), 0.01);
  Eigen::VectorXd s0 = Eigen::VectorXd::Zero(2 * nq);
  s0.head(nq).setConstant(0.01);
  const Eigen::VectorXd theta_d = m.damping.diagonal().array().log();
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(len + 1, 0.0, 0.01 * len);
  for (bool has_next : {false, true}) {
    SCOPED_TRACE(has_next);
    std::vector<Eigen::VectorXd> x = {s0, theta_d};
    if (has_next) x.push_back(s0);
    int rejected = 0;
    for (int substeps : {1, 2, 8}) {
      std::unique_ptr<ceres::CostFunction> f(
          FullShootingResidual::Create(m, t, q, u, substeps, has_next, 10.0, 0));
      for (bool jac : {false, true}) {
        const Evaluation e = EvaluateAt(*f, x, jac);
        rejected += !e.ok;
        EXPECT_TRUE(!e.ok || e.finite) << substeps << " substeps";
        if (substeps == 1) {
          EXPECT_FALSE(e.ok);
        }
      }
    }
    EXPECT_GT(rejected, 1);
    const auto [ok, tables] = EvaluateInProblem(
        FullShootingResidual::Create(m, t, q, u, 1, has_next, 10.0, 0), x);
    EXPECT_FALSE(ok);
    EXPECT_EQ(tables, 0);
  }
}

// The statics residual at ln K = 800 (exp overflows): rejected as a double evaluation and
// as an autodiff one (its Jets' derivatives checked too); at the model's K it evaluates.
TEST(NonFinite, OverflowingStaticsResidualIsRejected) {
  const Model m = test::TruthModel(0.1);
  const ParameterMap map = MakeParameterMap(m, StiffnessParametrisation::kPerCoordinate,
                                            ActuationParametrisation::kFixed, nullptr);
  Eigen::VectorXd q(6), u(6);
  q << 0.02, -0.01, 0.03, 0.015, -0.02, 0.01;
  u << 0.05, -0.05, 0.03, 0.02, -0.04, 0.05;
  for (bool whiten : {false, true}) {
    SCOPED_TRACE(whiten);
    std::unique_ptr<ceres::CostFunction> f(StaticRestResidual::Create(m, map, q, u, 1.0, whiten));
    const Eigen::VectorXd theta = InitialLogStiffness(m, map);
    Eigen::VectorXd bad = theta;
    bad[2] = 800;
    for (bool jac : {false, true}) {
      EXPECT_TRUE(EvaluateAt(*f, {theta}, jac).ok);
      EXPECT_FALSE(EvaluateAt(*f, {bad}, jac).ok);
    }
    const auto [ok, tables] =
        EvaluateInProblem(StaticRestResidual::Create(m, map, q, u, 1.0, whiten), {bad});
    EXPECT_FALSE(ok);
    EXPECT_EQ(tables, 0);
  }
}

// Delegates to a cost function and counts its rejections and any non-finite output it
// returned as a success (which would reach Ceres).
class CountingCostFunction : public ceres::CostFunction {
 public:
  CountingCostFunction(ceres::CostFunction* f, std::atomic<int>* rejected,
                       std::atomic<int>* non_finite)
      : f_(f), rejected_(rejected), non_finite_(non_finite) {
    *mutable_parameter_block_sizes() = f->parameter_block_sizes();
    set_num_residuals(f->num_residuals());
  }
  bool Evaluate(double const* const* p, double* r, double** jac) const override {
    if (!f_->Evaluate(p, r, jac)) {
      ++*rejected_;
      return false;
    }
    if (!EvaluationIsFinite(*f_, r, jac)) ++*non_finite_;
    return true;
  }

 private:
  std::unique_ptr<ceres::CostFunction> f_;
  std::atomic<int>* rejected_;
  std::atomic<int>* non_finite_;
};

// Output-error fit of the damping alone on the noise-free model-(2) log (its first three
// 1.5 s holds, one shooting chain each, start states at the samples; the identification's
// held rate Jacobian, refreshed every 10 samples), started at 3000x the true damping
// (theta_d + 8, where the transients are almost flat): Gauss-Newton's steps overshoot to
// dampings whose transients diverge (6 rejected evaluations measured; from theta_d + 3 or
// + 5 none), which the residual rejects, and Levenberg-Marquardt shrinks its radius and
// converges to the truth. Tolerance 1e-4: the fit integrates with RK4 at 4 substeps
// against the log's 16, a discretisation error of ~(h K / 4 D)^4 / 120 ~ 1e-7 per step
// that biases D by 4.3e-5 at worst (measured; the same from a start at the truth, so it is
// the integrator's bias, not the path through rejected steps).
TEST(NonFinite, FitFromFarAwayConvergesThroughRejectedSteps) {
  const Model truth = test::TruthModel(0.1);
  const SimulationLog& log = ModelTwoWindow::Log();
  const int nq = 6, len = 149;
  std::atomic<int> rejected{0}, non_finite{0};
  Eigen::VectorXd theta_d = truth.damping.diagonal().array().log() + 8.0;
  std::vector<Eigen::VectorXd> starts;
  starts.reserve(3);
  ceres::Problem problem;
  for (int s = 0; s < 3; ++s) {
    const int k0 = 150 * s;
    starts.push_back(log.q_true.row(k0).transpose());
    auto* f = ShootingResidual::Create(truth, log.t.segment(k0, len + 1),
                                       log.q_true.middleRows(k0, len), log.u.middleRows(k0, len),
                                       4, false, 1.0, 10);
    problem.AddResidualBlock(new CountingCostFunction(f, &rejected, &non_finite), nullptr,
                             starts.back().data(), theta_d.data());
  }
  ResidualBlockErrorSink sink;
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.logging_type = ceres::SILENT;
  so.max_num_iterations = 100;
  so.function_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  double worst = 0;
  for (int i = 0; i < nq; ++i) {
    worst = std::max(worst, std::abs(std::exp(theta_d[i]) / truth.damping(i, i) - 1));
  }
  std::cout << summary.BriefReport() << "\nrejected evaluations " << rejected
            << ", unsuccessful steps " << summary.num_unsuccessful_steps
            << ", worst damping error " << worst << "\n";
  EXPECT_EQ(summary.termination_type, ceres::CONVERGENCE) << summary.message;
  EXPECT_GT(rejected.load(), 0);  // the fit did pass through diverging trial steps
  EXPECT_EQ(non_finite.load(), 0);
  EXPECT_EQ(sink.count.load(), 0);
  EXPECT_LT(worst, 1e-4);
}

}  // namespace
}  // namespace softdob
