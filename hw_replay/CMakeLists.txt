# Hardware log replay (issue 6): the strict streaming CSV log reader and its writer; the replay
# modes build on them. The DFKI arm's parameter files are read by scenarios/ (a scenario's robot).
add_library(sasmc_hw_replay src/log_csv.cpp src/column_map_toml.cpp)
add_library(sasmc::hw_replay ALIAS sasmc_hw_replay)
add_library(sasmc::replay ALIAS sasmc_hw_replay)  # its installed name (sasmcConfig.cmake)
set_target_properties(sasmc_hw_replay PROPERTIES EXPORT_NAME replay)
target_include_directories(sasmc_hw_replay PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(sasmc_hw_replay PUBLIC sasmc::scenarios PRIVATE $<BUILD_INTERFACE:sasmc::warnings>)
# The column-map files (src/column_map_toml.cpp) use toml++ like the scenario parser (scenarios/CMakeLists.txt).
target_link_libraries(sasmc_hw_replay PRIVATE sasmc::toml)
