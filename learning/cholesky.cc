#include "learning/cholesky.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <thread>
#include <vector>

#include "learning/internal/dense_kernels.h"
#include "learning/errors.h"

#define SOFTDOB_DENSE_KERNELS_NAMESPACE kernels_generic
#include "learning/internal/dense_kernels.inc"
#undef SOFTDOB_DENSE_KERNELS_NAMESPACE

namespace softdob::learning {

namespace {

#define SOFTDOB_DENSE_KERNEL_TABLE(ns)                                                        \
  DenseKernels {                                                                              \
    &ns::CholeskyLower, &ns::InvertFromCholeskyWorkSize, &ns::InvertFromCholeskyLower,       \
        &ns::GramLower, &ns::AccumulateLmlGradient, &ns::SymmetricQuadraticForm              \
  }

// The tables of the instruction sets built in, indexed by DenseIsa; a copy left out of the
// build (not x86-64, SOFTDOB_AVX2_KERNELS / SOFTDOB_AVX512_KERNELS off) is never selected
// (DenseIsaAvailable is false) and has a null table.
const DenseKernels kTables[3] = {
    SOFTDOB_DENSE_KERNEL_TABLE(kernels_generic),
#if SOFTDOB_HAVE_AVX2_KERNELS
    SOFTDOB_DENSE_KERNEL_TABLE(kernels_avx2),
#else
    DenseKernels{},
#endif
#if SOFTDOB_HAVE_AVX512_KERNELS
    SOFTDOB_DENSE_KERNEL_TABLE(kernels_avx512),
#else
    DenseKernels{},
#endif
};
#undef SOFTDOB_DENSE_KERNEL_TABLE

bool CpuHas(DenseIsa isa) {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  switch (isa) {
    case DenseIsa::kGeneric:
      return true;
    case DenseIsa::kAvx2:
      return SOFTDOB_HAVE_AVX2_KERNELS && avx2;
    case DenseIsa::kAvx512:
      // libgcc's check includes the OS's support of the ZMM state (XGETBV).
      return SOFTDOB_HAVE_AVX512_KERNELS && avx2 && __builtin_cpu_supports("avx512f") &&
             __builtin_cpu_supports("avx512dq");
  }
  return false;
#else
  return isa == DenseIsa::kGeneric;
#endif
}

// The selected DenseIsa: the best available one, unless SOFTDOB_DENSE_ISA names another
// available one (generic, avx2, avx512).
std::atomic<int>& SelectedIsa() {
  static std::atomic<int> isa([] {
    const char* env = std::getenv("SOFTDOB_DENSE_ISA");
    for (DenseIsa named : {DenseIsa::kGeneric, DenseIsa::kAvx2, DenseIsa::kAvx512}) {
      if (env != nullptr && DenseIsaName(named) == env && CpuHas(named)) return static_cast<int>(named);
    }
    for (DenseIsa best : {DenseIsa::kAvx512, DenseIsa::kAvx2}) {
      if (CpuHas(best)) return static_cast<int>(best);
    }
    return static_cast<int>(DenseIsa::kGeneric);
  }());
  return isa;
}

}  // namespace

bool DenseIsaAvailable(DenseIsa isa) { return CpuHas(isa); }

DenseIsa ActiveDenseIsa() { return static_cast<DenseIsa>(SelectedIsa().load(std::memory_order_relaxed)); }

const DenseKernels& ActiveDenseKernels() { return kTables[static_cast<int>(ActiveDenseIsa())]; }

bool SetDenseIsa(DenseIsa isa) {
  if (!DenseIsaAvailable(isa)) return false;
  SelectedIsa().store(static_cast<int>(isa), std::memory_order_relaxed);
  return true;
}

std::string DenseIsaName(DenseIsa isa) {
  switch (isa) {
    case DenseIsa::kAvx2: return "avx2";
    case DenseIsa::kAvx512: return "avx512";
    default: return "generic";
  }
}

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
  return ActiveDenseKernels().cholesky_lower(A.data(), A.rows(), A.outerStride(), threads);
}

void InvertFromCholeskyInPlace(Eigen::Ref<Eigen::MatrixXd> L, int threads, Eigen::VectorXd* work) {
  CHECK_EQ(L.rows(), L.cols());
  const DenseKernels& kernels = ActiveDenseKernels();
  double* scratch = nullptr;
  if (work != nullptr) {
    const Eigen::Index size = kernels.invert_from_cholesky_work_size(L.rows(), threads);
    if (work->size() < size) work->resize(size);
    scratch = work->data();
  }
  kernels.invert_from_cholesky_lower(L.data(), L.rows(), L.outerStride(), threads, scratch);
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
