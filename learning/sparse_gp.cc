#include "learning/sparse_gp.h"

#include <glog/logging.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "learning/internal/data_checks.h"
#include "learning/internal/dense_kernels.h"
#include "learning/errors.h"

namespace softdob::learning {

namespace {

// In place lower Cholesky of B (B >= I by construction, so no jitter is needed; a failure
// means non-finite input).
void FactorizeB(Eigen::MatrixXd* B) {
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(*B);
  if (llt.info() != Eigen::Success || !B->diagonal().allFinite()) {
    throw NumericalError("VFE: I + A A^T / sigma_n^2 is not positive definite (non-finite kernel?)");
  }
}

// g_l(d) += sum_{i, j} W(i, j) sf2 G(r_ij) (P(i, d) - Qt(d, j))^2 / l_d^2 over the m rows of P
// (m x p) and the columns of Qt (p x n); G as in Kernel::LengthScaleWeight.
void AccumulateLengthScaleGradient(const Kernel& kernel, const Eigen::MatrixXd& P,
                                   const Eigen::MatrixXd& Qt, const Eigen::MatrixXd& W,
                                   Eigen::VectorXd* g_l) {
  const int p = kernel.input_dim();
  const Eigen::Index m = P.rows();
  const Eigen::VectorXd& il2 = kernel.inverse_squared_length_scales();
  Eigen::MatrixXd D2(m, p);
  Eigen::ArrayXd r2(m), c(m);
  for (Eigen::Index j = 0; j < Qt.cols(); ++j) {
    for (int d = 0; d < p; ++d) D2.col(d) = il2[d] * (P.col(d).array() - Qt(d, j)).square();
    r2 = D2.rowwise().sum();
    if (kernel.type() == KernelType::kSquaredExponential) {
      c = W.col(j).array() * (-0.5 * r2).exp();
    } else {
      const Eigen::ArrayXd s = (5.0 * r2).sqrt();
      c = W.col(j).array() * (5.0 / 3.0) * (1.0 + s) * (-s).exp();
    }
    g_l->noalias() += kernel.signal_variance() * D2.transpose() * c.matrix();
  }
}

}  // namespace

double CalcVfeBound(KernelType kernel_type, MeanType mean, const JitterOptions& jitter,
                    const Eigen::MatrixXd& Xt, const Eigen::VectorXd& y, const Eigen::MatrixXd& Zt,
                    const Eigen::VectorXd& theta, Eigen::VectorXd* gradient, VfeWorkspace* ws) {
  const int p = static_cast<int>(Xt.rows());
  const int n = static_cast<int>(Xt.cols());
  const int m = static_cast<int>(Zt.cols());
  CHECK_EQ(Zt.rows(), p);
  CHECK_EQ(y.size(), n);
  CHECK_EQ(theta.size(), p + 2);
  const Hyperparameters h = Hyperparameters::Unpack(theta);
  const Kernel kernel(kernel_type, h);
  const double sf2 = kernel.signal_variance();
  const double sn2 = h.noise_variance();

  // Kmm + jitter = Lm Lm^T; A = Lm^-1 Kmn.
  kernel.CalcGram(Zt, &ws->Kmm);
  ws->Lm = ws->Kmm;
  ws->jitter = CholeskyWithJitter(jitter, &ws->Lm);
  auto Lm = ws->Lm.triangularView<Eigen::Lower>();
  kernel.CalcCross(Zt, Xt, &ws->Kmn);
  ws->A = ws->Kmn;
  Lm.solveInPlace(ws->A);
  const Eigen::MatrixXd& A = ws->A;
  // B = I + A A^T / sigma_n^2 = LB LB^T (B kept in the upper triangle for the gradient).
  ws->B.setIdentity(m, m);
  ws->B.selfadjointView<Eigen::Lower>().rankUpdate(A, 1.0 / sn2);
  ws->B.triangularView<Eigen::StrictlyUpper>() = ws->B.transpose();
  const Eigen::MatrixXd B_full = gradient != nullptr ? ws->B : Eigen::MatrixXd();
  FactorizeB(&ws->B);
  auto LB = ws->B.triangularView<Eigen::Lower>();

  // Sigma^-1 v = (v - A^T B^-1 A v / sigma_n^2) / sigma_n^2 (Woodbury).
  auto apply_sigma_inv = [&](const Eigen::MatrixXd& v) -> Eigen::MatrixXd {
    Eigen::MatrixXd t = A * v;
    LB.solveInPlace(t);
    LB.transpose().solveInPlace(t);
    return (v - A.transpose() * t / sn2) / sn2;
  };
  // GLS beta = (H^T Sigma^-1 H)^-1 H^T Sigma^-1 y; r = y - H beta.
  CalcBasisMatrix(mean, Xt, n, &ws->H);
  ws->r = y;
  if (ws->H.cols() > 0) {
    const Eigen::MatrixXd SiH = apply_sigma_inv(ws->H);
    const Eigen::MatrixXd HtSiH = ws->H.transpose() * SiH;
    ws->beta = HtSiH.completeOrthogonalDecomposition().solve(SiH.transpose() * y);
    ws->r.noalias() -= ws->H * ws->beta;
  } else {
    ws->beta.resize(0);
  }
  const Eigen::VectorXd& r = ws->r;
  // c = LB^-1 A r; r^T Sigma^-1 r = (r^T r - |c|^2 / sigma_n^2) / sigma_n^2.
  Eigen::VectorXd c = A * r;
  LB.solveInPlace(c);
  const double quad = (r.squaredNorm() - c.squaredNorm() / sn2) / sn2;
  const double log_det = n * std::log(sn2) + 2.0 * ws->B.diagonal().array().log().sum();
  const double trace_q = A.squaredNorm();
  const double trace_gap = n * sf2 - trace_q;  // tr(Knn - Qnn)
  const double bound = -0.5 * quad - 0.5 * log_det - 0.5 * n * std::log(2.0 * std::numbers::pi) -
                       trace_gap / (2.0 * sn2);
  if (gradient == nullptr) return bound;

  // g = Sigma^-1 r, Ag = A g.
  Eigen::VectorXd binv_ar = c;
  LB.transpose().solveInPlace(binv_ar);
  const Eigen::VectorXd g = (r - A.transpose() * binv_ar / sn2) / sn2;
  const Eigen::VectorXd Ag = A * g;
  Eigen::MatrixXd Binv = Eigen::MatrixXd::Identity(m, m);
  LB.solveInPlace(Binv);
  LB.transpose().solveInPlace(Binv);
  // U = Lm^-T [(A g) g^T + (I - B^-1) A / sigma_n^2]   (M x N).
  ws->U = (A - Binv * A) / sn2;
  ws->U.noalias() += Ag * g.transpose();
  Lm.transpose().solveInPlace(ws->U);
  // V = -1/2 Lm^-T [(A g)(A g)^T + B - 2 I + B^-1] Lm^-1   (M x M, symmetric).
  ws->V = B_full + Binv;
  ws->V.diagonal().array() -= 2.0;
  ws->V.noalias() += Ag * Ag.transpose();
  Lm.transpose().solveInPlace(ws->V);
  ws->V.transposeInPlace();
  Lm.transpose().solveInPlace(ws->V);
  ws->V *= -0.5;

  gradient->resize(p + 2);
  // d/d log sigma_f^2: dKmn = Kmn, dKmm = Kmm, d tr(Knn) = N sigma_f^2.
  (*gradient)[0] = (ws->U.array() * ws->Kmn.array()).sum() + (ws->V.array() * ws->Kmm.array()).sum() -
                   n * sf2 / (2.0 * sn2);
  Eigen::VectorXd g_l = Eigen::VectorXd::Zero(p);
  ws->Z = Zt.transpose();
  AccumulateLengthScaleGradient(kernel, ws->Z, Xt, ws->U, &g_l);
  AccumulateLengthScaleGradient(kernel, ws->Z, Zt, ws->V, &g_l);
  gradient->segment(1, p) = g_l;
  (*gradient)[p + 1] = 0.5 * sn2 * (g.squaredNorm() - (n - m + Binv.trace()) / sn2) +
                       trace_gap / (2.0 * sn2);
  return bound;
}

Eigen::MatrixXd SelectInducingPoints(const Eigen::MatrixXd& X, int m, uint64_t seed) {
  CHECK_GE(m, 1);
  CHECK_GE(X.rows(), 1);
  const Eigen::Index n = X.rows();
  // Standardise each dimension (constant dimensions left as they are).
  Eigen::RowVectorXd sd = ((X.rowwise() - X.colwise().mean()).array().square().colwise().mean()).sqrt();
  for (Eigen::Index d = 0; d < sd.size(); ++d) if (!(sd[d] > 0.0)) sd[d] = 1.0;
  const Eigen::MatrixXd S = X.array().rowwise() / sd.array();
  std::mt19937_64 rng(seed);
  auto uniform01 = [&rng]() { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<Eigen::Index> chosen;
  chosen.push_back(std::min<Eigen::Index>(static_cast<Eigen::Index>(uniform01() * n), n - 1));
  Eigen::ArrayXd dist = (S.rowwise() - S.row(chosen[0])).rowwise().squaredNorm().array();
  while (static_cast<int>(chosen.size()) < m) {
    const double total = dist.sum();
    if (!(total > 0.0)) break;  // every remaining row duplicates a chosen one
    // D^2 sampling: the first index whose cumulative distance exceeds u * total.
    const double target = uniform01() * total;
    double cumulative = 0.0;
    Eigen::Index pick = -1;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (dist[i] <= 0.0) continue;
      cumulative += dist[i];
      pick = i;
      if (cumulative > target) break;
    }
    chosen.push_back(pick);
    dist = dist.min((S.rowwise() - S.row(pick)).rowwise().squaredNorm().array());
  }
  Eigen::MatrixXd Z(chosen.size(), X.cols());
  for (size_t k = 0; k < chosen.size(); ++k) Z.row(k) = X.row(chosen[k]);
  return Z;
}

SparseGp::SparseGp(const Options& options, int input_dim)
    : options_(options),
      p_(input_dim),
      q_(NumBasis(options.mean, input_dim)),
      h_(),
      kernel_(options.kernel, [input_dim] {
        Hyperparameters h;
        h.log_length_scales = Eigen::VectorXd::Zero(std::max(input_dim, 1));
        return h;
      }()) {
  CHECK_GE(input_dim, 1);
  h_.log_length_scales = Eigen::VectorXd::Zero(input_dim);
  std::string error;
  CHECK(options.jitter.IsValid(&error)) << error;
}

void SparseGp::Compute(const Eigen::MatrixXd& Z, const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                       const Hyperparameters& h) {
  CheckTrainingData(X, y, 2, p_, 1);
  if (Z.cols() != p_ || Z.rows() < 1 || !Z.allFinite()) {
    throw DataError("inducing inputs: expected at least 1 finite row of " + std::to_string(p_) +
                    " values, got " + std::to_string(Z.rows()) + " x " + std::to_string(Z.cols()));
  }
  if (h.input_dim() != p_) {
    throw DataError("hyperparameters: expected " + std::to_string(p_) + " length scales, got " +
                    std::to_string(h.input_dim()));
  }
  Zt_ = Z.transpose();
  Z_ = Z;
  n_ = static_cast<int>(X.rows());
  Xt_ = X.transpose();
  y_ = y;
  Recompute(h);
}

void SparseGp::Recompute(const Hyperparameters& h) {
  CHECK_EQ(h.input_dim(), p_);
  CHECK_GE(n_, 1);
  h_ = h;
  kernel_ = Kernel(options_.kernel, h_);
  Factorize();
}

void SparseGp::Factorize() {
  const int m = num_inducing();
  const double sn2 = h_.noise_variance();
  // Kmm + jitter = Lm Lm^T; A = Lm^-1 Kmn; B = I + A A^T / sigma_n^2 = LB LB^T.
  kernel_.CalcGram(Zt_, &Lm_);
  jitter_ = CholeskyWithJitter(options_.jitter, &Lm_);
  auto Lm = Lm_.triangularView<Eigen::Lower>();
  Eigen::MatrixXd A;
  kernel_.CalcCross(Zt_, Xt_.leftCols(n_), &A);
  Lm.solveInPlace(A);
  LB_.setIdentity(m, m);
  LB_.selfadjointView<Eigen::Lower>().rankUpdate(A, 1.0 / sn2);
  FactorizeB(&LB_);
  // Sufficient statistics of the data.
  Eigen::MatrixXd H;
  CalcBasisMatrix(options_.mean, Xt_, n_, &H);
  const Eigen::VectorXd y = y_.head(n_);
  AH_ = A * H;
  Ay_ = A * y;
  yty_ = y.squaredNorm();
  Hty_ = H.transpose() * y;
  HtH_ = H.transpose() * H;
  trace_q_ = A.squaredNorm();
  // C = Lm^-T (I - B^-1) Lm^-1 = Kmm^-1 - (Kmm + Kmn Knm / sigma_n^2)^-1.
  Eigen::MatrixXd Binv = Eigen::MatrixXd::Identity(m, m);
  LB_.triangularView<Eigen::Lower>().solveInPlace(Binv);
  LB_.triangularView<Eigen::Lower>().transpose().solveInPlace(Binv);
  C_ = Eigen::MatrixXd::Identity(m, m) - Binv;
  Lm.transpose().solveInPlace(C_);
  C_.transposeInPlace();
  Lm.transpose().solveInPlace(C_);
  C_ = 0.5 * (C_ + C_.transpose()).eval();
  Refresh();
}

void SparseGp::Refresh() {
  const double sn2 = h_.noise_variance();
  auto LB = LB_.triangularView<Eigen::Lower>();
  // H^T Sigma^-1 H = (HtH - P^T P / sigma_n^2) / sigma_n^2, P = LB^-1 A H,
  // H^T Sigma^-1 y = (Hty - P^T cy / sigma_n^2) / sigma_n^2, cy = LB^-1 A y.
  Eigen::VectorXd cy = Ay_;
  LB.solveInPlace(cy);
  Eigen::VectorXd c = cy;
  if (q_ > 0) {
    Eigen::MatrixXd P = AH_;
    LB.solveInPlace(P);
    const Eigen::MatrixXd HtSiH = (HtH_ - P.transpose() * P / sn2) / sn2;
    const Eigen::VectorXd HtSiy = (Hty_ - P.transpose() * cy / sn2) / sn2;
    beta_ = HtSiH.completeOrthogonalDecomposition().solve(HtSiy);
    // c = LB^-1 A r = cy - P beta.
    c.noalias() -= P * beta_;
  } else {
    beta_.resize(0);
  }
  // r^T r = y^T y - 2 beta^T H^T y + beta^T H^T H beta.
  const double rtr = q_ > 0 ? yty_ - 2.0 * beta_.dot(Hty_) + beta_.dot(HtH_ * beta_) : yty_;
  const double quad = (rtr - c.squaredNorm() / sn2) / sn2;
  const double log_det = n_ * std::log(sn2) + 2.0 * LB_.diagonal().array().log().sum();
  log_marginal_likelihood_ = -0.5 * quad - 0.5 * log_det -
                             0.5 * n_ * std::log(2.0 * std::numbers::pi) -
                             (n_ * kernel_.signal_variance() - trace_q_) / (2.0 * sn2);
  // w = Lm^-T LB^-T c / sigma_n^2.
  w_ = c / sn2;
  LB.transpose().solveInPlace(w_);
  Lm_.triangularView<Eigen::Lower>().transpose().solveInPlace(w_);
}

void SparseGp::Append(const Eigen::Ref<const Eigen::VectorXd>& x, double y) {
  CHECK(conditioned()) << "Append before Compute";
  CheckSample(x, Eigen::VectorXd::Constant(1, y), p_, 1);
  const double sn2 = h_.noise_variance();
  if (Xt_.cols() <= n_) {
    const int capacity = std::max(2 * n_, 16);
    Xt_.conservativeResize(p_, capacity);
    y_.conservativeResize(capacity);
  }
  Xt_.col(n_) = x;
  y_[n_] = y;
  // a = Lm^-1 k(Z, x); u = a / sigma_n.
  Eigen::VectorXd a;
  kernel_.CalcCrossVector(Zt_, num_inducing(), x.data(), &a);
  Lm_.triangularView<Eigen::Lower>().solveInPlace(a);
  const Eigen::VectorXd u = a / std::sqrt(sn2);
  // Sherman-Morrison with the old factor: (B + u u^T)^-1 = B^-1 - b b^T / (1 + u^T b),
  // b = B^-1 u, hence C += e e^T / (1 + u^T b), e = Lm^-T b.
  Eigen::VectorXd b = u;
  LB_.triangularView<Eigen::Lower>().solveInPlace(b);
  LB_.triangularView<Eigen::Lower>().transpose().solveInPlace(b);
  const double denom = 1.0 + u.dot(b);
  Eigen::VectorXd e = b;
  Lm_.triangularView<Eigen::Lower>().transpose().solveInPlace(e);
  C_.noalias() += e * e.transpose() / denom;
  // B += u u^T: rank-one update of LB.
  CholeskyRankOneUpdate(u, &LB_);
  // Statistics.
  Eigen::VectorXd hx(q_);
  if (q_ > 0) CalcBasis(options_.mean, p_, x.data(), hx.data());
  if (q_ > 0) {
    AH_.noalias() += a * hx.transpose();
    Hty_ += y * hx;
    HtH_.noalias() += hx * hx.transpose();
  }
  Ay_ += y * a;
  yty_ += y * y;
  trace_q_ += a.squaredNorm();
  ++n_;
  Refresh();
}

void SparseGp::Predict(const double* x, double* mean, double* variance, PredictWorkspace* ws) const {
  CHECK(conditioned()) << "Predict before Compute";
  Kernel::CalcSquaredDifferences(Z_, num_inducing(), x, &ws->D2);
  ws->h.resize(q_);
  if (q_ > 0) CalcBasis(options_.mean, p_, x, ws->h.data());
  PredictFromShared(ws->D2, ws->h.data(), mean, variance, ws);
}

void SparseGp::PredictFromShared(const Eigen::MatrixXd& D2, const double* hx, double* mean,
                                 double* variance, PredictWorkspace* ws) const {
  CHECK(conditioned()) << "Predict before Compute";
  const int m = num_inducing();
  DCHECK_EQ(D2.rows(), m);
  kernel_.CalcFromSquaredDifferences(D2, m, &ws->r2, &ws->k);
  double mu = ws->k.dot(w_);
  for (int i = 0; i < q_; ++i) mu += hx[i] * beta_[i];
  *mean = mu;
  if (variance != nullptr) {
    // variance = k(x, x) - k^T C k, C's lower triangle read once (dense_kernels.h).
    const double ktck =
        ActiveDenseKernels().symmetric_quadratic_form(C_.data(), m, C_.outerStride(), ws->k.data());
    *variance = std::max(kernel_.signal_variance() - ktck, 0.0);
  }
}

SparseGp::State SparseGp::GetState() const {
  State s;
  s.options = options_;
  s.hyperparameters = h_;
  s.Zt = Zt_;
  s.Xt = Xt_.leftCols(n_);
  s.y = y_.head(n_);
  s.Lm = Lm_;
  s.LB = LB_;
  s.C = C_;
  s.AH = AH_;
  s.Ay = Ay_;
  s.Hty = Hty_;
  s.HtH = HtH_;
  s.yty = yty_;
  s.trace_q = trace_q_;
  s.jitter = jitter_;
  s.w = w_;
  s.beta = beta_;
  s.log_marginal_likelihood = log_marginal_likelihood_;
  return s;
}

SparseGp SparseGp::FromState(const State& s) {
  const int p = static_cast<int>(s.Zt.rows());
  const int m = static_cast<int>(s.Zt.cols());
  const int n = static_cast<int>(s.Xt.cols());
  if (p < 1 || m < 1) throw DataError("sparse GP state: no inducing inputs");
  const int q = NumBasis(s.options.mean, p);
  const bool sizes_ok = s.hyperparameters.input_dim() == p && s.Xt.rows() == p && n >= 1 &&
                        s.y.size() == n && s.Lm.rows() == m && s.Lm.cols() == m &&
                        s.LB.rows() == m && s.LB.cols() == m && s.C.rows() == m && s.C.cols() == m &&
                        s.AH.rows() == m && s.AH.cols() == q && s.Ay.size() == m &&
                        s.Hty.size() == q && s.HtH.rows() == q && s.HtH.cols() == q &&
                        s.w.size() == m && s.beta.size() == q;
  if (!sizes_ok) throw DataError("sparse GP state: inconsistent sizes (M = " + std::to_string(m) + ")");
  const bool finite = s.Zt.allFinite() && s.Xt.allFinite() && s.y.allFinite() && s.Lm.allFinite() &&
                      s.LB.allFinite() && s.C.allFinite() && s.AH.allFinite() && s.Ay.allFinite() &&
                      s.Hty.allFinite() && s.HtH.allFinite() && s.w.allFinite() &&
                      s.beta.allFinite() && s.hyperparameters.Pack().allFinite();
  if (!finite) throw DataError("sparse GP state: non-finite value");
  std::string error;
  if (!s.options.jitter.IsValid(&error)) throw DataError("sparse GP state: " + error);
  SparseGp gp(s.options, p);
  gp.h_ = s.hyperparameters;
  gp.kernel_ = Kernel(s.options.kernel, gp.h_);
  gp.n_ = n;
  gp.Zt_ = s.Zt;
  gp.Z_ = s.Zt.transpose();
  gp.Xt_ = s.Xt;
  gp.y_ = s.y;
  gp.Lm_ = s.Lm;
  gp.LB_ = s.LB;
  gp.C_ = s.C;
  gp.AH_ = s.AH;
  gp.Ay_ = s.Ay;
  gp.Hty_ = s.Hty;
  gp.HtH_ = s.HtH;
  gp.yty_ = s.yty;
  gp.trace_q_ = s.trace_q;
  gp.jitter_ = s.jitter;
  gp.w_ = s.w;
  gp.beta_ = s.beta;
  gp.log_marginal_likelihood_ = s.log_marginal_likelihood;
  return gp;
}

}  // namespace softdob::learning
