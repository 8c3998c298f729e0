# The latency harness (include/sasmc/bench/latency_harness.hpp): clocks, calibration and the timed
# loop of one control step. Header-only; built with the project whether or not the benchmarks are,
# since `sasmc latency` (analysis/src/cli/latency_cmd.cpp) calls it.
add_library(sasmc_latency_harness INTERFACE)
add_library(sasmc::latency_harness ALIAS sasmc_latency_harness)
target_include_directories(sasmc_latency_harness INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sasmc_latency_harness INTERFACE sasmc::core)
