# Google Benchmark suite of softdob::learning (BM_* names) and the scikit-learn comparison.
add_executable(learning_benchmark learning_benchmark.cc)
target_compile_options(learning_benchmark PRIVATE ${SOFTDOB_WARNINGS})
target_link_libraries(learning_benchmark PRIVATE softdob::learning benchmark::benchmark)
