# Google Benchmark suite of softdob::estimation (BM_* names), and softdob_reproduce.
# localisation_benchmark.cc: InferContact against ContactLocaliser::Localise (data/models).
add_executable(estimation_benchmark observer_benchmark.cc localisation_benchmark.cc)
target_compile_options(estimation_benchmark PRIVATE ${SOFTDOB_WARNINGS})
target_compile_definitions(estimation_benchmark PRIVATE SOFTDOB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(estimation_benchmark PRIVATE softdob::estimation benchmark::benchmark)

add_subdirectory(../reproduce reproduce)
