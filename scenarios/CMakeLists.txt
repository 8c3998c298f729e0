add_library(sasmc_scenarios src/paper_sim.cpp)
add_library(sasmc::scenarios ALIAS sasmc_scenarios)
target_include_directories(sasmc_scenarios PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(sasmc_scenarios PUBLIC sasmc::core PRIVATE sasmc::warnings)
