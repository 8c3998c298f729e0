add_library(sasmc_scenarios src/paper_sim.cpp src/scenario_toml.cpp)
add_library(sasmc::scenarios ALIAS sasmc_scenarios)
target_include_directories(sasmc_scenarios PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(sasmc_scenarios PUBLIC sasmc::core PRIVATE sasmc::warnings)

# The scenario parser (src/scenario_toml.cpp) uses toml++ 3. By default it links Debian's shared
# libtomlplusplus; SASMC_TOML_HEADER_ONLY compiles toml++ into the parser instead (the fuzz build
# uses it so that the TOML parser itself is instrumented, tests/fuzz/). GLOBAL: other directories
# (analysis/) link tomlplusplus::tomlplusplus too.
find_package(tomlplusplus REQUIRED GLOBAL)
option(SASMC_TOML_HEADER_ONLY "Compile toml++ header-only into sasmc_scenarios" OFF)
if(SASMC_TOML_HEADER_ONLY)
  get_target_property(sasmc_toml_include tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(sasmc_scenarios SYSTEM PRIVATE ${sasmc_toml_include})
  target_compile_definitions(sasmc_scenarios PRIVATE TOML_HEADER_ONLY=1)
else()
  target_link_libraries(sasmc_scenarios PRIVATE tomlplusplus::tomlplusplus)
endif()
