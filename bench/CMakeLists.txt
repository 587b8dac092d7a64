# Google Benchmark programs (speed targets are measured here, never in unit tests).
add_executable(amcd_benchmarks simulate_benchmark.cpp batch_benchmark.cpp campbell_benchmark.cpp tune_benchmark.cpp)
target_link_libraries(amcd_benchmarks PRIVATE amcd_model amcd_linearize amcd_optimize benchmark::benchmark)
