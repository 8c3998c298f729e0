# fuzz_scenario: libFuzzer + ASan + UBSan over parse_scenario (tests/fuzz/fuzz_scenario.cpp).
#
# Two ways in:
#  - its own tree (what .ci/fuzz does): cmake -S tests/fuzz -B build-fuzz -G Ninja
#      -DCMAKE_CXX_COMPILER=clang++. The project is added below with tests and benchmarks off,
#      every library is compiled with coverage instrumentation and the sanitizers, and toml++ is
#      compiled into the parser (SASMC_TOML_HEADER_ONLY) so that the TOML parser is fuzzed too.
#  - -DSASMC_FUZZ=ON in a clang build of the main tree (tests/scenario_tests.cmake): only the
#      harness is instrumented, so the fuzzer gets little coverage feedback; prefer the above.
cmake_minimum_required(VERSION 3.25)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(sasmc_fuzz LANGUAGES CXX)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
  endif()
  set(SASMC_FUZZ ON)
  set(SASMC_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(SASMC_BUILD_BENCH OFF CACHE BOOL "" FORCE)
  set(SASMC_SANITIZE OFF CACHE BOOL "" FORCE)
  set(SASMC_TOML_HEADER_ONLY ON CACHE BOOL "" FORCE)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "fuzz_scenario needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../.. sasmc EXCLUDE_FROM_ALL)
  # The warning set is tuned for g++ (-Werror with GCC-only -Wno-* flags): keep the warnings,
  # drop -Werror, so a clang-only diagnostic in the core does not stop the fuzzer.
  get_target_property(sasmc_fuzz_warnings sasmc_warnings INTERFACE_COMPILE_OPTIONS)
  list(REMOVE_ITEM sasmc_fuzz_warnings -Werror)
  list(APPEND sasmc_fuzz_warnings -Wno-unknown-warning-option)
  set_target_properties(sasmc_warnings PROPERTIES INTERFACE_COMPILE_OPTIONS "${sasmc_fuzz_warnings}")
elseif(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SASMC_FUZZ needs clang++ (libFuzzer); or run .ci/fuzz, which builds its own tree")
endif()

add_executable(fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(fuzz_scenario PRIVATE sasmc::scenarios sasmc::warnings)
target_compile_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)

# fuzz_log: the robot-log reader (tests/fuzz/fuzz_log.cpp), seeds in tests/fuzz/log_corpus/.
add_executable(fuzz_log fuzz_log.cpp)
target_link_libraries(fuzz_log PRIVATE sasmc::hw_replay sasmc::warnings)
target_compile_options(fuzz_log PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
target_link_options(fuzz_log PRIVATE -fsanitize=fuzzer,address,undefined)
