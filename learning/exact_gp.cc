#include "learning/exact_gp.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "learning/internal/data_checks.h"
#include "learning/errors.h"
#include "learning/marginal_likelihood.h"

namespace softdob::learning {

namespace {

Hyperparameters DefaultHyperparameters(int p) {
  Hyperparameters h;
  h.log_length_scales = Eigen::VectorXd::Zero(p);
  return h;
}

}  // namespace

ExactGp::ExactGp(const Options& options, int input_dim)
    : options_(options),
      p_(input_dim),
      q_(NumBasis(options.mean, input_dim)),
      h_(DefaultHyperparameters(input_dim)),
      kernel_(options.kernel, h_) {
  CHECK_GE(input_dim, 1);
  std::string error;
  CHECK(options.jitter.IsValid(&error)) << error;
}

void ExactGp::EnsureCapacity(int n) {
  if (L_.rows() >= n) return;
  const int capacity = std::max({n, 2 * static_cast<int>(L_.rows()), 16});
  L_.conservativeResize(capacity, capacity);
  Xt_.conservativeResize(p_, capacity);
  X_.conservativeResize(capacity, p_);
  y_.conservativeResize(capacity);
  W_.conservativeResize(capacity, q_);
  v_.conservativeResize(capacity);
}

void ExactGp::Compute(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                      const Hyperparameters& h) {
  CheckTrainingData(X, y, 2, p_, 1);
  if (h.input_dim() != p_) {
    throw DataError("hyperparameters: expected " + std::to_string(p_) + " length scales, got " +
                    std::to_string(h.input_dim()));
  }
  const int n = static_cast<int>(X.rows());
  EnsureCapacity(n);
  Xt_.leftCols(n) = X.transpose();
  X_.topRows(n) = X;
  y_.head(n) = y;
  n_ = n;
  Recompute(h);
}

void ExactGp::Recompute(const Hyperparameters& h) {
  CHECK_EQ(h.input_dim(), p_);
  CHECK_GE(n_, 1) << "Recompute needs stored samples";
  h_ = h;
  kernel_ = Kernel(options_.kernel, h_);
  Factorize();
}

void ExactGp::Factorize() {
  const int n = n_;
  // K = k(X, X) + sigma_n^2 I, then K + jitter I = L L^T.
  Eigen::MatrixXd K;
  kernel_.CalcGram(Xt_.leftCols(n), &K);
  K.diagonal().array() += h_.noise_variance();
  jitter_ = CholeskyWithJitter(options_.jitter, &K);
  L_.topLeftCorner(n, n) = K;
  const auto Lv = L_.topLeftCorner(n, n).triangularView<Eigen::Lower>();
  // W = L^-1 H, v = L^-1 y.
  Eigen::MatrixXd H;
  CalcBasisMatrix(options_.mean, Xt_, n, &H);
  if (q_ > 0) {
    Lv.solveInPlace(H);
    W_.topRows(n) = H;
  }
  Eigen::VectorXd v = y_.head(n);
  Lv.solveInPlace(v);
  v_.head(n) = v;
  UpdateMean();
}

void ExactGp::UpdateMean() {
  const double quad = CalcGlsAndAlpha(n_, L_, W_, v_, &beta_, &alpha_);
  double log_det_half = 0.0;
  for (int i = 0; i < n_; ++i) log_det_half += std::log(L_(i, i));
  // log p = -1/2 r^T K^-1 r - sum log L_ii - n/2 log 2 pi.
  log_marginal_likelihood_ = -0.5 * quad - log_det_half - 0.5 * n_ * std::log(2.0 * std::numbers::pi);
}

void ExactGp::Append(const Eigen::Ref<const Eigen::VectorXd>& x, double y) {
  CHECK(conditioned()) << "Append before Compute";
  CheckSample(x, Eigen::VectorXd::Constant(1, y), p_, 1);
  const int n = n_;
  EnsureCapacity(n + 1);
  Xt_.col(n) = x;
  X_.row(n) = x.transpose();
  y_[n] = y;
  // New column b = k(X, x), new diagonal a = k(x, x) + sigma_n^2 + jitter (the jitter in use,
  // so that the factor is that of the same matrix a batch refit would build).
  Eigen::VectorXd b;
  kernel_.CalcCrossVector(Xt_, n, x.data(), &b);
  const double a = kernel_.signal_variance() + h_.noise_variance() + jitter_;
  if (!CholeskyAppend(n, b, a, &L_)) {
    VLOG(1) << "bordered Cholesky append singular at n = " << n + 1 << ": refactorising";
    n_ = n + 1;
    Factorize();
    return;
  }
  const double lnn = L_(n, n);
  const auto l = L_.row(n).head(n).transpose();
  // Row n of W = L^-1 H and of v = L^-1 y by forward substitution:
  //   W_n = (h(x) - W^T l) / L_nn,  v_n = (y - v^T l) / L_nn.
  if (q_ > 0) {
    Eigen::VectorXd hx(q_);
    CalcBasis(options_.mean, p_, x.data(), hx.data());
    W_.row(n) = ((hx - W_.topRows(n).transpose() * l) / lnn).transpose();
  }
  v_[n] = (y - v_.head(n).dot(l)) / lnn;
  n_ = n + 1;
  UpdateMean();
}

void ExactGp::Predict(const double* x, double* mean, double* variance, PredictWorkspace* ws) const {
  CHECK(conditioned()) << "Predict before Compute";
  Kernel::CalcSquaredDifferences(X_, n_, x, &ws->D2);
  ws->h.resize(q_);
  if (q_ > 0) CalcBasis(options_.mean, p_, x, ws->h.data());
  PredictFromShared(ws->D2, ws->h.data(), mean, variance, ws);
}

void ExactGp::PredictFromShared(const Eigen::MatrixXd& D2, const double* hx, double* mean,
                                double* variance, PredictWorkspace* ws) const {
  CHECK(conditioned()) << "Predict before Compute";
  DCHECK_EQ(D2.rows(), n_);
  // k = k(X, x); mean = h(x)^T beta + k^T alpha.
  kernel_.CalcFromSquaredDifferences(D2, n_, &ws->r2, &ws->k);
  double m = ws->k.dot(alpha_);
  for (int i = 0; i < q_; ++i) m += hx[i] * beta_[i];
  *mean = m;
  if (variance != nullptr) {
    // variance = k(x, x) - |L^-1 k|^2, clamped at 0 against round-off.
    L_.topLeftCorner(n_, n_).triangularView<Eigen::Lower>().solveInPlace(ws->k);
    *variance = std::max(kernel_.signal_variance() - ws->k.squaredNorm(), 0.0);
  }
}

ExactGp::State ExactGp::GetState() const {
  State s;
  s.options = options_;
  s.hyperparameters = h_;
  s.Xt = Xt_.leftCols(n_);
  s.y = y_.head(n_);
  s.L = L_.topLeftCorner(n_, n_).triangularView<Eigen::Lower>();
  s.alpha = alpha_;
  s.beta = beta_;
  s.jitter = jitter_;
  s.log_marginal_likelihood = log_marginal_likelihood_;
  return s;
}

ExactGp ExactGp::FromState(const State& s) {
  const int p = static_cast<int>(s.Xt.rows());
  const int n = static_cast<int>(s.Xt.cols());
  if (p < 1) throw DataError("exact GP state: no input dimension");
  if (s.hyperparameters.input_dim() != p) {
    throw DataError("exact GP state: expected " + std::to_string(p) + " length scales, got " +
                    std::to_string(s.hyperparameters.input_dim()));
  }
  const int q = NumBasis(s.options.mean, p);
  if (n < 1 || s.y.size() != n || s.L.rows() != n || s.L.cols() != n || s.alpha.size() != n ||
      s.beta.size() != q) {
    throw DataError("exact GP state: inconsistent sizes (n = " + std::to_string(n) + ")");
  }
  if (!s.Xt.allFinite() || !s.y.allFinite() || !s.alpha.allFinite() || !s.beta.allFinite() ||
      !s.hyperparameters.Pack().allFinite() || !std::isfinite(s.jitter)) {
    throw DataError("exact GP state: non-finite value");
  }
  for (int i = 0; i < n; ++i) {
    if (!(s.L(i, i) > 0.0) || !s.L.col(i).tail(n - i).allFinite()) {
      throw DataError("exact GP state: Cholesky factor is not valid at column " + std::to_string(i));
    }
  }
  std::string error;
  if (!s.options.jitter.IsValid(&error)) throw DataError("exact GP state: " + error);
  ExactGp gp(s.options, p);
  gp.EnsureCapacity(n);
  gp.n_ = n;
  gp.h_ = s.hyperparameters;
  gp.kernel_ = Kernel(s.options.kernel, gp.h_);
  gp.Xt_.leftCols(n) = s.Xt;
  gp.X_.topRows(n) = s.Xt.transpose();
  gp.y_.head(n) = s.y;
  gp.L_.topLeftCorner(n, n) = s.L;
  gp.jitter_ = s.jitter;
  // W = L^-1 H, v = L^-1 y for later appends; alpha and beta restored as saved.
  const auto Lv = gp.L_.topLeftCorner(n, n).triangularView<Eigen::Lower>();
  if (q > 0) {
    Eigen::MatrixXd H;
    CalcBasisMatrix(s.options.mean, gp.Xt_, n, &H);
    Lv.solveInPlace(H);
    gp.W_.topRows(n) = H;
  }
  Eigen::VectorXd v = s.y;
  Lv.solveInPlace(v);
  gp.v_.head(n) = v;
  gp.UpdateMean();
  gp.alpha_ = s.alpha;
  gp.beta_ = s.beta;
  gp.log_marginal_likelihood_ = s.log_marginal_likelihood;
  return gp;
}

}  // namespace softdob::learning
