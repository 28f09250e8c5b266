#include "learning/cholesky.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <thread>

#include "learning/dense_kernels.h"
#include "learning/errors.h"

#define SOFTDOB_DENSE_KERNELS_NAMESPACE kernels_generic
#include "learning/dense_kernels.inc"
#undef SOFTDOB_DENSE_KERNELS_NAMESPACE

#if !SOFTDOB_HAVE_AVX2_KERNELS
// Built without dense_kernels_avx2.cc (not x86-64, or SOFTDOB_AVX2_KERNELS=OFF): never
// selected (DenseIsaAvailable(kAvx2) is false), defined so that the dispatch links.
namespace softdob::learning::kernels_avx2 {
bool CholeskyLower(double*, std::ptrdiff_t, std::ptrdiff_t, int) { std::abort(); }
void InvertFromCholeskyLower(double*, std::ptrdiff_t, std::ptrdiff_t, int) { std::abort(); }
}  // namespace softdob::learning::kernels_avx2
#endif

namespace softdob::learning {

namespace {

bool CpuHasAvx2() {
#if SOFTDOB_HAVE_AVX2_KERNELS && (defined(__x86_64__) || defined(__i386__))
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

// The selected DenseIsa: the best available one, unless SOFTDOB_DENSE_ISA=generic.
std::atomic<int>& SelectedIsa() {
  static std::atomic<int> isa([] {
    const char* env = std::getenv("SOFTDOB_DENSE_ISA");
    if (env != nullptr && std::strcmp(env, "generic") == 0) return static_cast<int>(DenseIsa::kGeneric);
    return static_cast<int>(CpuHasAvx2() ? DenseIsa::kAvx2 : DenseIsa::kGeneric);
  }());
  return isa;
}

}  // namespace

bool DenseIsaAvailable(DenseIsa isa) {
  return isa == DenseIsa::kGeneric || (isa == DenseIsa::kAvx2 && CpuHasAvx2());
}

DenseIsa ActiveDenseIsa() { return static_cast<DenseIsa>(SelectedIsa().load(std::memory_order_relaxed)); }

bool SetDenseIsa(DenseIsa isa) {
  if (!DenseIsaAvailable(isa)) return false;
  SelectedIsa().store(static_cast<int>(isa), std::memory_order_relaxed);
  return true;
}

std::string DenseIsaName(DenseIsa isa) { return isa == DenseIsa::kAvx2 ? "avx2" : "generic"; }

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

bool CholeskyInPlace(Eigen::Ref<Eigen::MatrixXd> A, int threads) {
  CHECK_EQ(A.rows(), A.cols());
  if (ActiveDenseIsa() == DenseIsa::kAvx2) {
    return kernels_avx2::CholeskyLower(A.data(), A.rows(), A.outerStride(), threads);
  }
  return kernels_generic::CholeskyLower(A.data(), A.rows(), A.outerStride(), threads);
}

void InvertFromCholeskyInPlace(Eigen::Ref<Eigen::MatrixXd> L, int threads) {
  CHECK_EQ(L.rows(), L.cols());
  if (ActiveDenseIsa() == DenseIsa::kAvx2) {
    kernels_avx2::InvertFromCholeskyLower(L.data(), L.rows(), L.outerStride(), threads);
  } else {
    kernels_generic::InvertFromCholeskyLower(L.data(), L.rows(), L.outerStride(), threads);
  }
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
