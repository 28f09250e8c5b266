// The recursive blocked dense kernels of cholesky.h and the O(n^2 p) Gram and gradient
// loops of kernels.cc and marginal_likelihood.cc, included by cholesky.cc (namespace
// kernels_generic) and by dense_kernels_avx2.cc (namespace kernels_avx2, compiled with
// -mavx2 -mfma against a privately renamed Eigen). The including file defines
// SOFTDOB_DENSE_KERNELS_NAMESPACE and has included <Eigen/Core>, <Eigen/Cholesky>,
// <algorithm>, <cmath>, <thread> and <vector>; declarations in dense_kernels.h. No glog here (its inline templates would
// be compiled with the AVX2 flags too): preconditions are the callers'.
// Results must not depend on the alignment of the callers' buffers (which are only 16-byte
// aligned while the AVX2 packets are 32 bytes): no elementwise expression with a
// non-exact scalar/packet difference (exp, sqrt of sums, reductions) is evaluated straight
// into or over caller memory; GEMM-type products pack their operands and are independent
// of it. Tested by CholeskyTest.DenseKernelsIndependentOfAlignment.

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

using MatrixMap = Eigen::Map<Eigen::MatrixXd, Eigen::Unaligned, Eigen::OuterStride<>>;
using ConstMatrixMap = Eigen::Map<const Eigen::MatrixXd, Eigen::Unaligned, Eigen::OuterStride<>>;
using ScratchMap = Eigen::Map<Eigen::MatrixXd>;

constexpr Eigen::Index kLevel3BaseBlock = 128;

using ConstMatrixRef = Eigen::Ref<const Eigen::MatrixXd>;

// B <- B L^-T (L lower triangular k x k, B r x k), recursively on L's columns so that most
// of the work is plain GEMM (Eigen's triangular solve runs its diagonal blocks through a
// slower kernel): [X1 X2] [L1^T L2^T; 0 L3^T] = [B1 B2] gives X1 L1^T = B1, then
// X2 L3^T = B2 - X1 L2^T.
void SolveRightLowerTranspose(ConstMatrixRef L, MatrixRef B) {
  const Eigen::Index k = L.rows();
  if (k <= kLevel3BaseBlock) {
    L.transpose().triangularView<Eigen::Upper>().solveInPlace<Eigen::OnTheRight>(B);
    return;
  }
  const Eigen::Index k1 = k / 2;
  const Eigen::Index k2 = k - k1;
  auto X1 = B.leftCols(k1);
  auto X2 = B.rightCols(k2);
  SolveRightLowerTranspose(L.topLeftCorner(k1, k1), X1);
  X2.noalias() -= X1 * L.bottomLeftCorner(k2, k1).transpose();
  SolveRightLowerTranspose(L.bottomRightCorner(k2, k2), X2);
}

// Lower triangle of C (m x m) += alpha A A^T (A m x k), recursively on C's rows so that
// the off-diagonal blocks are plain GEMM: C11 += alpha A1 A1^T, C21 += alpha A2 A1^T,
// C22 += alpha A2 A2^T.
void LowerRankUpdate(MatrixRef C, ConstMatrixRef A, double alpha) {
  const Eigen::Index m = C.rows();
  if (m <= kLevel3BaseBlock) {
    C.selfadjointView<Eigen::Lower>().rankUpdate(A, alpha);
    return;
  }
  const Eigen::Index m1 = m / 2;
  const Eigen::Index m2 = m - m1;
  LowerRankUpdate(C.topLeftCorner(m1, m1), A.topRows(m1), alpha);
  C.bottomLeftCorner(m2, m1).noalias() += alpha * (A.bottomRows(m2) * A.topRows(m1).transpose());
  LowerRankUpdate(C.bottomRightCorner(m2, m2), A.bottomRows(m2), alpha);
}

// The scratch (doubles) of InvertLowerInPlace for an n x n block: its T (m x h) is used
// after the two half-size inversions, which (concurrently when threads >= 2) use two
// disjoint regions at the same place.
Eigen::Index InvertLowerWork(Eigen::Index n, int threads) {
  if (n <= kBaseBlock) return 0;
  const Eigen::Index h = n / 2;
  const Eigen::Index m = n - h;
  const Eigen::Index a = InvertLowerWork(h, 1);
  const Eigen::Index b = InvertLowerWork(m, 1);
  return std::max(m * h, threads >= 2 ? a + b : std::max(a, b));
}

