#include "problems/statics.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include "problems/internal/dynamics_impl.h"

namespace softdob {
namespace {

// r(q) = K q (+ stiffening) + G(q) - A(q) u - tau_ext
struct StaticResidual {
  const Model* model;
  Eigen::VectorXd u, tau;

  template <typename T>
  bool operator()(T const* const* params, T* residual) const {
    const int nq = model->nq();
    const VectorX<T> q = Eigen::Map<const VectorX<T>>(params[0], nq);
    VectorX<T> G, elastic;
    MatrixX<T> A;
    CalcGravityForces(*model, q, &G);
    CalcActuationMatrix(*model, q, &A);
    CalcElasticForces(*model, q, &elastic);
    const VectorX<T> r = elastic + G - A * u.cast<T>() - tau.cast<T>();
    for (int i = 0; i < nq; ++i) residual[i] = r[i];
    return true;
  }
};

}  // namespace

StaticSolution SolveStaticEquilibrium(const Model& model, const Eigen::VectorXd& u,
                                      const Eigen::VectorXd& tau_ext,
                                      const Eigen::VectorXd& q_init) {
  const int nq = model.nq();
  CHECK_EQ(u.size(), model.nu()) << "u: expected " << model.nu() << ", got " << u.size();
  StaticSolution sol;
  sol.q = q_init.size() ? q_init : Eigen::VectorXd::Zero(nq);
  CHECK_EQ(sol.q.size(), nq) << "q_init: expected " << nq << ", got " << sol.q.size();
  auto* functor = new StaticResidual{&model, u, tau_ext.size() ? tau_ext : Eigen::VectorXd::Zero(nq)};
  CHECK_EQ(functor->tau.size(), nq) << "tau_ext: expected " << nq << ", got " << tau_ext.size();
  auto* cost = new ceres::DynamicAutoDiffCostFunction<StaticResidual, 4>(functor);
  cost->AddParameterBlock(nq);
  cost->SetNumResiduals(nq);
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, sol.q.data());
  ceres::Solver::Options options;
  options.max_num_iterations = 200;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-14;
  options.linear_solver_type = ceres::DENSE_QR;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  sol.iterations = static_cast<int>(summary.iterations.size());
  sol.message = summary.message;
  sol.residual_norm = std::sqrt(2.0 * summary.final_cost);
  sol.converged = summary.IsSolutionUsable() && sol.residual_norm < 1e-9;
  return sol;
}

}  // namespace softdob
