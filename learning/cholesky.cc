#include "learning/cholesky.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <sstream>
#include <thread>

#include "learning/errors.h"

namespace softdob::learning {

bool JitterOptions::IsValid(std::string* error) const {
  if (!(initial_relative > 0.0) || !std::isfinite(initial_relative)) {
    *error = "jitter initial_relative must be positive and finite";
    return false;
  }
  if (!(growth > 1.0) || !std::isfinite(growth)) {
    *error = "jitter growth must be > 1";
    return false;
  }
  if (max_tries < 0) {
    *error = "jitter max_tries must be >= 0";
    return false;
  }
  return true;
}

double CholeskyWithJitter(const JitterOptions& options, Eigen::MatrixXd* A, int threads) {
  CHECK_EQ(A->rows(), A->cols());
  const Eigen::Index n = A->rows();
  if (n == 0) return 0.0;
  const Eigen::VectorXd diagonal = A->diagonal();
  const double mean_diag = diagonal.mean();
  bool finite = std::isfinite(mean_diag);
  for (Eigen::Index j = 0; j < n && finite; ++j) finite = A->col(j).tail(n - j).allFinite();
  if (!finite) {
    throw NumericalError("kernel matrix (" + std::to_string(n) + " x " + std::to_string(n) +
                         ") holds a non-finite value");
  }
  double jitter = 0.0;
  for (int attempt = 0; attempt <= options.max_tries; ++attempt) {
    if (attempt > 0) {
      // Restore the lower triangle from the untouched upper one, then add the jitter.
      A->triangularView<Eigen::StrictlyLower>() = A->transpose();
      jitter = options.initial_relative * std::abs(mean_diag) * std::pow(options.growth, attempt - 1);
      A->diagonal() = diagonal.array() + jitter;
    }
    if (CholeskyInPlace(*A, threads) && A->diagonal().allFinite()) {
      if (attempt > 0) VLOG(1) << "Cholesky needed jitter " << jitter << " (n = " << n << ")";
      return jitter;
    }
  }
  std::ostringstream msg;
  msg << "kernel matrix (" << n << " x " << n << ", mean diagonal " << mean_diag
      << ") is not positive definite even with jitter " << jitter << " after "
      << options.max_tries << " jitter tries; check for a near-zero noise variance, "
      << "duplicate inputs or extreme length scales";
  throw NumericalError(msg.str());
}

namespace {

constexpr Eigen::Index kBaseBlock = 64;
constexpr Eigen::Index kCholeskyBaseBlock = 128;

// Runs a then b; concurrently (b on a second thread) when threads >= 2. Neither may throw.
template <typename A, typename B>
void RunPair(int threads, const A& a, const B& b) {
  if (threads >= 2) {
    std::thread t(b);
    a();
    t.join();
  } else {
    a();
    b();
  }
}

// Lower triangle of A <- its inverse (A lower triangular, nonsingular).
void InvertLowerInPlace(Eigen::Ref<Eigen::MatrixXd> A, int threads) {
  const Eigen::Index n = A.rows();
  if (n <= kBaseBlock) {
    Eigen::MatrixXd inv = Eigen::MatrixXd::Identity(n, n);
    A.triangularView<Eigen::Lower>().solveInPlace(inv);
    A.triangularView<Eigen::Lower>() = inv;
    return;
  }
  const Eigen::Index h = n / 2;
  const Eigen::Index m = n - h;
  auto A11 = A.topLeftCorner(h, h);
  auto A21 = A.bottomLeftCorner(m, h);
  auto A22 = A.bottomRightCorner(m, m);
  RunPair(threads, [&] { InvertLowerInPlace(A11, 1); }, [&] { InvertLowerInPlace(A22, 1); });
  // [A11 0; A21 A22]^-1 = [B11 0; -B22 A21 B11  B22], B = inverses of the diagonal blocks:
  // T = A21 B11 (rows independent), then A21 = -B22 T (columns independent).
  Eigen::MatrixXd T(m, h);
  const Eigen::Index r1 = m / 2;
  RunPair(
      threads, [&] { T.topRows(r1).noalias() = A21.topRows(r1) * A11.triangularView<Eigen::Lower>(); },
      [&] { T.bottomRows(m - r1).noalias() = A21.bottomRows(m - r1) * A11.triangularView<Eigen::Lower>(); });
  const Eigen::Index c1 = h / 2;
  RunPair(
      threads, [&] { A21.leftCols(c1).noalias() = -(A22.triangularView<Eigen::Lower>() * T.leftCols(c1)); },
      [&] {
        A21.rightCols(h - c1).noalias() = -(A22.triangularView<Eigen::Lower>() * T.rightCols(h - c1));
      });
}

// Lower triangle of A <- lower triangle of A^T A (A lower triangular), LAPACK's lauum.
void LowerTransposeTimesSelfInPlace(Eigen::Ref<Eigen::MatrixXd> A, int threads) {
  const Eigen::Index n = A.rows();
  if (n <= kBaseBlock) {
    const Eigen::MatrixXd Lo = A.triangularView<Eigen::Lower>();
    Eigen::MatrixXd P = Lo.transpose() * Lo;
    A.triangularView<Eigen::Lower>() = P;
    return;
  }
  const Eigen::Index h = n / 2;
  const Eigen::Index m = n - h;
  auto A11 = A.topLeftCorner(h, h);
  auto A21 = A.bottomLeftCorner(m, h);
  auto A22 = A.bottomRightCorner(m, m);
  // [A11 0; A21 A22]^T [A11 0; A21 A22] = [A11^T A11 + A21^T A21, .; A22^T A21, A22^T A22].
  // Both tasks read the original A21; the second needs the original A22 before its lauum.
  Eigen::MatrixXd T(m, h);
  RunPair(
      threads,
      [&] {
        LowerTransposeTimesSelfInPlace(A11, 1);
        A11.selfadjointView<Eigen::Lower>().rankUpdate(A21.transpose());
      },
      [&] {
        T.noalias() = A22.triangularView<Eigen::Lower>().transpose() * A21;
        LowerTransposeTimesSelfInPlace(A22, 1);
      });
  A21 = T;
}

}  // namespace

bool CholeskyInPlace(Eigen::Ref<Eigen::MatrixXd> A, int threads) {
  const Eigen::Index n = A.rows();
  if (n <= kCholeskyBaseBlock) {
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(A);
    return llt.info() == Eigen::Success;
  }
  const Eigen::Index h = n / 2;
  const Eigen::Index m = n - h;
  auto A11 = A.topLeftCorner(h, h);
  auto A21 = A.bottomLeftCorner(m, h);
  auto A22 = A.bottomRightCorner(m, m);
  // A11 = L11 L11^T; L21 = A21 L11^-T (rows independent); A22 - L21 L21^T = L22 L22^T.
  if (!CholeskyInPlace(A11, threads)) return false;
  const Eigen::Index r1 = m / 2;
  const auto L11t = A11.triangularView<Eigen::Lower>().transpose();
  RunPair(
      threads, [&] { L11t.solveInPlace<Eigen::OnTheRight>(A21.topRows(r1)); },
      [&] {
        auto rest = A21.bottomRows(m - r1);
        L11t.solveInPlace<Eigen::OnTheRight>(rest);
      });
  // Lower triangle of A22 -= L21 L21^T, split at s = m / sqrt(2) into two equal areas:
  // the top triangle, and the bottom rectangle plus triangle.
  const Eigen::Index s = static_cast<Eigen::Index>(static_cast<double>(m) / std::sqrt(2.0));
  RunPair(
      threads,
      [&] { A22.topLeftCorner(s, s).selfadjointView<Eigen::Lower>().rankUpdate(A21.topRows(s), -1.0); },
      [&] {
        A22.bottomLeftCorner(m - s, s).noalias() -= A21.bottomRows(m - s) * A21.topRows(s).transpose();
        A22.bottomRightCorner(m - s, m - s).selfadjointView<Eigen::Lower>().rankUpdate(
            A21.bottomRows(m - s), -1.0);
      });
  return CholeskyInPlace(A22, threads);
}

void InvertFromCholeskyInPlace(Eigen::Ref<Eigen::MatrixXd> L, int threads) {
  CHECK_EQ(L.rows(), L.cols());
  // A^-1 = L^-T L^-1.
  InvertLowerInPlace(L, threads);
  LowerTransposeTimesSelfInPlace(L, threads);
}

bool CholeskyAppend(int n, const Eigen::VectorXd& b, double a, Eigen::MatrixXd* L) {
  CHECK_GE(L->rows(), n + 1);
  CHECK_GE(L->cols(), n + 1);
  CHECK_EQ(b.size(), n);
  // l = L^-1 b (forward substitution), lambda^2 = a - l^T l.
  Eigen::VectorXd l = b;
  if (n > 0) L->topLeftCorner(n, n).triangularView<Eigen::Lower>().solveInPlace(l);
  const double schur = a - l.squaredNorm();
  if (!(schur > 1e-14 * std::abs(a)) || !std::isfinite(schur)) return false;
  L->row(n).head(n) = l.transpose();
  (*L)(n, n) = std::sqrt(schur);
  return true;
}

void CholeskyRankOneUpdate(Eigen::VectorXd x, Eigen::MatrixXd* L) {
  const Eigen::Index m = x.size();
  CHECK_GE(L->rows(), m);
  for (Eigen::Index k = 0; k < m; ++k) {
    // r = sqrt(L_kk^2 + x_k^2), c = r / L_kk, s = x_k / L_kk.
    const double lkk = (*L)(k, k);
    const double r = std::hypot(lkk, x[k]);
    const double c = r / lkk;
    const double s = x[k] / lkk;
    (*L)(k, k) = r;
    const Eigen::Index t = m - k - 1;
    if (t > 0) {
      auto col = L->col(k).segment(k + 1, t);
      auto xt = x.segment(k + 1, t);
      col = (col + s * xt) / c;
      xt = c * xt - s * col;
    }
  }
}

}  // namespace softdob::learning
