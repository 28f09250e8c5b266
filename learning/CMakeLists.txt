# softdob::learning: generic GP regression (no dependency on other softdob modules).
softdob_add_library(learning
  SOURCES
    cholesky.cc
    data_checks.cc
    exact_gp.cc
    gp_io.cc
    gp_fit.cc
    kernels.cc
    marginal_likelihood.cc
    mean_function.cc
    multi_output_gp.cc
    sparse_gp.cc
  DEPS Eigen3::Eigen Ceres::ceres glog::glog yaml-cpp Threads::Threads)

# The O(n^3) kernels (Cholesky, inverse from the factor) once more with AVX2 + FMA, in a
# translation unit with its own renamed copy of Eigen (see dense_kernels_avx2.cc), chosen
# at run time on CPUs with AVX2 and FMA; the rest of the build keeps the baseline ISA.
option(SOFTDOB_AVX2_KERNELS "learning/: AVX2+FMA dense kernels, dispatched at run time (x86-64)" ON)
set(_softdob_avx2 OFF)
if(SOFTDOB_AVX2_KERNELS AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-mavx2 -mfma" SOFTDOB_CXX_HAS_AVX2_FMA)
  if(SOFTDOB_CXX_HAS_AVX2_FMA)
    set(_softdob_avx2 ON)
  endif()
endif()
if(_softdob_avx2)
  target_sources(softdob_learning PRIVATE dense_kernels_avx2.cc)
  set_source_files_properties(dense_kernels_avx2.cc PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  target_compile_definitions(softdob_learning PRIVATE SOFTDOB_HAVE_AVX2_KERNELS=1)
else()
  target_compile_definitions(softdob_learning PRIVATE SOFTDOB_HAVE_AVX2_KERNELS=0)
endif()

# And with AVX-512 (F, DQ), chosen at run time before the AVX2 copy when the CPU has it.
option(SOFTDOB_AVX512_KERNELS "learning/: AVX-512 dense kernels, dispatched at run time (x86-64)" ON)
set(_softdob_avx512 OFF)
if(_softdob_avx2 AND SOFTDOB_AVX512_KERNELS)
  check_cxx_compiler_flag("-mavx512f -mavx512dq -mavx2 -mfma" SOFTDOB_CXX_HAS_AVX512)
  if(SOFTDOB_CXX_HAS_AVX512)
    set(_softdob_avx512 ON)
  endif()
endif()
if(_softdob_avx512)
  target_sources(softdob_learning PRIVATE dense_kernels_avx512.cc)
  # GCC 12 warns inside its own avx512fintrin.h (uninitialised __Y of the masked intrinsics
  # Eigen uses): not ours to fix.
  set_source_files_properties(dense_kernels_avx512.cc PROPERTIES COMPILE_OPTIONS
    "-mavx512f;-mavx512dq;-mavx2;-mfma;-Wno-maybe-uninitialized")
  target_compile_definitions(softdob_learning PRIVATE SOFTDOB_HAVE_AVX512_KERNELS=1)
else()
  target_compile_definitions(softdob_learning PRIVATE SOFTDOB_HAVE_AVX512_KERNELS=0)
endif()


# The generic fit job; it uses softdob::problems for CSV reading only.
if(TARGET softdob_problems)
  softdob_add_tool(softdob_learn tools/softdob_learn.cc softdob::learning softdob::problems
    nlohmann_json::nlohmann_json)
endif()
