add_library(sasmc_core
  src/errors.cpp
  src/presets.cpp
  src/closed_loop.cpp
  src/closed_loop_scara2.cpp
  src/closed_loop_scara2_continuous.cpp
  src/closed_loop_dfki.cpp)
add_library(sasmc::core ALIAS sasmc_core)
target_include_directories(sasmc_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(sasmc_core SYSTEM PUBLIC ${Boost_INCLUDE_DIRS})
target_link_libraries(sasmc_core PUBLIC Eigen3::Eigen PRIVATE sasmc::warnings)
target_compile_features(sasmc_core PUBLIC cxx_std_20)
