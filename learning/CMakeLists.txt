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

# Opt-in: compile this library's kernels for the build machine's vector units (AVX2/FMA/
# AVX-512: about 1.5-2x on the factorisations). Off by default because Eigen templates are
# then instantiated with different instruction sets in different libraries (an ODR
# violation that is harmless only on a CPU that has the instructions). Eigen's heap
# alignment is pinned to 16 bytes, the default of every other target, so that matrices
# allocated here and freed elsewhere (or the reverse) use the same allocator layout.
option(SOFTDOB_LEARNING_NATIVE "Build softdob_learning with -march=native" OFF)
if(SOFTDOB_LEARNING_NATIVE)
  target_compile_options(softdob_learning PRIVATE -march=native)
  target_compile_definitions(softdob_learning PRIVATE EIGEN_MAX_ALIGN_BYTES=16
                                                      EIGEN_MAX_STATIC_ALIGN_BYTES=16)
endif()

# The generic fit job; it uses softdob::problems for CSV reading only.
if(TARGET softdob_problems)
  softdob_add_tool(softdob_learn tools/softdob_learn.cc softdob::learning softdob::problems
    nlohmann_json::nlohmann_json)
endif()
