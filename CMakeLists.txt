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
add_library(sasmc_warnings INTERFACE)
target_compile_options(sasmc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion -Werror
                       # GCC 12 false positives: odeint stepper copies of Eigen fixed-size states
                       # (-Wuninitialized, -Wmaybe-uninitialized, reported at Eigen's lines, so the
                       # SYSTEM include does not hide them) and std::string concatenation (-Wrestrict).
                       -Wno-uninitialized -Wno-maybe-uninitialized -Wno-restrict)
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

if(SASMC_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

add_subdirectory(core)
add_subdirectory(scenarios)
add_subdirectory(proofs_checks)
add_subdirectory(hw_replay)
add_subdirectory(analysis)

if(SASMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SASMC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
