find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
find_package(SQLite3 REQUIRED)
include(GoogleTest)

add_executable(sasmc_tests
  test_scara.cpp
  test_compensator.cpp
  test_robust_term.cpp
  test_adaptation.cpp
  test_metrics.cpp
  test_controller.cpp
  test_closed_loop.cpp
  test_reproduce.cpp
  test_effects.cpp
  test_scenario_runs.cpp
  test_sweep.cpp
  test_stats.cpp
  test_store.cpp
  test_checks.cpp
  test_properties_theorems.cpp)
target_link_libraries(sasmc_tests PRIVATE sasmc::analysis nlohmann_json::nlohmann_json SQLite::SQLite3 rapidcheck rapidcheck_gtest
                      GTest::gtest GTest::gtest_main sasmc::warnings)
target_compile_definitions(sasmc_tests PRIVATE SASMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(sasmc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# A binary of its own: it replaces the global operator new to count allocations.
add_executable(sasmc_no_alloc_tests test_no_alloc.cpp)
target_link_libraries(sasmc_no_alloc_tests PRIVATE sasmc::scenarios GTest::gtest GTest::gtest_main sasmc::warnings)
if(SASMC_EIGEN_NO_MALLOC)
  target_compile_definitions(sasmc_no_alloc_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
endif()
gtest_discover_tests(sasmc_no_alloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

include(scenario_tests.cmake)

# The command line: exit codes and messages (0 ok, 1 a claim or check failed, 2 usage or input error).
function(sasmc_cli_test name expect_rc regex)
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} -DEXPECT_RC=${expect_rc} -DREGEX=${regex}
                   -DCMD=$<TARGET_FILE:sasmc> -DARGS=${ARGN} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_check.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS cli)
endfunction()
sasmc_cli_test(help 0 "reproduce" "--help")
sasmc_cli_test(version 0 "sasmc ${PROJECT_VERSION}" "--version")
sasmc_cli_test(no_subcommand 2 "subcommand" "")
sasmc_cli_test(unknown_case 2 "paper-sim" "reproduce|paper-simulation")
sasmc_cli_test(bad_dt 2 "dt = -0.001: expected a finite number > 0" "reproduce|paper-sim|--dt|-0.001")
sasmc_cli_test(bad_delay 2 "delay = -1" "reproduce|paper-sim|--delay|-1")
sasmc_cli_test(bad_stepper 2 "--stepper = \"euler\": expected one of rk4" "reproduce|paper-sim|--stepper|euler")
sasmc_cli_test(bad_hf 2 "h_f = -1: expected a finite number >= 0" "reproduce|paper-sim|--hf|-1")
sasmc_cli_test(bad_mp_hat0 2 "beta_hat_E\\(0\\)\\[0\\] = 7" "reproduce|paper-sim|--mp-hat0|7")
sasmc_cli_test(bad_json_path 2 "--json = \"/nonexistent/dir/x.json\"" "reproduce|paper-sim|--json|/nonexistent/dir/x.json")
# The paper's conventions: claims 2-4 pass, claim 1 fails for SASMC I (a finding, see the issue note):
# the command says so and exits 1.
sasmc_cli_test(paper_sim_claims 1 "FAIL  claim 1.*PASS  claim 2.*PASS  claim 3.*PASS  claim 4" "reproduce|paper-sim")
# Continuous time (the theorems' setting): every claim but 4 (chattering needs the sample delay).
sasmc_cli_test(paper_sim_continuous 1 "PASS  claim 1.*PASS  claim 2.*FAIL  claim 4"
               "reproduce|paper-sim|--mode|continuous|--stepper|dopri5|--abs-tol|1e-9|--rel-tol|1e-9")
# Scenario files.
sasmc_cli_test(run_paper_sim 0 "SASMC I +ok +2.631e-04" "run|${PROJECT_SOURCE_DIR}/scenarios/paper-sim.toml")
sasmc_cli_test(run_missing_file 2 "nonexistent.toml" "run|nonexistent.toml")
sasmc_cli_test(run_bad_scenario 2 "bad_delay.toml:[0-9]+: actuator.delay = -1" "run|${CMAKE_CURRENT_SOURCE_DIR}/scenarios_bad/bad_delay.toml")
sasmc_cli_test(paper_experiment 0 "PASS  claim 5" "reproduce|paper-experiment")
sasmc_cli_test(paper_experiment_rejects_sim_options 2 "paper-experiment" "reproduce|paper-experiment|--dt|0.002")

# Sweeps: resume after kill -9 gives exactly the uninterrupted rows.
add_test(NAME sweep.resume_after_kill
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_resume.sh $<TARGET_FILE:sasmc> ${CMAKE_CURRENT_SOURCE_DIR}/sweeps/resume.toml)
set_tests_properties(sweep.resume_after_kill PROPERTIES LABELS cli TIMEOUT 300)
sasmc_cli_test(sweep_bad_file 2 "unknown_key.toml:6: sweep.sampels" "sweep|${CMAKE_CURRENT_SOURCE_DIR}/sweeps_bad/unknown_key.toml|--db|/tmp/sasmc_never.db")
add_test(NAME sweep.cli_summary_compare
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_cli.sh $<TARGET_FILE:sasmc> ${CMAKE_CURRENT_SOURCE_DIR}/sweeps)
set_tests_properties(sweep.cli_summary_compare PROPERTIES LABELS cli TIMEOUT 300)
