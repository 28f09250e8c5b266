softdob_add_test(learning_test
  SOURCES
    kernels_test.cc
    marginal_likelihood_test.cc
    exact_gp_test.cc
    sparse_gp_test.cc
    multi_output_gp_test.cc
  DEPS softdob::learning)

# End-to-end checks of the command-line job (exit codes, files, determinism).
if(TARGET softdob_learn)
  add_test(NAME softdob_learn_cli
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/softdob_learn_cli_test.sh $<TARGET_FILE:softdob_learn>)
endif()
