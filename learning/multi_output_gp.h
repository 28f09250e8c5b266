#ifndef SOFTDOB_LEARNING_MULTI_OUTPUT_GP_H_
#define SOFTDOB_LEARNING_MULTI_OUTPUT_GP_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "learning/exact_gp.h"
#include "learning/gp_fit.h"
#include "learning/sparse_gp.h"

namespace softdob::learning {

// Options of a multi-output GP (validated by IsValid; the constructor CHECKs it).
struct GpOptions {
  KernelType kernel = KernelType::kSquaredExponential;
  MeanType mean = MeanType::kConstant;
  JitterOptions jitter;
  // 0: exact GP per output. M > 0: VFE sparse GP with up to M inducing inputs chosen from
  // the training inputs by k-means++ (SelectInducingPoints, inducing_seed), shared by all
  // outputs; prediction then costs O(r M^2) whatever N.
  int num_inducing = 0;
  uint64_t inducing_seed = 1;
  FitOptions fit;
  // Per-output floors on sigma_n^2 (r values; empty: fit.min_noise_variance for all). Like
  // fit's floors they shape fits and refits only; gp_io does not store them.
  std::vector<double> min_noise_variances;

  bool IsValid(std::string* error) const;
};

struct MultiOutputFitSummary {
  std::vector<FitSummary> outputs;  // one per output
  double seconds = 0.0;
  bool success() const;             // every output had a usable start
  std::string BriefReport() const;
};

// r independent GPs y_j = f_j(x) + noise_j, x in R^p, each with its own hyperparameters
// (kernel, mean basis and noise), on shared training inputs. Work shared across outputs:
// input validation, the inducing inputs (sparse), the squared differences of a query to the
// training/inducing inputs and its mean basis (computed once per Predict), and the fits,
// which run in parallel over outputs (or over restarts when r = 1) on fit.num_threads.
//
// Online use (the estimation module's Algorithm 1):
//   MultiOutputGp gp(options);
//   MultiOutputFitSummary s = gp.Fit(X, Y);             // X: N x p, Y: N x r
//   PredictWorkspace ws;                                 // one per thread, reused
//   Eigen::VectorXd mean(r), var(r);
//   gp.Predict(x, &mean, &var, &ws);                     // no allocation after the first call
//   gp.Append(x_new, y_new);                             // O(r N^2) exact, O(r M^2) sparse
//   gp.Refit();                                          // hyperparameters again, warm start
//   SaveGp(gp, "gp.yaml"); MultiOutputGp g2 = LoadGp("gp.yaml", p, r);   (gp_io.h)
class MultiOutputGp {
 public:
  explicit MultiOutputGp(const GpOptions& options);

  // Validates the data, chooses inducing inputs (sparse), fits every output's
  // hyperparameters by L-BFGS with seeded restarts and conditions on the data. An output
  // without a usable start is conditioned at its default start (reported in the summary).
  // Throws DataError (non-finite value naming the row, N < 2, sizes) and NumericalError
  // (only when even the default start cannot be factorised).
  MultiOutputFitSummary Fit(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y);

  // Conditions on X (N x p), Y (N x r) with given hyperparameters (r entries, p length
  // scales each), without fitting. Throws DataError, NumericalError.
  void Compute(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y,
               const std::vector<Hyperparameters>& hyperparameters);

  // Appends one sample (x: p, y: r) to every output. Throws DataError (size, non-finite).
  // Precondition: Fit or Compute was called (CHECK).
  void Append(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y);

  // Exact model: reserves storage for `capacity` samples per output (ExactGp::Reserve), so
  // that online appends up to that count never include a capacity doubling (an O(N^2) copy).
  // No effect on a sparse model (its per-sample storage is O(p)).
  void Reserve(int capacity);

  // Refits the hyperparameters on all stored samples, start 0 warm at the current values
  // (sparse: inducing inputs re-chosen from all samples), then reconditions.
  MultiOutputFitSummary Refit();

  // Predictive mean and variance at x (p values) for every output (mean, variance resized
  // to r; variance may be null). include_noise adds sigma_n^2 (the variance of a new
  // observation rather than of the latent f). Throws DataError for a wrong size or a
  // non-finite x; CHECKs that the model is conditioned.
  void Predict(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd* mean,
               Eigen::VectorXd* variance, PredictWorkspace* ws, bool include_noise = false) const;

  bool conditioned() const { return r_ > 0; }
  bool is_sparse() const { return options_.num_inducing > 0; }
  int input_dim() const { return p_; }
  int output_dim() const { return r_; }
  int num_samples() const;
  const GpOptions& options() const { return options_; }
  std::vector<Hyperparameters> hyperparameters() const;
  // Output j's prior (latent) variance k(x, x) = sigma_f^2: its predictive variance far
  // from every training input. No allocation. CHECKs 0 <= j < output_dim().
  double prior_variance(int j) const;
  // How well the data cover x for output j, in that output's own length scales: the
  // smallest r = sqrt(sum_d (x_d - X_d)^2 / l_jd^2) over the training inputs X (the inducing
  // inputs of a sparse model). r <= 1 is within a length scale of the data (the SE kernel's
  // correlation exp(-r^2 / 2) >= 0.61); at r = 3 it is 0.011. O(N p). CHECKs conditioned(),
  // 0 <= j < output_dim() and x.size() = input_dim().
  double NearestInputDistance(int j, const Eigen::Ref<const Eigen::VectorXd>& x) const;
  Eigen::VectorXd log_marginal_likelihoods() const;  // exact LML or VFE bound, per output
  Eigen::VectorXd noise_variances() const;
  const ExactGp& exact_output(int j) const { return exact_.at(j); }
  const SparseGp& sparse_output(int j) const { return sparse_.at(j); }

  // Assembles a model from conditioned outputs (gp_io.h). Throws DataError when they do not
  // share input dimension and samples, or do not match options (exact vs sparse).
  static MultiOutputGp FromOutputs(const GpOptions& options, std::vector<ExactGp> exact,
                                   std::vector<SparseGp> sparse);

 private:
  MultiOutputFitSummary FitAll(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y,
                               const std::vector<Eigen::VectorXd>& warm_starts);

  GpOptions options_;
  int p_ = 0;
  int r_ = 0;
  std::vector<ExactGp> exact_;
  std::vector<SparseGp> sparse_;
};

}  // namespace softdob::learning

#endif  // SOFTDOB_LEARNING_MULTI_OUTPUT_GP_H_
