// The dense kernels of dense_kernels.inc compiled with -mavx512f -mavx512dq -mavx2 -mfma
// (learning/CMakeLists.txt), called by cholesky.cc only when the CPU and the OS report
// AVX-512 F and DQ. Eigen then uses 8-double packets and its AVX-512 GEMM micro-kernel
// (on the 2-core AMD EPYC VM of issue 4: a 2000 x 2000 product at ~55 GF/s against ~40
// with AVX2). Eigen is renamed to a private namespace for the reasons given in
// dense_kernels_avx2.cc (with AVX-512 its default alignment, hence its heap allocator, is
// 64 bytes).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <thread>
#include <vector>

#include "learning/internal/dense_kernels.h"

#undef EIGEN_MALLOC_ALREADY_ALIGNED
#undef EIGEN_MAX_ALIGN_BYTES
#undef EIGEN_MAX_STATIC_ALIGN_BYTES
#define Eigen softdob_learning_eigen_avx512
#include <Eigen/Cholesky>
#include <Eigen/Core>

#if !defined(EIGEN_VECTORIZE_AVX512) || !defined(EIGEN_VECTORIZE_AVX512DQ) || !defined(EIGEN_VECTORIZE_FMA)
#error "dense_kernels_avx512.cc must be compiled with -mavx512f -mavx512dq -mfma"
#endif

#define SOFTDOB_DENSE_KERNELS_NAMESPACE kernels_avx512
#include "learning/internal/dense_kernels.inc"
