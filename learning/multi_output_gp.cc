#include "learning/multi_output_gp.h"

#include <glog/logging.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <sstream>
#include <thread>

#include "learning/internal/data_checks.h"
#include "learning/errors.h"

namespace softdob::learning {

bool GpOptions::IsValid(std::string* error) const {
  if (num_inducing < 0) {
    *error = "num_inducing must be >= 0 (0 = exact GP)";
    return false;
  }
  for (double v : min_noise_variances) {
    if (!(v >= 0.0) || !std::isfinite(v)) {
      *error = "min_noise_variances must be >= 0 and finite";
      return false;
    }
  }
  return jitter.IsValid(error) && fit.IsValid(error);
}

bool MultiOutputFitSummary::success() const {
  for (const FitSummary& s : outputs) {
    if (!s.success()) return false;
  }
  return !outputs.empty();
}

std::string MultiOutputFitSummary::BriefReport() const {
  std::ostringstream out;
  for (size_t j = 0; j < outputs.size(); ++j) out << "output " << j << ": " << outputs[j].BriefReport() << "\n";
  out << "total " << seconds << " s";
  return out.str();
}

MultiOutputGp::MultiOutputGp(const GpOptions& options) : options_(options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
}

int MultiOutputGp::num_samples() const {
  if (!conditioned()) return 0;
  return is_sparse() ? sparse_[0].num_samples() : exact_[0].num_samples();
}

std::vector<Hyperparameters> MultiOutputGp::hyperparameters() const {
  std::vector<Hyperparameters> h;
  for (const ExactGp& gp : exact_) h.push_back(gp.hyperparameters());
  for (const SparseGp& gp : sparse_) h.push_back(gp.hyperparameters());
  return h;
}

double MultiOutputGp::prior_variance(int j) const {
  CHECK(j >= 0 && j < r_) << "output " << j << " of " << r_;
  return is_sparse() ? sparse_[j].hyperparameters().signal_variance()
                     : exact_[j].hyperparameters().signal_variance();
}

double MultiOutputGp::NearestInputDistance(int j, const Eigen::Ref<const Eigen::VectorXd>& x) const {
  CHECK(conditioned()) << "NearestInputDistance: the GP has no data";
  CHECK(j >= 0 && j < r_) << "output " << j << " of " << r_;
  CHECK_EQ(x.size(), p_) << "NearestInputDistance: x has " << x.size() << " values, the GP " << p_ << " inputs";
  const Hyperparameters& h = is_sparse() ? sparse_[j].hyperparameters() : exact_[j].hyperparameters();
  const Eigen::MatrixXd X = is_sparse() ? sparse_[j].Inducing() : exact_[j].Inputs();  // rows: inputs
  const Eigen::RowVectorXd inv_l = (-h.log_length_scales.array()).exp().matrix().transpose();
  const Eigen::VectorXd r2 =
      ((X.rowwise() - x.transpose()).array().rowwise() * inv_l.array()).square().rowwise().sum();
  return std::sqrt(r2.minCoeff());
}

Eigen::VectorXd MultiOutputGp::log_marginal_likelihoods() const {
  Eigen::VectorXd v(r_);
  for (int j = 0; j < r_; ++j) {
    v[j] = is_sparse() ? sparse_[j].log_marginal_likelihood() : exact_[j].log_marginal_likelihood();
  }
  return v;
}

Eigen::VectorXd MultiOutputGp::noise_variances() const {
  Eigen::VectorXd v(r_);
  for (int j = 0; j < r_; ++j) {
    v[j] = is_sparse() ? sparse_[j].noise_variance() : exact_[j].noise_variance();
  }
  return v;
}

namespace {

// Runs task(j) for j = 0..count-1 on up to `threads` threads; rethrows the first exception.
template <typename Task>
void ParallelFor(int count, int threads, const Task& task) {
  threads = std::max(1, std::min(threads, count));
  if (threads == 1) {
    for (int j = 0; j < count; ++j) task(j);
    return;
  }
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&]() {
      for (int j = next++; j < count; j = next++) {
        try {
          task(j);
        } catch (...) {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (!error) error = std::current_exception();
        }
      }
    });
  }
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace

MultiOutputFitSummary MultiOutputGp::Fit(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y) {
  return FitAll(X, Y, std::vector<Eigen::VectorXd>());
}

