// The multiple-shooting residual of residuals.h. This is the one file that includes
// problems/dynamics_impl.h, to instantiate G(q), A(q) and the elastic forces for the Jet
// type of ShootingResidual::Create().
#include <ceres/ceres.h>
#include <glog/logging.h>

#include "identification/residuals.h"
#include "problems/dynamics_impl.h"

namespace softdob {

using ShootingJet = ceres::Jet<double, ShootingResidual::kStride>;

template void CalcGravityForces<ShootingJet, double>(const Model&, const VectorX<ShootingJet>&,
                                                     VectorX<ShootingJet>*);
template void CalcActuationMatrix<ShootingJet, double>(const Model&,
                                                       const VectorX<ShootingJet>&,
                                                       MatrixX<ShootingJet>*);
template void CalcElasticForces<ShootingJet, double>(const Model&, const VectorX<ShootingJet>&,
                                                     VectorX<ShootingJet>*);

ShootingResidual::ShootingResidual(const Model& model, const Eigen::VectorXd& t,
                                   const Eigen::MatrixXd& q, const Eigen::MatrixXd& u,
                                   int substeps, bool has_next, double continuity_weight)
    : model_(model),
      t_(t),
      q_(q),
      u_(u),
      substeps_(substeps),
      has_next_(has_next),
      continuity_weight_(continuity_weight) {
  CHECK_GE(q.rows(), 1);
  CHECK_EQ(t.size(), q.rows() + 1) << "ShootingResidual: t expected " << q.rows() + 1
                                   << ", got " << t.size();
  CHECK_EQ(u.rows(), q.rows());
  CHECK_EQ(q.cols(), model.nq());
  CHECK_EQ(u.cols(), model.nu());
  CHECK_GE(substeps, 1);
}

int ShootingResidual::num_residuals() const {
  return model_.nq() * (static_cast<int>(q_.rows()) + (has_next_ ? 1 : 0));
}

template <typename T>
void ShootingResidual::Rate(const Eigen::Matrix<T, Eigen::Dynamic, 1>& x,
                            const Eigen::VectorXd& u,
                            const Eigen::Matrix<T, Eigen::Dynamic, 1>& inv_d,
                            Eigen::Matrix<T, Eigen::Dynamic, 1>* xd) const {
  VectorX<T> f, g;
  MatrixX<T> a;
  CalcElasticForces<T, double>(model_, x, &f);
  CalcGravityForces<T, double>(model_, x, &g);
  CalcActuationMatrix<T, double>(model_, x, &a);
  // qd = D^-1 (-K q - f_stiff - G + A u), eq. (2) without tau_ext
  *xd = (a * u.template cast<T>() - f - g).cwiseProduct(inv_d);
}

template <typename T>
bool ShootingResidual::operator()(T const* const* p, T* r) const {
  const int nq = model_.nq();
  using Vec = Eigen::Matrix<T, Eigen::Dynamic, 1>;
  Vec x = Eigen::Map<const Vec>(p[0], nq);
  Vec inv_d(nq);
  for (int i = 0; i < nq; ++i) inv_d[i] = exp(-p[1][i]);
  Vec k1, k2, k3, k4;
  const int length = static_cast<int>(q_.rows());
  for (int m = 0; m < length; ++m) {
    for (int i = 0; i < nq; ++i) r[m * nq + i] = x[i] - T(q_(m, i));
    if (m == length - 1 && !has_next_) break;
    const Eigen::VectorXd u = u_.row(m).transpose();
    const double h = (t_[m + 1] - t_[m]) / substeps_;
    for (int s = 0; s < substeps_; ++s) {
      // Classical RK4 step of eq. (2)
      Rate<T>(x, u, inv_d, &k1);
      Rate<T>(Vec(x + T(0.5 * h) * k1), u, inv_d, &k2);
      Rate<T>(Vec(x + T(0.5 * h) * k2), u, inv_d, &k3);
      Rate<T>(Vec(x + T(h) * k3), u, inv_d, &k4);
      x += T(h / 6.0) * (k1 + T(2.0) * k2 + T(2.0) * k3 + k4);
    }
  }
  if (has_next_) {
    for (int i = 0; i < nq; ++i) {
      r[length * nq + i] = T(continuity_weight_) * (x[i] - p[2][i]);
    }
  }
  return true;
}

template bool ShootingResidual::operator()<double>(double const* const*, double*) const;
template bool ShootingResidual::operator()<ShootingJet>(ShootingJet const* const*,
                                                        ShootingJet*) const;

ceres::CostFunction* ShootingResidual::Create(const Model& model, const Eigen::VectorXd& t,
                                              const Eigen::MatrixXd& q,
                                              const Eigen::MatrixXd& u, int substeps,
                                              bool has_next, double continuity_weight) {
  auto* functor = new ShootingResidual(model, t, q, u, substeps, has_next, continuity_weight);
  auto* f = new ceres::DynamicAutoDiffCostFunction<ShootingResidual, kStride>(functor);
  f->AddParameterBlock(model.nq());
  f->AddParameterBlock(model.nq());
  if (has_next) f->AddParameterBlock(model.nq());
  f->SetNumResiduals(functor->num_residuals());
  return f;
}

}  // namespace softdob
