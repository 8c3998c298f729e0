cmake_minimum_required(VERSION 3.25)
project(sasmc VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Monte Carlo robustness analysis and verification of Yao & Tomizuka (1996) controllers")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SASMC_BUILD_TESTS "Build the test suite" ON)
option(SASMC_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(SASMC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SASMC_TSAN "Build with ThreadSanitizer" OFF)
option(SASMC_EIGEN_NO_MALLOC "Define EIGEN_RUNTIME_NO_MALLOC in test builds" ON)
# The mutation build (tests/mutation/README.md): every seeded fault of
# core/include/sasmc/core/mutation.hpp compiled in, one chosen at run time by SASMC_MUTANT. Its own
# build folder; it cannot be installed.
option(SASMC_MUTATION "Compile the seeded faults of mutation testing in (never for use)" OFF)
if(SASMC_MUTATION)
  add_compile_definitions(SASMC_MUTATION=1)
  install(CODE "message(FATAL_ERROR \"sasmc: a mutation build (-DSASMC_MUTATION=ON) carries seeded faults and cannot be installed; configure a build folder without it\")")
endif()

# The Python module (analysis/python/): on when pybind11 is found, against /usr/bin/python3.
# Its libraries are linked into a shared object, so everything is position-independent then.
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
option(SASMC_PYTHON "Build the Python module sasmc (pybind11)" ${pybind11_FOUND})
if(SASMC_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "SASMC_PYTHON=ON needs pybind11 (Debian: pybind11-dev python3-dev)")
  endif()
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Warnings for our own code only; third-party headers are SYSTEM (see DESIGN.md toolchain notes).
# No exceptions here: a GCC false positive reported from an inlined system header is silenced with
# #pragma GCC diagnostic around the one function it lands in, with the reason (grep -r "GCC 12").
add_library(sasmc_warnings INTERFACE)
target_compile_options(sasmc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion -Werror)
add_library(sasmc::warnings ALIAS sasmc_warnings)

# Sanitizer builds are RelWithDebInfo: GCC's variable tracking on the large monitor template costs
# minutes per translation unit and adds nothing to the sanitizers' reports (file and line stay).
if(SASMC_SANITIZE OR SASMC_TSAN)
  add_compile_options($<$<CXX_COMPILER_ID:GNU>:-fno-var-tracking-assignments>)
endif()
if(SASMC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# SASMC_FUZZ (clang only): every library is compiled with libFuzzer's coverage instrumentation
# (-fsanitize=fuzzer-no-link) and the fuzz targets of tests/fuzz/ are built, linked with
# -fsanitize=fuzzer. With SASMC_SANITIZE this is CI's one instrumented build (.ci/run step 2): the
# unit tests and the fuzzers share its libraries, compiled once.
option(SASMC_FUZZ "Instrument for libFuzzer and build the fuzz targets (clang++ only)" OFF)
if(SASMC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SASMC_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(SASMC_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# The warning set is tuned for g++, whose Release build (.ci/test) is the -Werror gate; under
# clang the warnings stay on without -Werror, so a clang-only diagnostic does not stop the
# sanitizer build.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  get_target_property(sasmc_clang_warnings sasmc_warnings INTERFACE_COMPILE_OPTIONS)
  list(REMOVE_ITEM sasmc_clang_warnings -Werror)
  list(APPEND sasmc_clang_warnings -Wno-unknown-warning-option)
  set_target_properties(sasmc_warnings PROPERTIES INTERFACE_COMPILE_OPTIONS "${sasmc_clang_warnings}")
endif()

add_subdirectory(core)
add_subdirectory(scenarios)
add_subdirectory(proofs_checks)
add_subdirectory(hw_replay)
add_subdirectory(bench/latency)  # the latency harness `sasmc latency` calls
add_subdirectory(analysis)

include(cmake/install.cmake)  # cmake --install: bin/sasmc, the libraries, headers, sasmcConfig.cmake

if(SASMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SASMC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
