#ifndef SOFTDOB_PROBLEMS_STATICS_H_
#define SOFTDOB_PROBLEMS_STATICS_H_

// Static equilibria of eq. (1) with qd = qdd = 0:
//     K q + G(q) = A(q) u + tau_ext,
// solved by Ceres (Levenberg-Marquardt, exact Jacobians through ceres::Jet). Independent
// of the simulator, so long simulations can be checked against it, and used to generate
// steady states (identification, GP training).

#include <string>

#include "problems/robot_model.h"

namespace softdob {

struct StaticSolution {
  Eigen::VectorXd q;             // nq
  double residual_norm = 0.0;    // ||K q + G - A u - tau_ext|| [N]
  bool converged = false;
  int iterations = 0;
  std::string message;           // Ceres' termination message
};

// u: nu, tau_ext: nq (empty = 0), q_init: nq (empty = 0).
StaticSolution SolveStaticEquilibrium(const Model& model, const Eigen::VectorXd& u,
                                      const Eigen::VectorXd& tau_ext = Eigen::VectorXd(),
                                      const Eigen::VectorXd& q_init = Eigen::VectorXd());

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_STATICS_H_
