#include "identification/internal/residuals.h"

#include <glog/logging.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "problems/dynamics.h"

namespace softdob {

StaticRestResidual::StaticRestResidual(const Model& model, const ParameterMap& map,
                                       const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                                       double weight, bool whiten)
    : q_(q), k_index_(map.k_index), a_index_(map.a_index), num_a_(map.num_a()), weight_(weight),
      whiten_(whiten) {
  const int nq = model.nq();
  CHECK_EQ(q.size(), nq) << "StaticRestResidual: q expected " << nq << ", got " << q.size();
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
    const double c = model.segments[s].stiffening;
    if (c == 0.0) continue;
    const int o = model.offset(s);
    const double d2 = model.segments[s].radius * model.segments[s].radius;
    const double x = q[o], y = q[o + 1];
    const double theta2 = (x * x + y * y) / d2;
    Eigen::Matrix2d dq;
    dq << theta2 + 2 * x * x / d2, 2 * x * y / d2, 2 * x * y / d2, theta2 + 2 * y * y / d2;
    stiffening_.push_back({o, c, model.segments[s].radius, c * dq});
  }
  if (!whiten) return;
  // dG/dq and d(A u)/dq per column: one ceres::Jet<double, 1> pass per coordinate.
  using J1 = ceres::Jet<double, 1>;
  jq_fixed_ = k_off;
  jq_actuation_.assign(num_a_, Eigen::MatrixXd::Zero(nq, nq));
  for (int c = 0; c < nq; ++c) {
    VectorX<J1> x = q.cast<J1>();
    x[c].v[0] = 1.0;
    VectorX<J1> gj;
    MatrixX<J1> aj;
    CalcGravityForces<J1, double>(model, x, &gj);
    CalcActuationMatrix<J1, double>(model, x, &aj);
    for (int i = 0; i < nq; ++i) {
      jq_fixed_(i, c) += gj[i].v[0];
      for (int j = 0; j < static_cast<int>(a_index_.size()); ++j) {
        const double d = aj(i, j).v[0] * u[j];
        if (a_index_[j] < 0) {
          jq_fixed_(i, c) -= d;
        } else {
          jq_actuation_[a_index_[j]](i, c) += d;
        }
      }
    }
  }
}

ceres::CostFunction* StaticRestResidual::Create(const Model& model, const ParameterMap& map,
                                                const Eigen::VectorXd& q,
                                                const Eigen::VectorXd& u, double weight,
                                                bool whiten) {
  auto* f = new ceres::DynamicAutoDiffCostFunction<StaticRestResidual, kStride>(
      new StaticRestResidual(model, map, q, u, weight, whiten));
  f->AddParameterBlock(map.num_k());
  if (map.num_a() > 0) f->AddParameterBlock(map.num_a());
  f->SetNumResiduals(model.nq());
  return f;
}

bool CachingCostFunction::Evaluate(double const* const* p, double* r, double** jac) const {
  const std::vector<int32_t>& sizes = parameter_block_sizes();
  const int nr = num_residuals();
  int n = 0;
  for (int s : sizes) n += s;
  bool same = valid_ && static_cast<int>(key_.size()) == n;
  for (int b = 0, o = 0; same && b < static_cast<int>(sizes.size()); o += sizes[b++]) {
    same = std::memcmp(p[b], key_.data() + o, sizes[b] * sizeof(double)) == 0;
  }
  if (!same) {
    valid_ = false;
    key_.resize(n);
    for (int b = 0, o = 0; b < static_cast<int>(sizes.size()); o += sizes[b++]) {
      std::copy(p[b], p[b] + sizes[b], key_.begin() + o);
    }
    residuals_.resize(nr);
    jacobians_.resize(sizes.size());
    std::vector<double*> blocks(sizes.size());
    for (size_t b = 0; b < sizes.size(); ++b) {
      jacobians_[b].resize(static_cast<size_t>(nr) * sizes[b]);
      blocks[b] = jacobians_[b].data();
    }
    ok_ = EvaluateUncached(p, residuals_.data(), blocks.data());
    valid_ = true;
  }
  if (!ok_) return false;
  std::copy(residuals_.begin(), residuals_.end(), r);
  if (jac != nullptr) {
    for (size_t b = 0; b < sizes.size(); ++b) {
      if (jac[b] != nullptr) std::copy(jacobians_[b].begin(), jacobians_[b].end(), jac[b]);
    }
  }
  return true;
}

bool EvaluationIsFinite(const ceres::CostFunction& f, const double* r,
                        double const* const* jac) {
  const int nr = f.num_residuals();
  if (!AllFinite(r, nr)) return false;
  if (jac == nullptr) return true;
  const std::vector<int32_t>& sizes = f.parameter_block_sizes();
  for (size_t b = 0; b < sizes.size(); ++b) {
    if (jac[b] != nullptr && !AllFinite(jac[b], nr * sizes[b])) return false;
  }
  return true;
}

Eigen::MatrixXd CalcStaticForceJacobian(const Model& model, const Eigen::VectorXd& q,
                                        const Eigen::VectorXd& u) {
  using J1 = ceres::Jet<double, 1>;
  const int nq = model.nq();
  CHECK_EQ(q.size(), nq);
  CHECK_EQ(u.size(), model.nu());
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
  return jq;
}

}  // namespace softdob
