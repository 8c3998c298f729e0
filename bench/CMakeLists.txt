# Google Benchmark programs for the core kernels and the paper-sim closed loop (bench/RESULTS.md).
find_package(benchmark REQUIRED)

add_executable(sasmc_bench bench_core.cpp)
target_link_libraries(sasmc_bench PRIVATE sasmc::analysis sasmc::proofs_checks sasmc::hw_replay benchmark::benchmark sasmc::warnings)
target_compile_definitions(sasmc_bench PRIVATE SASMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
