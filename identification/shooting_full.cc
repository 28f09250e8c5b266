// Shooting on the full model (1) (residuals.h). The Jet instantiations it needs (B, G, A,
// f for ceres::Jet<double, 12>) live in shooting.cc, the one file of identification/ that
// includes problems/dynamics_impl.h.
#include <ceres/ceres.h>
#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "identification/internal/residuals.h"
#include "identification/internal/shooting_rk4.h"
#include "identification/internal/shooting_sdirk.h"
#include "problems/dynamics.h"

namespace softdob {

namespace {
using ShootingJet = ceres::Jet<double, ShootingResidual::kChunk>;
}  // namespace

const char* ShootingIntegratorName(ShootingIntegrator integrator) {
  return integrator == ShootingIntegrator::kSdirk2 ? "sdirk2" : "rk4";
}

bool CalcRateJacobianParts(const Model& model, const Eigen::VectorXd& x,
                           RateJacobianParts* parts) {
  const int nq = model.nq();
  CHECK_EQ(x.size(), 2 * nq);
  const Eigen::VectorXd q = x.head(nq), v = x.tail(nq);
  const int nu = model.nu();
  parts->dB.assign(nq, Eigen::MatrixXd(nq, nq));
  parts->dA.assign(nq, Eigen::MatrixXd(nq, nu));
  parts->r_fg.resize(nq, nq);
  constexpr int kChunk = ShootingResidual::kChunk;
  for (int c0 = 0; c0 < nq; c0 += kChunk) {
    VectorX<ShootingJet> qj(nq);
    for (int i = 0; i < nq; ++i) {
      qj[i] = ShootingJet(q[i]);
      if (i >= c0 && i < c0 + kChunk) qj[i].v[i - c0] = 1.0;
    }
    MatrixX<ShootingJet> bj, aj;
    VectorX<ShootingJet> fj, gj;
    CalcMassMatrix<ShootingJet, double>(model, qj, &bj);
    CalcElasticForces<ShootingJet, double>(model, qj, &fj);
    CalcGravityForces<ShootingJet, double>(model, qj, &gj);
    CalcActuationMatrix<ShootingJet, double>(model, qj, &aj);
    for (int c = c0; c < std::min(nq, c0 + kChunk); ++c) {
      for (int i = 0; i < nq; ++i) {
        for (int k = 0; k < nq; ++k) parts->dB[c](i, k) = bj(i, k).v[c - c0];
        for (int k = 0; k < nu; ++k) parts->dA[c](i, k) = aj(i, k).v[c - c0];
        parts->r_fg(i, c) = fj[i].v[c - c0] + gj[i].v[c - c0];
      }
    }
  }
  // C(q, qd) qd: central differences (exact along qd, where it is quadratic).
  parts->r_cq.resize(nq, nq);
  parts->r_cv.resize(nq, nq);
  const double hq = 1e-6 * std::max(1e-3, q.cwiseAbs().maxCoeff());
  const double hv = 1e-6 * std::max(1e-3, v.cwiseAbs().maxCoeff());
  for (int c = 0; c < nq; ++c) {
    Eigen::VectorXd p = q, m = q;
    p[c] += hq;
    m[c] -= hq;
    parts->r_cq.col(c) =
        (CalcCoriolisForces(model, p, v) - CalcCoriolisForces(model, m, v)) / (2 * hq);
    p = v;
    m = v;
    p[c] += hv;
    m[c] -= hv;
    parts->r_cv.col(c) =
        (CalcCoriolisForces(model, q, p) - CalcCoriolisForces(model, q, m)) / (2 * hv);
  }
  for (const auto* m : {&parts->r_fg, &parts->r_cq, &parts->r_cv}) {
    if (!m->allFinite()) return false;
  }
  return true;
}

bool AssembleRateJacobian(const RateJacobianParts& parts, const Eigen::VectorXd& a,
                          const Eigen::VectorXd& u, const Eigen::VectorXd& d,
                          const Eigen::MatrixXd& b_inverse, Eigen::MatrixXd* fx) {
  const int nq = static_cast<int>(a.size());
  CHECK_EQ(static_cast<int>(parts.dB.size()), nq);
  // dR/dq and dR/dqd of R = B(q) a + C(q, qd) qd + D qd + f + G - A u at fixed a.
  Eigen::MatrixXd rq = parts.r_fg + parts.r_cq;
  for (int c = 0; c < nq; ++c) rq.col(c).noalias() += parts.dB[c] * a - parts.dA[c] * u;
  Eigen::MatrixXd rv = parts.r_cv;
  rv.diagonal() += d;
  fx->setZero(2 * nq, 2 * nq);
  fx->topRightCorner(nq, nq).setIdentity();
  fx->bottomLeftCorner(nq, nq).noalias() = -b_inverse * rq;
  fx->bottomRightCorner(nq, nq).noalias() = -b_inverse * rv;
  return fx->allFinite();
}

bool CalcFullModelRate(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                       const Eigen::VectorXd& d, Eigen::VectorXd* xdot, Eigen::MatrixXd* fx,
                       Eigen::MatrixXd* b_inverse, RateJacobianParts* parts) {
  const int nq = model.nq();
  CHECK_EQ(x.size(), 2 * nq);
  CHECK_EQ(d.size(), nq);
  if (!x.allFinite()) return false;
  const Eigen::VectorXd q = x.head(nq), v = x.tail(nq);
  DynamicsTerms terms;
  CalcDynamicsTerms(model, q, v, &terms);
  Eigen::VectorXd f;
  CalcElasticForces<double, double>(model, q, &f);
  const Eigen::LLT<Eigen::MatrixXd> llt(terms.B);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::VectorXd a = llt.solve(terms.A * u - f - terms.G - terms.Cqd - d.cwiseProduct(v));
  xdot->resize(2 * nq);
  xdot->head(nq) = v;
  xdot->tail(nq) = a;
  const bool need_inverse = b_inverse != nullptr || fx != nullptr;
  Eigen::MatrixXd binv;
  if (need_inverse) binv = llt.solve(Eigen::MatrixXd::Identity(nq, nq));
  if (b_inverse != nullptr) *b_inverse = binv;
  if (fx == nullptr) return xdot->allFinite();
  RateJacobianParts local;
  RateJacobianParts* p = parts != nullptr ? parts : &local;
  if (!xdot->allFinite() || !CalcRateJacobianParts(model, x, p)) return false;
  return AssembleRateJacobian(*p, a, u, d, binv, fx);
}

FullShootingResidual::FullShootingResidual(const Model& model, const Eigen::VectorXd& t,
                                           const Eigen::MatrixXd& q, const Eigen::MatrixXd& u,
                                           int substeps, bool has_next, double continuity_weight,
                                           int sensitivity_refresh,
                                           ShootingIntegrator integrator)
    : data_(model, t, q, u, substeps, has_next, continuity_weight, sensitivity_refresh) {
  data_.integrator = integrator;
  const int nq = model.nq();
  mutable_parameter_block_sizes()->push_back(2 * nq);
  mutable_parameter_block_sizes()->push_back(nq);
  if (has_next) mutable_parameter_block_sizes()->push_back(2 * nq);
  set_num_residuals(nq * static_cast<int>(q.rows()) + (has_next ? 2 * nq : 0));
}

bool FullShootingResidual::EvaluateUncached(double const* const* p, double* r,
                                           double** jac) const {
  const int nq = data_.model.nq(), nx = 2 * nq;
  const int length = data_.length();
  const bool want = jac != nullptr;
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(p[0], nx);
  Eigen::VectorXd d(nq);
  for (int i = 0; i < nq; ++i) d[i] = std::exp(p[1][i]);
  // P = [dx/ds_j | dx/dtheta_d], 2 nq x 3 nq.
  Eigen::MatrixXd P;
  if (want) {
    P.setZero(nx, nx + nq);
    P.leftCols(nx).setIdentity();
  }
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int nr = num_residuals();
  // Rows row0.. of blocks 0 and 1 from `rows` rows of P.
  auto write_rows = [&](int row0, int rows, double scale) {
    if (jac[0] != nullptr) {
      Eigen::Map<RowMajor> J(jac[0], nr, nx);
      J.middleRows(row0, rows) = scale * P.topLeftCorner(rows, nx);
    }
    if (jac[1] != nullptr) {
      Eigen::Map<RowMajor> J(jac[1], nr, nq);
      J.middleRows(row0, rows) = scale * P.block(0, nx, rows, nq);
    }
  };
  // Stage: dk = fx dxs + [0 | d a / d theta], d a / d theta_i = -B^-1 e_i d_i qd_i; fx is
  // held between jet stages.
  Eigen::MatrixXd fx, binv;
  auto stage = [&](const Eigen::VectorXd& xs, const Eigen::MatrixXd* dxs,
                   const Eigen::VectorXd& u, bool jet, Eigen::VectorXd* k, Eigen::MatrixXd* dk) {
    if (!CalcFullModelRate(data_.model, xs, u, d, k, want && jet ? &fx : nullptr,
                           want ? &binv : nullptr)) {
      return false;  // a diverging trial step: Ceres rejects it
    }
    if (want) {
      dk->noalias() = fx * *dxs;
      dk->bottomRightCorner(nq, nq).noalias() -= binv * d.cwiseProduct(xs.tail(nq)).asDiagonal();
    }
    return true;
  };
  auto measure = [&](int m) {
    for (int i = 0; i < nq; ++i) r[m * nq + i] = x[i] - data_.q(m, i);
    if (want) write_rows(m * nq, nq, 1.0);
  };
  if (data_.integrator == ShootingIntegrator::kSdirk2) {
    // SDIRK2: the rate and its Jacobian (jac) at xs; the direct derivative of the rate in
    // theta_d, [0 | -B^-1 diag(d o qd)] (2 nq x 3 nq, zero in the state columns), with
    // B^-1 from the last rate evaluation: at the converged stage when the Jacobian is
    // exact (refresh 0), else at the last Newton iterate, within the Newton tolerance.
    Eigen::VectorXd u;
    auto set_input = [&](const Eigen::VectorXd& v) { u = v; };
    RateJacobianParts parts;
    auto rate = [&](const Eigen::VectorXd& xs, bool jac, Eigen::VectorXd* k,
                    Eigen::MatrixXd* fxs) {
      return CalcFullModelRate(data_.model, xs, u, d, k, jac ? fxs : nullptr, &binv,
                               jac ? &parts : nullptr);
    };
    // The held parts with the acceleration, input and B^-1 of the last rate evaluation (B^-1
    // is kept from every evaluation: the re-assembly also serves the residuals alone).
    auto reassemble = [&](const Eigen::VectorXd& k, Eigen::MatrixXd* fxs) {
      return AssembleRateJacobian(parts, k.tail(nq), u, d, binv, fxs);
    };
    auto direct = [&](const Eigen::VectorXd& xs, Eigen::MatrixXd* fp) {
      fp->setZero(nx, nx + nq);
      fp->bottomRightCorner(nq, nq).noalias() = -binv * d.cwiseProduct(xs.tail(nq)).asDiagonal();
    };
    if (!internal::IntegrateShootingIntervalSdirk(data_, want, &x, &P, set_input, rate,
                                                  reassemble, direct, measure)) {
      return false;
    }
  } else if (!internal::IntegrateShootingInterval(data_, want, &x, &P, stage, measure)) {
    return false;
  }
  if (data_.has_next) {
    const double w = data_.continuity_weight;
    for (int i = 0; i < nx; ++i) r[length * nq + i] = w * (x[i] - p[2][i]);
    if (want) {
      write_rows(length * nq, nx, w);
      if (jac[2] != nullptr) {
        Eigen::Map<RowMajor> J(jac[2], nr, nx);
        J.setZero();
        J.bottomRows(nx).diagonal().setConstant(-w);
      }
    }
  }
  return EvaluationIsFinite(*this, r, jac);  // false: Ceres rejects the step (residuals.h)
}

ceres::CostFunction* FullShootingResidual::Create(const Model& model, const Eigen::VectorXd& t,
                                                  const Eigen::MatrixXd& q,
                                                  const Eigen::MatrixXd& u, int substeps,
                                                  bool has_next, double continuity_weight,
                                                  int sensitivity_refresh,
                                                  ShootingIntegrator integrator) {
  return new FullShootingResidual(model, t, q, u, substeps, has_next, continuity_weight,
                                  sensitivity_refresh, integrator);
}

}  // namespace softdob
