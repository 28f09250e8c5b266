add_executable(problems_benchmark dynamics_benchmark.cc mocap_benchmark.cc)
target_compile_options(problems_benchmark PRIVATE ${SOFTDOB_WARNINGS})
target_link_libraries(problems_benchmark PRIVATE softdob::problems benchmark::benchmark)
