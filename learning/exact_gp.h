#ifndef SOFTDOB_LEARNING_EXACT_GP_H_
#define SOFTDOB_LEARNING_EXACT_GP_H_

#include <Eigen/Core>

#include "learning/cholesky.h"
#include "learning/kernels.h"
#include "learning/mean_function.h"
#include "learning/predict_workspace.h"

namespace softdob::learning {

// Exact GP regression of one output y in R from inputs x in R^p, conditioned on N samples:
//   K = k(X, X) + sigma_n^2 I (+ jitter) = L L^T,
//   beta = GLS mean coefficients (mean_function.h),  alpha = K^-1 (y - H beta),
//   mean(x)     = h(x)^T beta + k(X, x)^T alpha,                          O(N p)
//   variance(x) = k(x, x) - |L^-1 k(X, x)|^2   (latent f, noise excluded)  O(N^2)
// (beta is treated as known at its estimate: no extra variance term for it).
// Storage grows geometrically (doubling) so that Append costs O(N^2) amortised.
class ExactGp {
 public:
  struct Options {
    KernelType kernel = KernelType::kSquaredExponential;
    MeanType mean = MeanType::kConstant;
    JitterOptions jitter;
  };

  // The full conditioned state, for save/load: restoring it reproduces predictions bit for
  // bit (no refactorisation). L is n x n (lower triangle meaningful).
  struct State {
    Options options;
    Hyperparameters hyperparameters;
    Eigen::MatrixXd Xt;     // p x n
    Eigen::VectorXd y;      // n
    Eigen::MatrixXd L;      // n x n
    Eigen::VectorXd alpha;  // n
    Eigen::VectorXd beta;   // q
    double jitter = 0.0;
    double log_marginal_likelihood = 0.0;
  };

  // CHECKs input_dim >= 1 and options.jitter.IsValid.
  ExactGp(const Options& options, int input_dim);

  // Conditions on X (N x p), y (N) with hyperparameters h (input_dim() length scales):
  // O(N^3). Throws DataError (non-finite value naming the row, N < 2, sizes) and
  // NumericalError (not positive definite after jitter escalation).
  void Compute(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Hyperparameters& h);

  // Refactorises the stored samples with new hyperparameters, O(N^3). Throws NumericalError.
  void Recompute(const Hyperparameters& h);

  // Appends one sample (x: p) by the bordered Cholesky update, O(N^2) (plus O(N q) for the
  // GLS mean): equal to Compute on all samples to round-off. When the bordered update is
  // numerically singular (a duplicate input with tiny noise) it refactorises everything
  // with jitter escalation instead. Precondition: Compute or Recompute was called.
  // Throws DataError (size, non-finite), NumericalError (from the fallback refactorisation).
  void Append(const Eigen::Ref<const Eigen::VectorXd>& x, double y);

  // Grows the storage to hold at least `capacity` samples now (one O(capacity^2) copy), so the
  // next appends up to that count never pause for a capacity doubling.
  void Reserve(int capacity) { EnsureCapacity(capacity); }

  // Predictive mean and latent variance at x (p values, not checked for finiteness: see
  // MultiOutputGp::Predict for the checked entry point). variance may be null (mean only,
  // O(N p)). CHECKs that the model is conditioned.
  void Predict(const double* x, double* mean, double* variance, PredictWorkspace* ws) const;

  // The same prediction from parts that outputs sharing the training inputs compute once:
  // D2 = squared differences of x to the stored inputs (Kernel::CalcSquaredDifferences on
  // input_columns(), num_samples() rows) and hx = h(x) (q values; unused for the zero mean).
  void PredictFromShared(const Eigen::MatrixXd& D2, const double* hx, double* mean,
                         double* variance, PredictWorkspace* ws) const;
  // Stored inputs, one dimension contiguous: capacity x p, first num_samples() rows used.
  const Eigen::MatrixXd& input_columns() const { return X_; }

  // -1/2 r^T K^-1 r - 1/2 log|K| - N/2 log 2 pi at the current hyperparameters.
  double log_marginal_likelihood() const { return log_marginal_likelihood_; }

  bool conditioned() const { return n_ > 0; }
  int num_samples() const { return n_; }
  int input_dim() const { return p_; }
  int capacity() const { return static_cast<int>(L_.rows()); }
  const Options& options() const { return options_; }
  const Hyperparameters& hyperparameters() const { return h_; }
  double noise_variance() const { return h_.noise_variance(); }
  double jitter() const { return jitter_; }
  const Eigen::VectorXd& beta() const { return beta_; }
  Eigen::MatrixXd Inputs() const { return Xt_.leftCols(n_).transpose(); }  // N x p
  Eigen::VectorXd Targets() const { return y_.head(n_); }                  // N

  State GetState() const;
  // Throws DataError when the state is inconsistent (sizes, non-finite values).
  static ExactGp FromState(const State& state);

 private:
  void EnsureCapacity(int n);
  void Factorize();         // L, W, v from Xt_, y_, h_; then UpdateMean()
  void UpdateMean();        // beta, alpha, log marginal likelihood from L, W, v

  Options options_;
  int p_;
  int q_;
  Hyperparameters h_;
  Kernel kernel_;
  int n_ = 0;
  Eigen::MatrixXd Xt_;     // p x capacity
  Eigen::MatrixXd X_;      // capacity x p (the same inputs, for vectorised kernel vectors)
  Eigen::VectorXd y_;      // capacity
  Eigen::MatrixXd L_;      // capacity x capacity, lower triangle of the top-left n x n
  Eigen::MatrixXd W_;      // capacity x q, L^-1 H
  Eigen::VectorXd v_;      // capacity, L^-1 y
  Eigen::VectorXd alpha_;  // n
  Eigen::VectorXd beta_;   // q
  double jitter_ = 0.0;
  double log_marginal_likelihood_ = 0.0;
};

}  // namespace softdob::learning

#endif  // SOFTDOB_LEARNING_EXACT_GP_H_
