add_library(sasmc_scenarios src/paper_sim.cpp src/dfki_params.cpp src/scenario_toml.cpp src/scenario_controllers.cpp src/key_path.cpp src/toml_text.cpp src/toml_read.cpp src/toml_write.cpp)
add_library(sasmc::scenarios ALIAS sasmc_scenarios)
set_target_properties(sasmc_scenarios PROPERTIES EXPORT_NAME scenarios)
target_include_directories(sasmc_scenarios PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# yaml-cpp: the DFKI arm's parameter file (robot.parameters of a scenario, dfki_params.hpp).
find_package(yaml-cpp REQUIRED)
target_link_libraries(sasmc_scenarios PUBLIC sasmc::core PRIVATE yaml-cpp $<BUILD_INTERFACE:sasmc::warnings>)

# The TOML files (scenarios, sweeps, column maps, falsify's output) are read with toml++ 3, through
# sasmc::toml: by default Debian's shared libtomlplusplus; SASMC_TOML_HEADER_ONLY compiles toml++
# into every library that uses it instead (CI's instrumented build, .ci/san-configure, so that the
# fuzzers instrument the TOML parser itself). One choice for all, so no two translation units
# see toml++ configured differently.
find_package(tomlplusplus REQUIRED GLOBAL)
option(SASMC_TOML_HEADER_ONLY "Compile toml++ header-only into the libraries that use it" OFF)
add_library(sasmc_toml INTERFACE)
add_library(sasmc::toml ALIAS sasmc_toml)
set_target_properties(sasmc_toml PROPERTIES EXPORT_NAME toml)  # exported: the libraries link toml++ through it
if(SASMC_TOML_HEADER_ONLY)
  get_target_property(sasmc_toml_include tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(sasmc_toml SYSTEM INTERFACE ${sasmc_toml_include})
  target_compile_definitions(sasmc_toml INTERFACE TOML_HEADER_ONLY=1)
else()
  target_link_libraries(sasmc_toml INTERFACE tomlplusplus::tomlplusplus)
endif()
target_link_libraries(sasmc_scenarios PRIVATE sasmc::toml)
