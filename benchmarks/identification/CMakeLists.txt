# Google Benchmark suite of softdob::identification (BM_* names).
add_executable(identification_benchmark identification_benchmark.cc)
target_compile_options(identification_benchmark PRIVATE ${SOFTDOB_WARNINGS})
target_link_libraries(identification_benchmark PRIVATE softdob::identification benchmark::benchmark)
