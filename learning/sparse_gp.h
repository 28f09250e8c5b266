#ifndef SOFTDOB_LEARNING_SPARSE_GP_H_
#define SOFTDOB_LEARNING_SPARSE_GP_H_

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstdint>

#include "learning/cholesky.h"
#include "learning/kernels.h"
#include "learning/mean_function.h"
#include "learning/predict_workspace.h"

namespace softdob::learning {

// Sparse GP of one output by Titsias' variational free energy (VFE) with M inducing
// inputs Z (fixed, chosen from the data by SelectInducingPoints). With
//   Kmm = k(Z, Z) (+ jitter) = Lm Lm^T,  A = Lm^-1 k(Z, X)  (M x N),  Qnn = A^T A,
//   B = I + A A^T / sigma_n^2 = LB LB^T,  r = y - H beta,
// the collapsed bound on the log marginal likelihood is
//   F = log N(r | 0, Qnn + sigma_n^2 I) - tr(Knn - Qnn) / (2 sigma_n^2)
//     = -1/2 (r^T r - |LB^-1 A r|^2 / sigma_n^2) / sigma_n^2 - N/2 log sigma_n^2
//       - sum log LB_ii - N/2 log 2 pi - (N sigma_f^2 - |A|_F^2) / (2 sigma_n^2),
// and beta is the GLS estimate under the same covariance. Prediction (independent of N):
//   a = Lm^-1 k(Z, x),
//   mean(x)     = h(x)^T beta + k(Z, x)^T w,  w = Lm^-T LB^-T LB^-1 A r / sigma_n^2,  O(M p)
//   variance(x) = k(x, x) - k(Z, x)^T C k(Z, x),  C = Kmm^-1 - (Kmm + Kmn Knm / sigma_n^2)^-1,
// O(M^2) (one symmetric matrix-vector product). With Z = X the bound is the exact log
// marginal likelihood and predictions are the exact GP's.

// Buffers of CalcVfeBound, reused across the fit's evaluations.
struct VfeWorkspace {
  Eigen::MatrixXd Lm, A, B, H, U, V, Kmn, Kmm, X, Z;
  Eigen::VectorXd r, beta;
  double jitter = 0.0;
};

// F above and, when gradient != nullptr, dF/dtheta (size p + 2, Hyperparameters order),
// by the matrix identities
//   dF = sum (U o dKmn) + sum (V o dKmm) + direct terms,
//   U = Lm^-T [(A g) g^T + (I - B^-1) A / sigma_n^2],   g = (Qnn + sigma_n^2 I)^-1 r,
//   V = -1/2 Lm^-T [(A g)(A g)^T + B - 2 I + B^-1] Lm^-1,
//   d/d log sigma_f^2 += -N sigma_f^2 / (2 sigma_n^2),
//   d/d log sigma_n^2  = sigma_n^2 / 2 (g^T g - (N - M + tr B^-1) / sigma_n^2)
//                        + (N sigma_f^2 - |A|_F^2) / (2 sigma_n^2).
// Xt: p x N, y: N, Zt: p x M. Cost O(N M^2). Throws NumericalError when Kmm stays non-PD.
double CalcVfeBound(KernelType kernel, MeanType mean, const JitterOptions& jitter,
                    const Eigen::MatrixXd& Xt, const Eigen::VectorXd& y, const Eigen::MatrixXd& Zt,
                    const Eigen::VectorXd& theta, Eigen::VectorXd* gradient, VfeWorkspace* ws);

// Chooses up to m inducing inputs among the rows of X (N x p) by k-means++ seeding on the
// inputs standardised per dimension: the first uniformly, each next with probability
// proportional to its squared distance to the nearest chosen one (seeded, deterministic).
// Exact duplicates are never chosen twice, so fewer than m rows are returned when X has
// fewer than m distinct rows. Returns M x p. O(N m p). CHECKs m >= 1 and X non-empty.
Eigen::MatrixXd SelectInducingPoints(const Eigen::MatrixXd& X, int m, uint64_t seed);

class SparseGp {
 public:
  struct Options {
    KernelType kernel = KernelType::kSquaredExponential;
    MeanType mean = MeanType::kConstant;
    JitterOptions jitter;
  };

