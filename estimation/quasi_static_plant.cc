#include "estimation/quasi_static_plant.h"

#include <Eigen/Cholesky>
#include <glog/logging.h>

#include <cmath>

#include "problems/dynamics.h"

namespace softdob {

QuasiStaticLog SimulateQuasiStatic(const Model& model, const Eigen::VectorXd& q0,
                                   const std::function<Eigen::VectorXd(double)>& u,
                                   const std::function<Eigen::VectorXd(double)>& tau_ext,
                                   const QuasiStaticOptions& options) {
  const int nq = model.nq(), nu = model.nu();
  CHECK_EQ(q0.size(), nq) << "q0: expected " << nq << ", got " << q0.size();
  CHECK(options.duration > 0 && options.sample_period > 0 && options.step > 0);
  const int samples = static_cast<int>(std::floor(options.duration / options.sample_period + 1e-9)) + 1;
  const int substeps = std::max(1, static_cast<int>(std::ceil(options.sample_period / options.step - 1e-9)));
  const double h = options.sample_period / substeps;
  const Eigen::LLT<Eigen::MatrixXd> d_llt(model.damping);
  CHECK(d_llt.info() == Eigen::Success) << "damping not positive definite";
  DynamicsWorkspace ws;
  Eigen::VectorXd G(nq);
  Eigen::MatrixXd A(nq, nu);
  auto input = [&](double t) -> Eigen::VectorXd {
    if (!u) return Eigen::VectorXd::Zero(nu);
    Eigen::VectorXd v = u(t);
    CHECK_EQ(v.size(), nu) << "u(t): expected " << nu << ", got " << v.size();
    return v;
  };
  auto load = [&](double t) -> Eigen::VectorXd {
    if (!tau_ext) return Eigen::VectorXd::Zero(nq);
    Eigen::VectorXd v = tau_ext(t);
    CHECK_EQ(v.size(), nq) << "tau_ext(t): expected " << nq << ", got " << v.size();
    return v;
  };
  // q' = D^-1 (-K q - G(q) + A(q) u(t) + tau_ext(t))   (eq. 2)
  auto rhs = [&](double t, const Eigen::VectorXd& q) -> Eigen::VectorXd {
    CalcGravityForces(model, q, &ws, &G);
    CalcActuationMatrix(model, q, &ws, &A);
    Eigen::VectorXd r = -model.stiffness * q - G + A * input(t) + load(t);
    return d_llt.solve(r);
  };
  QuasiStaticLog log;
  log.t.resize(samples);
  log.q.resize(samples, nq);
  log.u.resize(samples, nu);
  log.tau_ext.resize(samples, nq);
  Eigen::VectorXd q = q0;
  for (int k = 0; k < samples; ++k) {
    const double tk = k * options.sample_period;  // the step's start, exactly
    log.t[k] = tk;
    log.q.row(k) = q.transpose();
    log.u.row(k) = input(tk).transpose();
    log.tau_ext.row(k) = load(tk).transpose();
    if (k + 1 == samples) break;
    for (int j = 0; j < substeps; ++j) {
      // The end stages are evaluated kStageInset h inside [t, t + h], so that a step of u
      // or tau_ext exactly at a sample time acts on the following step only (inputs as
      // right-continuous functions; the inset's own error, ~1e-6 h |u'|, is negligible).
      constexpr double kStageInset = 1e-6;
      const double t = tk + j * h;
      const Eigen::VectorXd k1 = rhs(t + kStageInset * h, q);
      const Eigen::VectorXd k2 = rhs(t + 0.5 * h, q + 0.5 * h * k1);
      const Eigen::VectorXd k3 = rhs(t + 0.5 * h, q + 0.5 * h * k2);
      const Eigen::VectorXd k4 = rhs(t + h - kStageInset * h, q + h * k3);
      q += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }
  return log;
}

}  // namespace softdob
