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


# The generic fit job; it uses softdob::problems for CSV reading only.
if(TARGET softdob_problems)
  softdob_add_tool(softdob_learn tools/softdob_learn.cc softdob::learning softdob::problems
    nlohmann_json::nlohmann_json)
endif()
