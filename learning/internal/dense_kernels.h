#ifndef SOFTDOB_LEARNING_INTERNAL_DENSE_KERNELS_H_
#define SOFTDOB_LEARNING_INTERNAL_DENSE_KERNELS_H_

// Internal to softdob::learning (installed with the other headers, but not API): the O(n^3) dense kernels behind
// CholeskyInPlace and InvertFromCholeskyInPlace (cholesky.h) and the O(n^2 p) loops, compiled
// up to three times from dense_kernels.inc:
//   kernels_generic  in cholesky.cc, with the build's flags (SSE2 on x86-64 by default);
//   kernels_avx2     in dense_kernels_avx2.cc, with -mavx2 -mfma, and Eigen renamed to a
//                    private namespace in that translation unit (see there why), called
//                    only when the CPU reports AVX2 and FMA;
//   kernels_avx512   in dense_kernels_avx512.cc, likewise with -mavx512f -mavx512dq (Eigen's
//                    8-double packets and its AVX-512 GEMM micro-kernel), called only when
//                    the CPU (and the OS) report AVX-512 F and DQ.
// Callers go through ActiveDenseKernels() (below), the table of the selected DenseIsa.
// This header must not include Eigen: dense_kernels_avx2.cc includes it before its own,
// renamed, Eigen. Column-major storage, a(i, j) = a[i + j * lda].
#include <cstddef>

namespace softdob::learning {

#define SOFTDOB_DECLARE_DENSE_KERNELS                                                          \
  /* Lower Cholesky in place (lower triangle read and written); false when not PD. */         \
  bool CholeskyLower(double* a, std::ptrdiff_t n, std::ptrdiff_t lda, int threads);           \
  /* Lower triangle of L (the factor of A) <- lower triangle of A^-1 = L^-T L^-1. work:    */ \
  /* InvertFromCholeskyWorkSize(n, threads) doubles of scratch (any alignment), or null to  */ \
  /* allocate them here (a caller repeating the call keeps them, so that no fresh pages    */ \
  /* are touched every time: n^2 / 4 and more, page faults are expensive on some VMs).     */ \
  std::ptrdiff_t InvertFromCholeskyWorkSize(std::ptrdiff_t n, int threads);                   \
  void InvertFromCholeskyLower(double* a, std::ptrdiff_t n, std::ptrdiff_t lda, int threads,  \
                               double* work);                                                  \
  /* Lower triangle and diagonal of the Gram matrix K(i, j) = sf2 g(r_ij), r_ij^2 =        */ \
  /* sum_d il2[d] (x(i, d) - x(j, d))^2, x: n x p (column-major, leading dimension ldx);   */ \
  /* g as in kernels.h, kernel 0 = squared exponential, 1 = Matern 5/2.                     */ \
  void GramLower(int kernel, const double* x, std::ptrdiff_t n, std::ptrdiff_t ldx, int p,    \
                 const double* il2, double sf2, double* k, std::ptrdiff_t ldk);                \
  /* The strict-lower-triangle part of the log marginal likelihood gradient                */ \
  /* (marginal_likelihood.cc): with w_ij = alpha_i alpha_j - kinv(i, j), i > j,            */ \
  /*   *g_sf2 += sf2 sum w_ij g(r_ij),                                                      */ \
  /*   g_l[d] += sf2 sum w_ij G(r_ij) il2[d] (x(i, d) - x(j, d))^2   (G as in kernels.h),    */ \
  /* the pair (i, j), (j, i) cancelling the trace's 1/2. kinv: lower triangle read.         */ \
  void AccumulateLmlGradient(int kernel, const double* x, std::ptrdiff_t n, std::ptrdiff_t ldx,  \
                             int p, const double* il2, double sf2, const double* kinv,         \
                             std::ptrdiff_t ldk, const double* alpha, double* g_sf2, double* g_l); \
  /* k^T C k from the lower triangle and diagonal of the symmetric C (m x m): each stored   */ \
  /* element read once (m^2 / 2 multiply-adds, half of a symmetric matrix-vector product).  */ \
  double SymmetricQuadraticForm(const double* c, std::ptrdiff_t m, std::ptrdiff_t ldc,            \
                                const double* k);

namespace kernels_generic {
SOFTDOB_DECLARE_DENSE_KERNELS
}  // namespace kernels_generic

namespace kernels_avx2 {
SOFTDOB_DECLARE_DENSE_KERNELS
}  // namespace kernels_avx2

namespace kernels_avx512 {
SOFTDOB_DECLARE_DENSE_KERNELS
}  // namespace kernels_avx512

#undef SOFTDOB_DECLARE_DENSE_KERNELS

// The kernels above of one instruction set.
struct DenseKernels {
  bool (*cholesky_lower)(double* a, std::ptrdiff_t n, std::ptrdiff_t lda, int threads);
  std::ptrdiff_t (*invert_from_cholesky_work_size)(std::ptrdiff_t n, int threads);
  void (*invert_from_cholesky_lower)(double* a, std::ptrdiff_t n, std::ptrdiff_t lda, int threads,
                                     double* work);
  void (*gram_lower)(int kernel, const double* x, std::ptrdiff_t n, std::ptrdiff_t ldx, int p,
                     const double* il2, double sf2, double* k, std::ptrdiff_t ldk);
  void (*accumulate_lml_gradient)(int kernel, const double* x, std::ptrdiff_t n, std::ptrdiff_t ldx,
                                  int p, const double* il2, double sf2, const double* kinv,
                                  std::ptrdiff_t ldk, const double* alpha, double* g_sf2,
                                  double* g_l);
  double (*symmetric_quadratic_form)(const double* c, std::ptrdiff_t m, std::ptrdiff_t ldc,
                                     const double* k);
};

// The table of the selected instruction set (ActiveDenseIsa(), cholesky.h); defined in
// cholesky.cc.
const DenseKernels& ActiveDenseKernels();

}  // namespace softdob::learning

#endif  // SOFTDOB_LEARNING_INTERNAL_DENSE_KERNELS_H_