MultiOutputFitSummary MultiOutputGp::FitAll(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y,
                                            const std::vector<Eigen::VectorXd>& warm_starts) {
  const auto t0 = std::chrono::steady_clock::now();
  CheckTrainingData(X, Y, 2);
  const int p = static_cast<int>(X.cols());
  const int r = static_cast<int>(Y.cols());
  const Eigen::MatrixXd Xt = X.transpose();
  Eigen::MatrixXd Z, Zt;
  if (is_sparse()) {
    Z = SelectInducingPoints(X, options_.num_inducing, options_.inducing_seed);
    Zt = Z.transpose();
    if (options_.fit.log_progress) LOG(INFO) << "sparse GP: " << Z.rows() << " inducing inputs";
  }
  // Parallel over outputs when there are several, else over the restarts of the one output.
  FitOptions per_output = options_.fit;
  const bool over_outputs = r > 1 && options_.fit.num_threads > 1;
  if (over_outputs) per_output.num_threads = 1;

  MultiOutputFitSummary summary;
  summary.outputs.resize(r);
  std::vector<ExactGp> exact;
  std::vector<SparseGp> sparse;
  if (is_sparse()) {
    sparse.assign(r, SparseGp({options_.kernel, options_.mean, options_.jitter}, p));
  } else {
    exact.assign(r, ExactGp({options_.kernel, options_.mean, options_.jitter}, p));
  }
  if (!options_.min_noise_variances.empty()) {
    CHECK_EQ(static_cast<int>(options_.min_noise_variances.size()), r) << "min_noise_variances";
  }
  auto task = [&](int j) {
    const Eigen::VectorXd y = Y.col(j);
    const Eigen::VectorXd warm = j < static_cast<int>(warm_starts.size()) ? warm_starts[j] : Eigen::VectorXd();
    FitOptions fit_j = per_output;
    if (!options_.min_noise_variances.empty()) fit_j.min_noise_variance = options_.min_noise_variances[j];
    FitSummary& s = summary.outputs[j];
    if (is_sparse()) {
      s = FitSparseHyperparameters(options_.kernel, options_.mean, options_.jitter, Xt, y, Zt,
                                   fit_j, warm);
      sparse[j].Compute(Z, X, y, Hyperparameters::Unpack(s.theta));
    } else {
      s = FitExactHyperparameters(options_.kernel, options_.mean, options_.jitter, Xt, y,
                                  fit_j, warm);
      exact[j].Compute(X, y, Hyperparameters::Unpack(s.theta));
    }
    if (options_.fit.log_progress) LOG(INFO) << "output " << j + 1 << "/" << r << ": " << s.BriefReport();
  };
  ParallelFor(r, over_outputs ? options_.fit.num_threads : 1, task);
  exact_ = std::move(exact);
  sparse_ = std::move(sparse);
  p_ = p;
  r_ = r;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

void MultiOutputGp::Compute(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y,
                            const std::vector<Hyperparameters>& hyperparameters) {
  CheckTrainingData(X, Y, 2);
  const int p = static_cast<int>(X.cols());
  const int r = static_cast<int>(Y.cols());
  if (static_cast<int>(hyperparameters.size()) != r) {
    throw DataError("expected " + std::to_string(r) + " hyperparameter sets, got " +
                    std::to_string(hyperparameters.size()));
  }
  std::vector<ExactGp> exact;
  std::vector<SparseGp> sparse;
  if (is_sparse()) {
    const Eigen::MatrixXd Z = SelectInducingPoints(X, options_.num_inducing, options_.inducing_seed);
    for (int j = 0; j < r; ++j) {
      sparse.emplace_back(SparseGp::Options{options_.kernel, options_.mean, options_.jitter}, p);
      sparse.back().Compute(Z, X, Y.col(j), hyperparameters[j]);
    }
  } else {
    for (int j = 0; j < r; ++j) {
      exact.emplace_back(ExactGp::Options{options_.kernel, options_.mean, options_.jitter}, p);
      exact.back().Compute(X, Y.col(j), hyperparameters[j]);
    }
  }
  exact_ = std::move(exact);
  sparse_ = std::move(sparse);
  p_ = p;
  r_ = r;
}

void MultiOutputGp::Append(const Eigen::Ref<const Eigen::VectorXd>& x,
                           const Eigen::Ref<const Eigen::VectorXd>& y) {
  CHECK(conditioned()) << "Append before Fit or Compute";
  CheckSample(x, y, p_, r_);
  for (int j = 0; j < r_; ++j) {
    if (is_sparse()) {
      sparse_[j].Append(x, y[j]);
    } else {
      exact_[j].Append(x, y[j]);
    }
  }
}

void MultiOutputGp::Reserve(int capacity) {
  for (ExactGp& gp : exact_) gp.Reserve(capacity);
}

MultiOutputFitSummary MultiOutputGp::Refit() {
  CHECK(conditioned()) << "Refit before Fit or Compute";
  Eigen::MatrixXd X = is_sparse() ? sparse_[0].Inputs() : exact_[0].Inputs();
  Eigen::MatrixXd Y(X.rows(), r_);
  std::vector<Eigen::VectorXd> warm;
  for (int j = 0; j < r_; ++j) {
    Y.col(j) = is_sparse() ? sparse_[j].Targets() : exact_[j].Targets();
    warm.push_back(is_sparse() ? sparse_[j].hyperparameters().Pack() : exact_[j].hyperparameters().Pack());
  }
  return FitAll(X, Y, warm);
}

void MultiOutputGp::Predict(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd* mean,
                            Eigen::VectorXd* variance, PredictWorkspace* ws, bool include_noise) const {
  CHECK(conditioned()) << "Predict before Fit or Compute";
  CheckQuery(x, p_);
  mean->resize(r_);
  if (variance != nullptr) variance->resize(r_);
  // Shared by every output: squared differences to the stored inputs and the mean basis.
  const int q = NumBasis(options_.mean, p_);
  ws->h.resize(q);
  if (q > 0) CalcBasis(options_.mean, p_, x.data(), ws->h.data());
  if (is_sparse()) {
    Kernel::CalcSquaredDifferences(sparse_[0].inducing_columns(), sparse_[0].num_inducing(),
                                   x.data(), &ws->D2);
  } else {
    Kernel::CalcSquaredDifferences(exact_[0].input_columns(), exact_[0].num_samples(), x.data(),
                                   &ws->D2);
  }
  for (int j = 0; j < r_; ++j) {
    double* v = variance != nullptr ? &(*variance)[j] : nullptr;
    if (is_sparse()) {
      sparse_[j].PredictFromShared(ws->D2, ws->h.data(), &(*mean)[j], v, ws);
      if (v != nullptr && include_noise) *v += sparse_[j].noise_variance();
    } else {
      exact_[j].PredictFromShared(ws->D2, ws->h.data(), &(*mean)[j], v, ws);
      if (v != nullptr && include_noise) *v += exact_[j].noise_variance();
    }
  }
}

MultiOutputGp MultiOutputGp::FromOutputs(const GpOptions& options, std::vector<ExactGp> exact,
                                         std::vector<SparseGp> sparse) {
  std::string error;
  if (!options.IsValid(&error)) throw DataError("model options: " + error);
  MultiOutputGp gp(options);
  const bool want_sparse = options.num_inducing > 0;
  if (want_sparse ? (!exact.empty() || sparse.empty()) : (exact.empty() || !sparse.empty())) {
    throw DataError(std::string("model: expected ") + (want_sparse ? "sparse" : "exact") + " outputs");
  }
  const int r = static_cast<int>(want_sparse ? sparse.size() : exact.size());
  const int p = want_sparse ? sparse[0].input_dim() : exact[0].input_dim();
  const int n = want_sparse ? sparse[0].num_samples() : exact[0].num_samples();
  for (int j = 0; j < r; ++j) {
    const int pj = want_sparse ? sparse[j].input_dim() : exact[j].input_dim();
    const int nj = want_sparse ? sparse[j].num_samples() : exact[j].num_samples();
    if (pj != p || nj != n) {
      throw DataError("model output " + std::to_string(j) + ": expected " + std::to_string(p) +
                      " inputs and " + std::to_string(n) + " samples, got " + std::to_string(pj) +
                      " and " + std::to_string(nj));
    }
    if (want_sparse && sparse[j].Inducing() != sparse[0].Inducing()) {
      throw DataError("model output " + std::to_string(j) + ": inducing inputs differ from output 0");
    }
  }
  gp.exact_ = std::move(exact);
  gp.sparse_ = std::move(sparse);
  gp.p_ = p;
  gp.r_ = r;
  return gp;
}

}  // namespace softdob::learning
