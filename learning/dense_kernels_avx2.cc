// The dense kernels of dense_kernels.inc compiled with -mavx2 -mfma (learning/CMakeLists.txt),
// called by cholesky.cc only when the CPU reports AVX2 and FMA. dense_kernels_avx512.cc is
// the same with -mavx512f -mavx512dq (and its own renamed Eigen).
//
// Why Eigen is renamed here. Eigen compiled for AVX picks its packets (4 doubles) and its
// heap allocator at preprocessing time: with AVX the default alignment is 32 (64 with
// AVX-512) bytes, which glibc's malloc does not guarantee, so Eigen switches from plain
// malloc to its "handmade" allocator (a header in front of each block). Mixing that with
// the rest of the build (SSE2, plain malloc) or with Debian's libceres (likewise) in one
// binary breaks: Eigen's inline templates exist once per binary (ODR), so a block can be
// allocated by one allocator and freed by the other (the double free of issue 4), and
// forcing plain malloc (EIGEN_MALLOC_ALREADY_ALIGNED=1) makes Eigen's packed GEMM buffers
// 16- instead of 32-byte aligned (a crash in gemm_pack_lhs, vmovapd on a misaligned
// address). Here Eigen lives in its own namespace, so every template instantiated below is
// a different symbol from the build's Eigen and nothing is shared: no Eigen object crosses
// the interface (plain pointers, dense_kernels.h) and this file's allocations are freed
// by this file's code. The configuration macros the build may set for its own Eigen are
// dropped for the same reason.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <thread>
#include <vector>

#include "learning/internal/dense_kernels.h"

#undef EIGEN_MALLOC_ALREADY_ALIGNED
#undef EIGEN_MAX_ALIGN_BYTES
#undef EIGEN_MAX_STATIC_ALIGN_BYTES
#define Eigen softdob_learning_eigen_avx2
#include <Eigen/Cholesky>
#include <Eigen/Core>

#if !defined(EIGEN_VECTORIZE_AVX2) || !defined(EIGEN_VECTORIZE_FMA)
#error "dense_kernels_avx2.cc must be compiled with -mavx2 -mfma"
#endif

#define SOFTDOB_DENSE_KERNELS_NAMESPACE kernels_avx2
#include "learning/internal/dense_kernels.inc"
