#include "identification/residuals.h"

#include <glog/logging.h>

#include "problems/dynamics.h"

namespace softdob {

StaticRestResidual::StaticRestResidual(const Model& model, const ParameterMap& map,
                                       const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                                       double weight)
    : q_(q), k_index_(map.k_index), a_index_(map.a_index), num_a_(map.num_a()), weight_(weight) {
  CHECK_EQ(q.size(), model.nq()) << "StaticRestResidual: q expected " << model.nq() << ", got "
                                 << q.size();
  CHECK_EQ(u.size(), model.nu()) << "StaticRestResidual: u expected " << model.nu() << ", got "
                                 << u.size();
  Eigen::VectorXd g;
  CalcGravityForces<double, double>(model, q, &g);
  g_ = g;
  Eigen::MatrixXd a;
  CalcActuationMatrix<double, double>(model, q, &a);
  au_ = a * u.asDiagonal();
  Eigen::MatrixXd k_off = model.stiffness;
  k_off.diagonal().setZero();
  k_offdiag_q_ = k_off * q;
  for (int s = 0; s < model.num_segments(); ++s) {
    if (model.segments[s].stiffening != 0.0) {
      stiffening_.push_back({model.offset(s), model.segments[s].stiffening,
                             model.segments[s].radius});
    }
  }
}

ceres::CostFunction* StaticRestResidual::Create(const Model& model, const ParameterMap& map,
                                                const Eigen::VectorXd& q,
                                                const Eigen::VectorXd& u, double weight) {
  auto* f = new ceres::DynamicAutoDiffCostFunction<StaticRestResidual, kStride>(
      new StaticRestResidual(model, map, q, u, weight));
  f->AddParameterBlock(map.num_k());
  if (map.num_a() > 0) f->AddParameterBlock(map.num_a());
  f->SetNumResiduals(model.nq());
  return f;
}

}  // namespace softdob
