# softdob_reproduce: the paper's claims, one registered group per .cc (claims.h), each
# claim checked against its pass band in bands.yaml (issue 16).
# Later issues add their claims_*.cc files here.
add_executable(softdob_reproduce
  reproduce_main.cc
  claims.cc
  claims_observers.cc
  claims_tuning.cc
  claims_twin.cc
  claims_detect.cc   # issue 8: detection, covariance (NEES), localisation
  claims_heldout.cc   # issue 16: the MuJoCo twins through the held-out protocol
  claims_ident.cc)    # issue 21: standard-error calibration, full-dynamics cost
target_compile_options(softdob_reproduce PRIVATE ${SOFTDOB_WARNINGS})
# --bands defaults to this source tree's bands.yaml.
target_compile_definitions(softdob_reproduce PRIVATE SOFTDOB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(softdob_reproduce PRIVATE softdob::estimation gflags glog::glog
                      nlohmann_json::nlohmann_json yaml-cpp Threads::Threads)
# Issue 7: tune.* claims (NLopt through softdob::estimation_tuning).
target_link_libraries(softdob_reproduce PRIVATE softdob::estimation_tuning)
# Issue 6: ident.* and twin.*_identified claims (softdob::identification).
target_link_libraries(softdob_reproduce PRIVATE softdob::identification)
# Issue 16: heldout.* runs the CLI jobs themselves and scores what they write.
add_dependencies(softdob_reproduce softdob_estimate softdob_learn_psi)
target_compile_definitions(softdob_reproduce PRIVATE
  SOFTDOB_ESTIMATE_BIN="$<TARGET_FILE:softdob_estimate>"
  SOFTDOB_LEARN_PSI_BIN="$<TARGET_FILE:softdob_learn_psi>")

# Issue 16: the program enforces the bands. A cheap group (observers, --quick: ~1 s per
# run) with the real band file (exit 0), an impossible band (exit 1, the id on stderr),
# a missing band (exit 1) and malformed band files (exit 2).
if(BUILD_TESTING)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME softdob_reproduce_bands_test
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bands_test.py
                     $<TARGET_FILE:softdob_reproduce> ${CMAKE_CURRENT_SOURCE_DIR}/bands.yaml
                     observers ${CMAKE_CURRENT_BINARY_DIR}/bands_test)
    set_tests_properties(softdob_reproduce_bands_test PROPERTIES TIMEOUT 300)
    # README.md's benchmark tables equal docs/benchmarks.md's (scripts/benchmark_tables.py
    # check: compares the two files, runs no benchmark).
    add_test(NAME readme_benchmark_tables_check
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/benchmark_tables.py check)
    # scripts/results_table.py check: README's results table against a full run's
    # results.json cell for cell, and the quick run's ids and bands (synthetic runs; no
    # softdob_reproduce run).
    add_test(NAME results_table_check_test
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/results_table_test.py
                     ${PROJECT_SOURCE_DIR}/scripts/results_table.py
                     ${CMAKE_CURRENT_BINARY_DIR}/results_table_test)
    # scripts/demo_summary.py's tiling block (contact-free time inside events, event
    # against contact durations, samples above ON) on synthetic runs with known fractions.
    add_test(NAME demo_summary_tiling_test
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/demo_summary_test.py
                     ${CMAKE_CURRENT_BINARY_DIR}/demo_summary_test)
  endif()
endif()
