# The scenario parser's tests: included from tests/CMakeLists.txt (which has already found GTest
# and rapidcheck and included GoogleTest). The bad-input corpus (scenarios_bad/), the scenario
# files (../scenarios/*.toml) and the fuzz seeds are read from the source tree.
add_executable(sasmc_scenario_tests test_scenario_parser.cpp source_dir.cpp)
target_link_libraries(sasmc_scenario_tests PRIVATE sasmc::scenarios rapidcheck rapidcheck_gtest
                      GTest::gtest GTest::gtest_main sasmc::warnings)
gtest_discover_tests(sasmc_scenario_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The libFuzzer targets (tests/fuzz/): in a clang tree with -DSASMC_FUZZ=ON (top-level CMakeLists.txt).
if(SASMC_FUZZ)
  add_subdirectory(fuzz)
endif()
