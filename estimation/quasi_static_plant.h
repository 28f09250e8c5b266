#ifndef SOFTDOB_ESTIMATION_QUASI_STATIC_PLANT_H_
#define SOFTDOB_ESTIMATION_QUASI_STATIC_PLANT_H_

// The quasi-static model, the paper's eq. (2):
//     D q' = -K q - G(q) + A(q) u(t) + tau_ext(t),
// integrated with classical fixed-step RK4 and sampled at a fixed period. It is the plant
// of Theorem 1 (the observer (3) fed with q from (2) follows eq. (7) exactly), so tests and
// softdob_reproduce use it to check the observers against the closed form. Model (2) is
// not stiff for the paper's parameters (no inertia: the modes are the eigenvalues of
// D^-1 (K + dG/dq), a few 1/s), so RK4 at 1e-3 s is accurate to ~1e-12.
//
// Steps in u or tau_ext should fall on sample times (the integrator steps land on every
// sample, so the right-hand side is smooth inside each step); the inputs are evaluated
// at least 1e-6 RK4 steps inside each step, so a step function written as
// `t >= t_step - 1e-12` is seen as right-continuous.

#include <Eigen/Core>
#include <functional>

#include "problems/robot_model.h"

namespace softdob {

struct QuasiStaticOptions {
  double duration = 30.0;      // [s]
  double sample_period = 0.01; // [s]
  double step = 1e-3;          // RK4 step [s]; shortened to divide the sample period
};

struct QuasiStaticLog {
  Eigen::VectorXd t;        // N samples, t[k] = k * sample_period
  Eigen::MatrixXd q;        // N x nq [m]
  Eigen::MatrixXd u;        // N x nu
  Eigen::MatrixXd tau_ext;  // N x nq [N]
};

// u(t) (nu) and tau_ext(t) (nq) may be empty functions (zero). CHECKs sizes and options.
QuasiStaticLog SimulateQuasiStatic(const Model& model, const Eigen::VectorXd& q0,
                                   const std::function<Eigen::VectorXd(double)>& u,
                                   const std::function<Eigen::VectorXd(double)>& tau_ext,
                                   const QuasiStaticOptions& options = {});

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_QUASI_STATIC_PLANT_H_
