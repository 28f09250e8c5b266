# Google Benchmark suite of softdob::identification (BM_* names).
add_executable(identification_benchmark identification_benchmark.cc)
target_compile_options(identification_benchmark PRIVATE ${SOFTDOB_WARNINGS})
target_link_libraries(identification_benchmark PRIVATE softdob::identification benchmark::benchmark)
target_compile_definitions(identification_benchmark PRIVATE SOFTDOB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Standard-error calibration on an arm's MuJoCo twin (seeded repeats of its training log).
add_executable(ident_se_calibration se_calibration.cc)
target_compile_options(ident_se_calibration PRIVATE ${SOFTDOB_WARNINGS})
target_link_libraries(ident_se_calibration PRIVATE softdob::identification gflags glog::glog)
