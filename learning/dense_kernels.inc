// The recursive blocked dense kernels of cholesky.h, included by cholesky.cc (namespace
// kernels_generic) and by dense_kernels_avx2.cc (namespace kernels_avx2, compiled with
// -mavx2 -mfma against a privately renamed Eigen). The including file defines
// SOFTDOB_DENSE_KERNELS_NAMESPACE and has included <Eigen/Core>, <Eigen/Cholesky>, <cmath>
// and <thread>; declarations in dense_kernels.h. No glog here (its inline templates would
// be compiled with the AVX2 flags too): preconditions are the callers'.

namespace softdob::learning::SOFTDOB_DENSE_KERNELS_NAMESPACE {

namespace {

constexpr Eigen::Index kBaseBlock = 64;
constexpr Eigen::Index kCholeskyBaseBlock = 128;

using MatrixRef = Eigen::Ref<Eigen::MatrixXd>;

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
void InvertLowerInPlace(MatrixRef A, int threads) {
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
void LowerTransposeTimesSelfInPlace(MatrixRef A, int threads) {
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

bool CholeskyRecursive(MatrixRef A, int threads) {
  const Eigen::Index n = A.rows();
  if (n <= kCholeskyBaseBlock) {
    Eigen::LLT<MatrixRef, Eigen::Lower> llt(A);
    return llt.info() == Eigen::Success;
  }
  const Eigen::Index h = n / 2;
  const Eigen::Index m = n - h;
  auto A11 = A.topLeftCorner(h, h);
  auto A21 = A.bottomLeftCorner(m, h);
  auto A22 = A.bottomRightCorner(m, m);
  // A11 = L11 L11^T; L21 = A21 L11^-T (rows independent); A22 - L21 L21^T = L22 L22^T.
  if (!CholeskyRecursive(A11, threads)) return false;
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
  return CholeskyRecursive(A22, threads);
}

using MatrixMap = Eigen::Map<Eigen::MatrixXd, Eigen::Unaligned, Eigen::OuterStride<>>;

}  // namespace

bool CholeskyLower(double* a, std::ptrdiff_t n, std::ptrdiff_t lda, int threads) {
  MatrixMap A(a, n, n, Eigen::OuterStride<>(lda));
  return CholeskyRecursive(A, threads);
}

void InvertFromCholeskyLower(double* a, std::ptrdiff_t n, std::ptrdiff_t lda, int threads) {
  MatrixMap L(a, n, n, Eigen::OuterStride<>(lda));
  // A^-1 = L^-T L^-1.
  InvertLowerInPlace(L, threads);
  LowerTransposeTimesSelfInPlace(L, threads);
}

}  // namespace softdob::learning::SOFTDOB_DENSE_KERNELS_NAMESPACE