// Lower triangle of A <- its inverse (A lower triangular, nonsingular). work: at least
// InvertLowerWork(n, threads) doubles (any alignment: only operands of packed products).
void InvertLowerInPlace(MatrixRef A, int threads, double* work) {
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
  double* work22 = threads >= 2 ? work + InvertLowerWork(h, 1) : work;
  RunPair(threads, [&] { InvertLowerInPlace(A11, 1, work); }, [&] { InvertLowerInPlace(A22, 1, work22); });
  // [A11 0; A21 A22]^-1 = [B11 0; -B22 A21 B11  B22], B = inverses of the diagonal blocks:
  // T = A21 B11 (rows independent), then A21 = -B22 T (columns independent).
  ScratchMap T(work, m, h);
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

// The scratch of LowerTransposeTimesSelfInPlace: its T (m x h) lives through the second
// task (and concurrently with the first when threads >= 2), the half-size products use
// regions after it.
Eigen::Index LauumWork(Eigen::Index n, int threads) {
  if (n <= kBaseBlock) return 0;
  const Eigen::Index h = n / 2;
  const Eigen::Index m = n - h;
  const Eigen::Index a = LauumWork(h, 1);
  const Eigen::Index b = LauumWork(m, 1);
  return threads >= 2 ? m * h + a + b : std::max(a, m * h + b);
}

// Lower triangle of A <- lower triangle of A^T A (A lower triangular), LAPACK's lauum.
// work: at least LauumWork(n, threads) doubles.
void LowerTransposeTimesSelfInPlace(MatrixRef A, int threads, double* work) {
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
  ScratchMap T(work, m, h);
  double* work11 = threads >= 2 ? work + m * h + LauumWork(m, 1) : work;
  RunPair(
      threads,
      [&] {
        LowerTransposeTimesSelfInPlace(A11, 1, work11);
        LowerRankUpdate(A11, A21.transpose(), 1.0);
      },
      [&] {
        T.noalias() = A22.triangularView<Eigen::Lower>().transpose() * A21;
        LowerTransposeTimesSelfInPlace(A22, 1, work + m * h);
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
  RunPair(
      threads, [&] { SolveRightLowerTranspose(A11, A21.topRows(r1)); },
      [&] { SolveRightLowerTranspose(A11, A21.bottomRows(m - r1)); });
  // Lower triangle of A22 -= L21 L21^T, split at s = m / sqrt(2) into two equal areas:
  // the top triangle, and the bottom rectangle plus triangle.
  const Eigen::Index s = static_cast<Eigen::Index>(static_cast<double>(m) / std::sqrt(2.0));
  RunPair(
      threads, [&] { LowerRankUpdate(A22.topLeftCorner(s, s), A21.topRows(s), -1.0); },
      [&] {
        A22.bottomLeftCorner(m - s, s).noalias() -= A21.bottomRows(m - s) * A21.topRows(s).transpose();
        LowerRankUpdate(A22.bottomRightCorner(m - s, m - s), A21.bottomRows(m - s), -1.0);
      });
  return CholeskyRecursive(A22, threads);
}

}  // namespace

bool CholeskyLower(double* a, std::ptrdiff_t n, std::ptrdiff_t lda, int threads) {
  MatrixMap A(a, n, n, Eigen::OuterStride<>(lda));
  return CholeskyRecursive(A, threads);
}

std::ptrdiff_t InvertFromCholeskyWorkSize(std::ptrdiff_t n, int threads) {
  return std::max(InvertLowerWork(n, threads), LauumWork(n, threads));
}

void InvertFromCholeskyLower(double* a, std::ptrdiff_t n, std::ptrdiff_t lda, int threads,
                             double* work) {
  MatrixMap L(a, n, n, Eigen::OuterStride<>(lda));
  std::vector<double> own;
  if (work == nullptr) {
    own.resize(static_cast<std::size_t>(InvertFromCholeskyWorkSize(n, threads)));
    work = own.data();
  }
  // A^-1 = L^-T L^-1.
  InvertLowerInPlace(L, threads, work);
  LowerTransposeTimesSelfInPlace(L, threads, work);
}

void GramLower(int kernel, const double* x, std::ptrdiff_t n, std::ptrdiff_t ldx, int p,
               const double* il2, double sf2, double* k, std::ptrdiff_t ldk) {
  const ConstMatrixMap X(x, n, p, Eigen::OuterStride<>(ldx));
  MatrixMap K(k, n, n, Eigen::OuterStride<>(ldk));
  // Column-wise over the lower triangle, vectorised over i (one input dimension at a time,
  // contiguous in X). Computed into g (this file's allocation, aligned to the packet size)
  // and copied to K: an elementwise expression written straight into K would start with a
  // scalar (std::exp) peel up to the first packet-aligned element of K's column, and with
  // 32-byte packets where that is depends on where the caller's malloc put K (16-byte
  // aligned only), i.e. the last bit of K would depend on the allocation.
  Eigen::ArrayXd r2(n), s(n), g(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Index m = n - j;
    r2.head(m).setZero();
    for (int d = 0; d < p; ++d) {
      r2.head(m) += il2[d] * (X.col(d).tail(m).array() - X(j, d)).square();
    }
    if (kernel == 0) {
      g.head(m) = sf2 * (-0.5 * r2.head(m)).exp();
    } else {
      s.head(m) = (5.0 * r2.head(m)).sqrt();
      g.head(m) = sf2 * (1.0 + s.head(m) + s.head(m).square() / 3.0) * (-s.head(m)).exp();
    }
    K.col(j).tail(m) = g.head(m).matrix();
  }
}

void AccumulateLmlGradient(int kernel, const double* x, std::ptrdiff_t n, std::ptrdiff_t ldx,
                           int p, const double* il2, double sf2, const double* kinv,
                           std::ptrdiff_t ldk, const double* alpha, double* g_sf2, double* g_l) {
  const ConstMatrixMap X(x, n, p, Eigen::OuterStride<>(ldx));
  const ConstMatrixMap Kinv(kinv, n, n, Eigen::OuterStride<>(ldk));
  const Eigen::Map<const Eigen::ArrayXd> a(alpha, n);
  Eigen::Map<Eigen::VectorXd> gl(g_l, p);
  double gs = 0.0;
  Eigen::MatrixXd D2(n, p);
  Eigen::ArrayXd r2(n), w(n), c(n), s(n), e(n);
  for (Eigen::Index j = 0; j + 1 < n; ++j) {
    const Eigen::Index m = n - 1 - j;
    // D2(i, d) = (x_id - x_jd)^2 / l_d^2, r2 = sum_d D2(i, d), for i = j+1..n-1.
    for (int d = 0; d < p; ++d) {
      D2.col(d).head(m) = il2[d] * (X.col(d).tail(m).array() - X(j, d)).square();
    }
    r2.head(m) = D2.topRows(m).rowwise().sum();
    w.head(m) = a.tail(m) * a[j] - Kinv.col(j).tail(m).array();
    if (kernel == 0) {
      c.head(m) = w.head(m) * (-0.5 * r2.head(m)).exp();
      gs += c.head(m).sum();
    } else {
      s.head(m) = (5.0 * r2.head(m)).sqrt();
      e.head(m) = (-s.head(m)).exp();
      gs += (w.head(m) * (1.0 + s.head(m) + s.head(m).square() / 3.0) * e.head(m)).sum();
      c.head(m) = w.head(m) * (5.0 / 3.0) * (1.0 + s.head(m)) * e.head(m);
    }
    // d/d log l_d += sum_i sf2 W_ij G_ij D2(i, d).
    gl.noalias() += sf2 * D2.topRows(m).transpose() * c.head(m).matrix();
  }
  *g_sf2 += sf2 * gs;
}

double SymmetricQuadraticForm(const double* c, std::ptrdiff_t m, std::ptrdiff_t ldc,
                              const double* k) {
  // k^T C k = sum_j k_j (C_jj k_j + 2 sum_{i > j} C_ij k_i), the inner sums by packets with
  // unaligned loads from the first element on (no alignment peel, see the top of the file)
  // into four accumulators (enough independent multiply-adds to hide their latency), then
  // one packet at a time, the remainder scalar: the same operations for any alignment.
  namespace ei = Eigen::internal;
  using Packet = ei::packet_traits<double>::type;
  constexpr std::ptrdiff_t kSize = ei::unpacket_traits<Packet>::size;
  double q = 0.0;
  for (std::ptrdiff_t j = 0; j < m; ++j) {
    const double* col = c + j * ldc;
    std::ptrdiff_t i = j + 1;
    Packet acc0 = ei::pset1<Packet>(0.0);
    Packet acc1 = acc0, acc2 = acc0, acc3 = acc0;
    for (; i + 4 * kSize <= m; i += 4 * kSize) {
      acc0 = ei::pmadd(ei::ploadu<Packet>(col + i), ei::ploadu<Packet>(k + i), acc0);
      acc1 = ei::pmadd(ei::ploadu<Packet>(col + i + kSize), ei::ploadu<Packet>(k + i + kSize), acc1);
      acc2 = ei::pmadd(ei::ploadu<Packet>(col + i + 2 * kSize), ei::ploadu<Packet>(k + i + 2 * kSize),
                       acc2);
      acc3 = ei::pmadd(ei::ploadu<Packet>(col + i + 3 * kSize), ei::ploadu<Packet>(k + i + 3 * kSize),
                       acc3);
    }
    for (; i + kSize <= m; i += kSize) {
      acc0 = ei::pmadd(ei::ploadu<Packet>(col + i), ei::ploadu<Packet>(k + i), acc0);
    }
    double t = ei::predux(ei::padd(ei::padd(acc0, acc1), ei::padd(acc2, acc3)));
    for (; i < m; ++i) t += col[i] * k[i];
    q += k[j] * (col[j] * k[j] + 2.0 * t);
  }
  return q;
}

}  // namespace softdob::learning::SOFTDOB_DENSE_KERNELS_NAMESPACE
