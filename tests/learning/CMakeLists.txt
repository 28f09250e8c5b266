softdob_add_test(learning_test
  SOURCES
    kernels_test.cc
    marginal_likelihood_test.cc
    exact_gp_test.cc
    sparse_gp_test.cc
    multi_output_gp_test.cc
  DEPS softdob::learning)
