add_library(sasmc_core
  src/errors.cpp
  src/atomic_file.cpp
  src/names.cpp
  src/presets.cpp
  src/closed_loop.cpp
  src/closed_loop_scara2.cpp
  src/closed_loop_scara2_continuous.cpp
  src/closed_loop_dfki.cpp
  src/lanes/lanes.cpp
  src/lanes/lanes_w16.cpp
  src/lanes/lanes_w8.cpp
  src/lanes/lanes_w4.cpp
  src/lanes/lanes_w1.cpp
  src/lanes/lanes_w1_nofma.cpp
  src/lanes/lanes_w1_recorded.cpp
  src/lanes/lanes_w1_nofma_recorded.cpp)
add_library(sasmc::core ALIAS sasmc_core)
if(SASMC_MUTATION)
  target_sources(sasmc_core PRIVATE src/mutation.cpp)
endif()
target_include_directories(sasmc_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(sasmc_core PUBLIC Eigen3::Eigen Boost::headers PRIVATE $<BUILD_INTERFACE:sasmc::warnings>)
set_target_properties(sasmc_core PROPERTIES EXPORT_NAME core)
target_compile_features(sasmc_core PUBLIC cxx_std_20)

# SIMD lanes: SLEEF for sin, cos, exp (Debian libsleef-dev, pkg-config). The
# kernels are compiled once per width for its ISA, chosen at run time (lanes.cpp); no operation is
# contracted into an FMA, so every width gives the same bits (src/lanes/lane_types.hpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(SLEEF REQUIRED IMPORTED_TARGET sleef)
target_link_libraries(sasmc_core PRIVATE PkgConfig::SLEEF)
set_source_files_properties(src/lanes/lanes_w16.cpp src/lanes/lanes_w8.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mfma;-ffp-contract=off")
set_source_files_properties(src/lanes/lanes_w4.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=off")
set_source_files_properties(src/lanes/lanes_w1.cpp src/lanes/lanes_w1_nofma.cpp src/lanes/lanes_w1_recorded.cpp
                            src/lanes/lanes_w1_nofma_recorded.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
