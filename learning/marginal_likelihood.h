#ifndef SOFTDOB_LEARNING_MARGINAL_LIKELIHOOD_H_
#define SOFTDOB_LEARNING_MARGINAL_LIKELIHOOD_H_

#include <Eigen/Core>

#include "learning/cholesky.h"
#include "learning/kernels.h"
#include "learning/mean_function.h"

namespace softdob::learning {

// Buffers reused across evaluations (the fit calls the likelihood hundreds of times at the
// same N: no allocation after the first call).
struct LmlWorkspace {
  // n x n, lower triangle: Cholesky factor of K + sigma_n^2 I (+ jitter). With a gradient
  // the factor is inverted in its own buffer, which is then swapped into Kinv (no n x n
  // copy): after such a call L holds no factor, only storage for the next call.
  Eigen::MatrixXd L;
  Eigen::MatrixXd Kinv;  // n x n, lower triangle: K^-1 (gradient only)
  Eigen::VectorXd inverse_work;  // scratch of InvertFromCholeskyInPlace (gradient only)
  Eigen::MatrixXd X;     // n x p, inputs (one dimension contiguous; gradient only)
  Eigen::MatrixXd H;     // n x q basis
  Eigen::MatrixXd W;     // n x q, L^-1 H
  Eigen::VectorXd v;     // n, L^-1 y
  Eigen::VectorXd beta;  // q, GLS mean coefficients
  Eigen::VectorXd alpha; // n, K^-1 (y - H beta)
  double jitter = 0.0;
  int threads = 1;       // for the factorisations (same result for any value)
};

// Given L (lower, top-left n x n of L), W = L^-1 H (n x q) and v = L^-1 y (n):
//   beta  = (W^T W)^-1 W^T v              (the GLS estimate, eq. in mean_function.h),
//   rw    = v - W beta                    (= L^-1 (y - H beta)),
//   alpha = L^-T rw                       (= K^-1 (y - H beta)).
// Returns |rw|^2 = (y - H beta)^T K^-1 (y - H beta). beta is the least-squares solution of
// W beta = v by a complete orthogonal decomposition (O(n q^2)), the minimum-norm one when
// the basis is rank deficient (e.g. a constant input column with a linear mean).
double CalcGlsAndAlpha(int n, const Eigen::MatrixXd& L, const Eigen::MatrixXd& W,
                       const Eigen::VectorXd& v, Eigen::VectorXd* beta, Eigen::VectorXd* alpha);

// Log marginal likelihood of one output with the mean coefficients profiled out:
//   log p(y | X, theta) = -1/2 r^T K^-1 r - sum_i log L_ii - n/2 log(2 pi),
//   K = k(X, X) + sigma_n^2 I (+ jitter),  r = y - H beta_hat,  K = L L^T.
// Gradient (size p + 2, theta order of Hyperparameters), when gradient != nullptr:
//   d/d theta_j = 1/2 tr((alpha alpha^T - K^-1) dK/d theta_j), alpha = K^-1 r,
//   dK/d log sigma_f^2 = k(X, X),  dK/d log sigma_n^2 = sigma_n^2 I,
//   dK/d log l_d = sigma_f^2 G(r) (x_d - x'_d)^2 / l_d^2   (G in kernels.h).
// The jitter, when needed, is a constant: it is not differentiated.
// Xt: p x n inputs (columns are samples), y: n. Cost: n^3/3 for the value, about n^3 more
// for the gradient (K^-1 from the factor, see InvertFromCholeskyInPlace).
// CHECKs sizes (programmer error). Throws NumericalError when K is not positive definite
// after jitter escalation.
double CalcLogMarginalLikelihood(KernelType kernel, MeanType mean, const JitterOptions& jitter,
                                 const Eigen::MatrixXd& Xt, const Eigen::VectorXd& y,
                                 const Eigen::VectorXd& theta, Eigen::VectorXd* gradient,
                                 LmlWorkspace* ws);

}  // namespace softdob::learning

#endif  // SOFTDOB_LEARNING_MARGINAL_LIKELIHOOD_H_
