# Google Benchmark programs for the core kernels and the paper-sim closed loop (bench/RESULTS.md).
find_package(benchmark REQUIRED)

# The source path reaches only tests/source_dir.cpp (see tests/CMakeLists.txt).
set(_sasmc_source_dir_cpp "${PROJECT_SOURCE_DIR}/tests/source_dir.cpp")
set_source_files_properties("${_sasmc_source_dir_cpp}" PROPERTIES COMPILE_DEFINITIONS "SASMC_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
add_executable(sasmc_bench bench_core.cpp bench_summary.cpp "${_sasmc_source_dir_cpp}")
target_link_libraries(sasmc_bench PRIVATE sasmc::analysis sasmc::checks sasmc::replay benchmark::benchmark sasmc::warnings)

# The record: `cmake --build BUILD --target bench-record` runs the suite and `sasmc latency` for every
# preset and rewrites bench/RESULTS.md (machine, compiler and flags, date, figures, flop counts and
# distance to one flop per cycle); the part under "# History" is kept.
add_executable(sasmc_bench_record record.cpp)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
target_compile_definitions(sasmc_bench_record PRIVATE
  SASMC_CXX="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}, CMake ${CMAKE_VERSION}, ${CMAKE_GENERATOR}"
  SASMC_CXX_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}} -std=c++20 -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror ..."
  SASMC_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  SASMC_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(sasmc_bench_record PRIVATE nlohmann_json::nlohmann_json sasmc::warnings)
set(SASMC_BENCH_RECORD_ARGS "" CACHE STRING
    "Extra options of sasmc_bench_record for bench-record (e.g. --max-load 1.2 --wait 900 --repetitions 5 --reuse)")
separate_arguments(_record_args UNIX_COMMAND "${SASMC_BENCH_RECORD_ARGS}")
add_custom_target(bench-record
  COMMAND sasmc_bench_record --bench $<TARGET_FILE:sasmc_bench> --sasmc $<TARGET_FILE:sasmc>
          --results ${CMAKE_CURRENT_SOURCE_DIR}/RESULTS.md --work-dir ${CMAKE_CURRENT_BINARY_DIR} ${_record_args}
  DEPENDS sasmc_bench sasmc sasmc_bench_record
  USES_TERMINAL
  COMMENT "Running the benchmarks and sasmc latency; rewriting bench/RESULTS.md")