  // Everything needed to predict, append and refit, for save/load (restored bit for bit).
  struct State {
    Options options;
    Hyperparameters hyperparameters;
    Eigen::MatrixXd Zt;   // p x M
    Eigen::MatrixXd Xt;   // p x N (kept for Refit; prediction does not read it)
    Eigen::VectorXd y;    // N
    Eigen::MatrixXd Lm;   // M x M lower
    Eigen::MatrixXd LB;   // M x M lower
    Eigen::MatrixXd C;    // M x M symmetric
    Eigen::MatrixXd AH;   // M x q
    Eigen::VectorXd Ay;   // M
    Eigen::VectorXd Hty;  // q
    Eigen::MatrixXd HtH;  // q x q
    double yty = 0.0;
    double trace_q = 0.0;
    double jitter = 0.0;
    Eigen::VectorXd w;     // M
    Eigen::VectorXd beta;  // q
    double log_marginal_likelihood = 0.0;
  };

  SparseGp(const Options& options, int input_dim);

  // Conditions on X (N x p), y (N) with inducing inputs Z (M x p): O(N M^2 + M^3).
  // Throws DataError (rows, sizes, non-finite), NumericalError (Kmm not PD after jitter).
  void Compute(const Eigen::MatrixXd& Z, const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
               const Hyperparameters& h);
  // Refactorises with new hyperparameters (same Z and data).
  void Recompute(const Hyperparameters& h);
  // Appends one sample: rank-one updates of B (Cholesky), C and the sufficient statistics,
  // O(M^2 q); equal to Compute on all samples to round-off. Throws DataError.
  void Append(const Eigen::Ref<const Eigen::VectorXd>& x, double y);
  // Mean and latent variance (variance may be null: O(M p) for the mean alone).
  void Predict(const double* x, double* mean, double* variance, PredictWorkspace* ws) const;

  // The same from parts shared by outputs with the same inducing inputs: D2 = squared
  // differences of x to inducing_columns() (M rows), hx = h(x).
  void PredictFromShared(const Eigen::MatrixXd& D2, const double* hx, double* mean,
                         double* variance, PredictWorkspace* ws) const;
  const Eigen::MatrixXd& inducing_columns() const { return Z_; }  // M x p

  double log_marginal_likelihood() const { return log_marginal_likelihood_; }
  bool conditioned() const { return n_ > 0; }
  int num_samples() const { return n_; }
  int num_inducing() const { return static_cast<int>(Zt_.cols()); }
  int input_dim() const { return p_; }
  const Options& options() const { return options_; }
  const Hyperparameters& hyperparameters() const { return h_; }
  double noise_variance() const { return h_.noise_variance(); }
  double jitter() const { return jitter_; }
  const Eigen::VectorXd& beta() const { return beta_; }
  Eigen::MatrixXd Inducing() const { return Zt_.transpose(); }
  Eigen::MatrixXd Inputs() const { return Xt_.leftCols(n_).transpose(); }
  Eigen::VectorXd Targets() const { return y_.head(n_); }

  State GetState() const;
  static SparseGp FromState(const State& state);  // throws DataError when inconsistent

 private:
  void Factorize();  // all from Zt_, data, h_
  void Refresh();    // beta, w, bound from LB and the statistics

  Options options_;
  int p_;
  int q_;
  Hyperparameters h_;
  Kernel kernel_;
  int n_ = 0;
  Eigen::MatrixXd Zt_;  // p x M
  Eigen::MatrixXd Z_;   // M x p
  Eigen::MatrixXd Xt_;  // p x capacity
  Eigen::VectorXd y_;   // capacity
  Eigen::MatrixXd Lm_, LB_, C_, AH_, HtH_;
  Eigen::VectorXd Ay_, Hty_, w_, beta_;
  double yty_ = 0.0;
  double trace_q_ = 0.0;
  double jitter_ = 0.0;
  double log_marginal_likelihood_ = 0.0;
};

}  // namespace softdob::learning

#endif  // SOFTDOB_LEARNING_SPARSE_GP_H_
