# Google Benchmark suite of softdob::estimation (BM_* names), and softdob_reproduce.
add_executable(estimation_benchmark observer_benchmark.cc)
target_compile_options(estimation_benchmark PRIVATE ${SOFTDOB_WARNINGS})
target_link_libraries(estimation_benchmark PRIVATE softdob::estimation benchmark::benchmark)

add_subdirectory(../reproduce reproduce)
