#include "identification/residuals.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>

#include "problems/dynamics.h"

namespace softdob {

StaticRestResidual::StaticRestResidual(const Model& model, const ParameterMap& map,
                                       const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                                       double weight, const Eigen::MatrixXd& whitening)
    : q_(q), k_index_(map.k_index), a_index_(map.a_index), num_a_(map.num_a()), weight_(weight),
      whitening_(whitening) {
  if (whitening.size() > 0) {
    CHECK_EQ(whitening.rows(), model.nq());
    CHECK_EQ(whitening.cols(), model.nq());
  }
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
                                                const Eigen::VectorXd& u, double weight,
                                                const Eigen::MatrixXd& whitening) {
  auto* f = new ceres::DynamicAutoDiffCostFunction<StaticRestResidual, kStride>(
      new StaticRestResidual(model, map, q, u, weight, whitening));
  f->AddParameterBlock(map.num_k());
  if (map.num_a() > 0) f->AddParameterBlock(map.num_a());
  f->SetNumResiduals(model.nq());
  return f;
}

Eigen::MatrixXd StaticWhitening(const Model& model, const Eigen::VectorXd& q,
                                const Eigen::VectorXd& u) {
  using J1 = ceres::Jet<double, 1>;
  const int nq = model.nq();
  Eigen::MatrixXd jq(nq, nq);
  for (int c = 0; c < nq; ++c) {
    VectorX<J1> x = q.cast<J1>();
    x[c].v[0] = 1.0;
    VectorX<J1> f, g;
    MatrixX<J1> a;
    CalcElasticForces<J1, double>(model, x, &f);
    CalcGravityForces<J1, double>(model, x, &g);
    CalcActuationMatrix<J1, double>(model, x, &a);
    const VectorX<J1> r = f + g - a * u.cast<J1>();
    for (int i = 0; i < nq; ++i) jq(i, c) = r[i].v[0];
  }
  const Eigen::MatrixXd cov = jq * jq.transpose();
  const Eigen::LLT<Eigen::MatrixXd> llt(cov);
  CHECK(llt.info() == Eigen::Success) << "StaticWhitening: singular J_q";
  return llt.matrixL().solve(Eigen::MatrixXd::Identity(nq, nq));
}

}  // namespace softdob
