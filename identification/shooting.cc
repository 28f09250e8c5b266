// The multiple-shooting residual of residuals.h (forward sensitivities) and the
// equation-error damping estimate. This is the one file that includes
// problems/dynamics_impl.h, to instantiate G(q), A(q), the elastic forces and B(q) (for
// shooting_full.cc) for the Jet of the rate's state Jacobian.
#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "identification/internal/residuals.h"
#include "identification/internal/shooting_rk4.h"
#include "problems/internal/dynamics_impl.h"

namespace softdob {

using ShootingJet = ceres::Jet<double, ShootingResidual::kChunk>;

template void CalcGravityForces<ShootingJet, double>(const Model&, const VectorX<ShootingJet>&,
                                                     VectorX<ShootingJet>*);
template void CalcActuationMatrix<ShootingJet, double>(const Model&,
                                                       const VectorX<ShootingJet>&,
                                                       MatrixX<ShootingJet>*);
template void CalcElasticForces<ShootingJet, double>(const Model&, const VectorX<ShootingJet>&,
                                                     VectorX<ShootingJet>*);
// For the full model's rate Jacobian (shooting_full.cc).
template void CalcMassMatrix<ShootingJet, double>(const Model&, const VectorX<ShootingJet>&,
                                                  MatrixX<ShootingJet>*);

namespace {

// g = A(x) u - f(x) - G(x), and dg/dx when gx != nullptr (Jet passes of kChunk columns).
void CalcQuasiStaticForce(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                          Eigen::VectorXd* g, Eigen::MatrixXd* gx) {
  const int nq = model.nq();
  if (gx == nullptr) {
    Eigen::VectorXd f, grav;
    Eigen::MatrixXd a;
    CalcElasticForces<double, double>(model, x, &f);
    CalcGravityForces<double, double>(model, x, &grav);
    CalcActuationMatrix<double, double>(model, x, &a);
    *g = a * u - f - grav;
    return;
  }
  constexpr int kChunk = ShootingResidual::kChunk;
  g->resize(nq);
  gx->resize(nq, nq);
  for (int c0 = 0; c0 < nq; c0 += kChunk) {
    VectorX<ShootingJet> xj(nq);
    for (int i = 0; i < nq; ++i) {
      xj[i] = ShootingJet(x[i]);
      if (i >= c0 && i < c0 + kChunk) xj[i].v[i - c0] = 1.0;
    }
    VectorX<ShootingJet> f, grav;
    MatrixX<ShootingJet> a;
    CalcElasticForces<ShootingJet, double>(model, xj, &f);
    CalcGravityForces<ShootingJet, double>(model, xj, &grav);
    CalcActuationMatrix<ShootingJet, double>(model, xj, &a);
    const VectorX<ShootingJet> gj = a * u.cast<ShootingJet>() - f - grav;
    const int width = std::min(kChunk, nq - c0);
    for (int i = 0; i < nq; ++i) {
      if (c0 == 0) (*g)[i] = gj[i].a;
      gx->block(i, c0, 1, width) = gj[i].v.head(width).transpose();
    }
  }
}

}  // namespace

ShootingData::ShootingData(const Model& model_in, const Eigen::VectorXd& t_in,
                           const Eigen::MatrixXd& q_in, const Eigen::MatrixXd& u_in,
                           int substeps_in, bool has_next_in, double continuity_weight_in,
                           int sensitivity_refresh)
    : model(model_in),
      t(t_in),
      q(q_in),
      u(u_in),
      substeps(substeps_in),
      has_next(has_next_in),
      continuity_weight(continuity_weight_in),
      refresh(sensitivity_refresh) {
  CHECK_GE(q.rows(), 1);
  CHECK_EQ(t.size(), q.rows() + 1) << "shooting interval: t expected " << q.rows() + 1
                                   << ", got " << t.size();
  CHECK_EQ(u.rows(), q.rows());
  CHECK_EQ(q.cols(), model.nq());
  CHECK_EQ(u.cols(), model.nu());
  CHECK_GE(substeps, 1);
  CHECK_GE(sensitivity_refresh, 0);
}

ShootingResidual::ShootingResidual(const Model& model, const Eigen::VectorXd& t,
                                   const Eigen::MatrixXd& q, const Eigen::MatrixXd& u,
                                   int substeps, bool has_next, double continuity_weight,
                                   int sensitivity_refresh)
    : data_(model, t, q, u, substeps, has_next, continuity_weight, sensitivity_refresh) {
  const int nq = model.nq();
  mutable_parameter_block_sizes()->push_back(nq);
  mutable_parameter_block_sizes()->push_back(nq);
  if (has_next) mutable_parameter_block_sizes()->push_back(nq);
  set_num_residuals(nq * (static_cast<int>(q.rows()) + (has_next ? 1 : 0)));
}

bool ShootingResidual::EvaluateUncached(double const* const* p, double* r,
                                       double** jac) const {
  const int nq = data_.model.nq();
  const int length = data_.length();
  const bool want = jac != nullptr;
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(p[0], nq);
  Eigen::VectorXd inv_d(nq);
  for (int i = 0; i < nq; ++i) inv_d[i] = std::exp(-p[1][i]);
  // P = [dx/ds_j | dx/dtheta_d], nq x 2 nq.
  Eigen::MatrixXd P;
  if (want) {
    P.setZero(nq, 2 * nq);
    P.leftCols(nq).setIdentity();
  }
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int nr = num_residuals();
  auto write_rows = [&](int row0, double scale) {
    for (int b = 0; b < 2; ++b) {
      if (jac[b] == nullptr) continue;
      Eigen::Map<RowMajor> J(jac[b], nr, nq);
      J.middleRows(row0, nq) = scale * P.middleCols(b * nq, nq);
    }
  };
  // Stage: k = inv_d o g(xs); dk = diag(inv_d) g_x dxs + [0 | -diag(k)]; g_x is held
  // between jet stages (residuals.h).
  Eigen::VectorXd g;
  Eigen::MatrixXd gx;
  auto stage = [&](const Eigen::VectorXd& xs, const Eigen::MatrixXd* dxs,
                   const Eigen::VectorXd& u, bool jet, Eigen::VectorXd* k, Eigen::MatrixXd* dk) {
    CalcQuasiStaticForce(data_.model, xs, u, &g, want && jet ? &gx : nullptr);
    *k = g.cwiseProduct(inv_d);
    if (!k->allFinite()) return false;  // a diverging trial step: stop integrating
    if (want) {
      dk->noalias() = inv_d.asDiagonal() * (gx * *dxs);
      dk->rightCols(nq).diagonal() -= *k;
    }
    return true;
  };
  auto measure = [&](int m) {
    for (int i = 0; i < nq; ++i) r[m * nq + i] = x[i] - data_.q(m, i);
    if (want) write_rows(m * nq, 1.0);
  };
  if (!internal::IntegrateShootingInterval(data_, want, &x, &P, stage, measure)) return false;
  if (data_.has_next) {
    const double w = data_.continuity_weight;
    for (int i = 0; i < nq; ++i) r[length * nq + i] = w * (x[i] - p[2][i]);
    if (want) {
      write_rows(length * nq, w);
      if (jac[2] != nullptr) {
        Eigen::Map<RowMajor> J(jac[2], nr, nq);
        J.setZero();
        J.bottomRows(nq).diagonal().setConstant(-w);
      }
    }
  }
  return EvaluationIsFinite(*this, r, jac);  // false: Ceres rejects the step (residuals.h)
}

ceres::CostFunction* ShootingResidual::Create(const Model& model, const Eigen::VectorXd& t,
                                              const Eigen::MatrixXd& q,
                                              const Eigen::MatrixXd& u, int substeps,
                                              bool has_next, double continuity_weight,
                                              int sensitivity_refresh) {
  return new ShootingResidual(model, t, q, u, substeps, has_next, continuity_weight,
                              sensitivity_refresh);
}

Eigen::VectorXd EquationErrorDamping(const Model& model, const std::vector<const IdentLog*>& logs,
                                     const std::vector<std::vector<std::pair<int, int>>>& windows,
                                     int length, bool full_dynamics) {
  CHECK_EQ(logs.size(), windows.size());
  CHECK_GE(length, 1);
  const int nq = model.nq();
  Eigen::VectorXd num = Eigen::VectorXd::Zero(nq), den = Eigen::VectorXd::Zero(nq);
  Eigen::VectorXd g0, g1;
  Eigen::MatrixXd b;
  for (size_t l = 0; l < logs.size(); ++l) {
    const IdentLog& log = *logs[l];
    const int n = log.samples();
    // Central-difference velocity at sample k (one-sided at the ends).
    auto velocity = [&](int k) {
      const int a = std::max(0, k - 1), c = std::min(n - 1, k + 1);
      return Eigen::VectorXd((log.q.row(c) - log.q.row(a)).transpose() / (log.t[c] - log.t[a]));
    };
    for (const auto& [w0, w1] : windows[l]) {
      // Integral of g over [t_k, t_{k+1}] by the trapezoid rule with u_k held.
      for (int k0 = w0; k0 + 1 < w1; k0 += length) {
        const int k1 = std::min(k0 + length, w1 - 1);
        Eigen::VectorXd integral = Eigen::VectorXd::Zero(nq);
        for (int k = k0; k < k1; ++k) {
          const Eigen::VectorXd u = log.u.row(k).transpose();
          const Eigen::VectorXd qa = log.q.row(k).transpose(), qb = log.q.row(k + 1).transpose();
          CalcQuasiStaticForce(model, qa, u, &g0, nullptr);
          CalcQuasiStaticForce(model, qb, u, &g1, nullptr);
          integral += 0.5 * (log.t[k + 1] - log.t[k]) * (g0 + g1);
          if (full_dynamics) {
            // - int (B qdd + C qd) dt: B at the midpoint times the velocity change, and
            // the Coriolis forces by the trapezoid rule.
            const Eigen::VectorXd va = velocity(k), vb = velocity(k + 1);
            CalcMassMatrix<double, double>(model, Eigen::VectorXd(0.5 * (qa + qb)), &b);
            integral -= b * (vb - va);
            integral -= 0.5 * (log.t[k + 1] - log.t[k]) *
                        (CalcCoriolisForces(model, qa, va) + CalcCoriolisForces(model, qb, vb));
          }
        }
        const Eigen::VectorXd dq = (log.q.row(k1) - log.q.row(k0)).transpose();
        num += dq.cwiseProduct(integral);
        den += dq.cwiseProduct(dq);
      }
    }
  }
  Eigen::VectorXd d(nq);
  for (int i = 0; i < nq; ++i) {
    d[i] = den[i] > 0 ? num[i] / den[i] : std::numeric_limits<double>::quiet_NaN();
  }
  return d;
}

}  // namespace softdob
