find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
find_package(SQLite3 REQUIRED)
include(GoogleTest)

# Only source_dir.cpp sees the absolute source path (source_dir.hpp), so that no other test file's
# compile command depends on where the clone is: ccache hits in a clone at another path.
set_source_files_properties(source_dir.cpp PROPERTIES COMPILE_DEFINITIONS "SASMC_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")

add_executable(sasmc_tests
  source_dir.cpp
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
  test_shard.cpp
  test_stats.cpp
  test_order_stats.cpp
  test_store.cpp
  test_checks.cpp
  test_properties_theorems.cpp
  test_dfki_arm.cpp
  test_log_csv.cpp
  test_bags.cpp
  test_replay.cpp
  test_replay_model.cpp
  test_reference_table.cpp
  test_lanes.cpp
  test_untrusted_outputs.cpp
  test_lanes_record.cpp
  test_report_figures.cpp)
target_link_libraries(sasmc_tests PRIVATE sasmc::analysis sasmc::replay nlohmann_json::nlohmann_json SQLite::SQLite3 rapidcheck rapidcheck_gtest
                      GTest::gtest GTest::gtest_main sasmc::warnings)
gtest_discover_tests(sasmc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The sweep engine's tests alone: the ThreadSanitizer step of .ci/run builds only this binary
# (the whole sasmc_tests under TSan took most of CI's time), not registered with ctest.
add_executable(sasmc_sweep_tests test_sweep.cpp source_dir.cpp)
target_link_libraries(sasmc_sweep_tests PRIVATE sasmc::analysis SQLite::SQLite3 GTest::gtest GTest::gtest_main sasmc::warnings)

# The mutation harness's test binary (tests/mutation/README.md): the property suite and the lane
# kernel's identity tests, in the mutation build only; not registered with ctest.
if(SASMC_MUTATION)
  add_executable(sasmc_mutation_tests test_properties_theorems.cpp test_lanes.cpp source_dir.cpp)
  target_link_libraries(sasmc_mutation_tests PRIVATE sasmc::analysis rapidcheck rapidcheck_gtest
                        GTest::gtest GTest::gtest_main sasmc::warnings)
endif()

# A binary of its own: it replaces the global operator new to count allocations.
add_executable(sasmc_no_alloc_tests test_no_alloc.cpp)
target_link_libraries(sasmc_no_alloc_tests PRIVATE sasmc::scenarios GTest::gtest GTest::gtest_main sasmc::warnings)
if(SASMC_EIGEN_NO_MALLOC)
  target_compile_definitions(sasmc_no_alloc_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
endif()
# ReleaseChecks: in a Release build the input checks must hold with NDEBUG defined.
target_compile_definitions(sasmc_no_alloc_tests PRIVATE $<$<CONFIG:Release>:SASMC_RELEASE_BUILD>)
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
# The title names the whole paper; a command without its arguments says which are missing, in words.
sasmc_cli_test(help_title_whole 0 "Manipulators With Guaranteed Transient Performance" "help")
sasmc_cli_test(sweep_without_file 2 "sweep needs more arguments: +missing SWEEP: Sweep file \\(TOML\\).* +missing --db DB: .*usage: sasmc sweep SWEEP --db DB" "sweep")
sasmc_cli_test(sweep_without_db 2 "sweep needs more arguments: +missing --db DB: Results store" "sweep|x.toml")
sasmc_cli_test(unknown_case 2 "paper-sim" "reproduce|paper-simulation")
sasmc_cli_test(bad_dt 2 "dt = -0.001: expected a finite number > 0" "reproduce|paper-sim|--dt|-0.001")
sasmc_cli_test(bad_delay 2 "delay = -1" "reproduce|paper-sim|--delay|-1")
sasmc_cli_test(bad_stepper 2 "--stepper = \"euler\": expected one of rk4" "reproduce|paper-sim|--stepper|euler")
sasmc_cli_test(bad_hf 2 "h_f = -1: expected a finite number >= 0" "reproduce|paper-sim|--hf|-1")
sasmc_cli_test(bad_mp_hat0 2 "beta_hat_E\\(0\\)\\[0\\] = 7" "reproduce|paper-sim|--mp-hat0|7")
sasmc_cli_test(bad_json_path 2 "--json = \"/nonexistent/dir/x.json\"" "reproduce|paper-sim|--json|/nonexistent/dir/x.json")
# The paper's conventions: claims 2-4 pass, claim 1 fails for SASMC I (a finding, recorded in Claims.PaperConventions):
# the command says so and exits 1.
sasmc_cli_test(paper_sim_claims 1 "FAIL  claim 1.*PASS  claim 2.*PASS  claim 3.*PASS  claim 4" "reproduce|paper-sim")
# Continuous time (the theorems' setting): every claim but 4 (chattering needs the sample delay).
sasmc_cli_test(paper_sim_continuous 1 "PASS  claim 1.*PASS  claim 2.*FAIL  claim 4"
               "reproduce|paper-sim|--mode|continuous|--stepper|dopri5|--abs-tol|1e-9|--rel-tol|1e-9")
# Scenario files.
# SASMC I's fourth digit moves with the last bits of the run (its projection (36) switches;
# --verify-convergence classes it "sensitive"), so the lanes' math path may print 2.632e-04.
sasmc_cli_test(run_paper_sim 0 "SASMC I +ok +2\\.63[0-9]e-04" "run|${PROJECT_SOURCE_DIR}/scenarios/paper-sim.toml")
sasmc_cli_test(run_missing_file 2 "nonexistent.toml" "run|nonexistent.toml")
sasmc_cli_test(run_bad_scenario 2 "bad_delay.toml:[0-9]+: actuator.delay = -1" "run|${CMAKE_CURRENT_SOURCE_DIR}/scenarios_bad/bad_delay.toml")
sasmc_cli_test(paper_experiment 0 "PASS  claim 5" "reproduce|paper-experiment")
sasmc_cli_test(paper_experiment_rejects_sim_options 2 "paper-experiment" "reproduce|paper-experiment|--dt|0.002")

# Sweeps: resume after kill -9 gives exactly the uninterrupted rows.
add_test(NAME sweep.resume_after_kill
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_resume.sh $<TARGET_FILE:sasmc> ${CMAKE_CURRENT_SOURCE_DIR}/sweeps/resume.toml)
set_tests_properties(sweep.resume_after_kill PROPERTIES LABELS cli TIMEOUT 300)
sasmc_cli_test(sweep_bad_file 2 "unknown_key.toml:6: sweep.sampels" "sweep|${CMAKE_CURRENT_SOURCE_DIR}/sweeps_bad/unknown_key.toml|--db|/tmp/sasmc_never.db")
# --lanes: a count that is none of auto, 1, 4, 8, 16 is refused before anything is written.
sasmc_cli_test(sweep_bad_lanes 2 "--lanes = \"3\": expected auto, 1, 4, 8 or 16" "sweep|${CMAKE_CURRENT_SOURCE_DIR}/sweeps/small.toml|--db|/tmp/sasmc_never.db|--lanes|3")
add_test(NAME sweep.cli_summary_compare
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_cli.sh $<TARGET_FILE:sasmc> ${CMAKE_CURRENT_SOURCE_DIR}/sweeps)
set_tests_properties(sweep.cli_summary_compare PROPERTIES LABELS cli TIMEOUT 300)
# analysis/'s rooms and their one-way rule.
add_test(NAME layering.analysis COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layering.sh ${PROJECT_SOURCE_DIR})
# The Python module: pytest against the CLI, and the examples headless.
if(SASMC_PYTHON)
  set(sasmc_python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SASMC_BIN=$<TARGET_FILE:sasmc>;SASMC_SOURCE=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
  add_test(NAME python.pytest COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  add_test(NAME python.examples COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/run_examples.sh ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.pytest python.examples PROPERTIES LABELS cli TIMEOUT 300 ENVIRONMENT "${sasmc_python_env}")
endif()
# ROS 2 bags: the fixtures of tests/bags (written by @mcap/core, rosmsg2-serialization and
# Python's sqlite3) replay to the numbers of the CSV they came from, in all four modes.
add_test(NAME bags.replay_equals_csv
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bags/bag_replay.sh $<TARGET_FILE:sasmc> ${CMAKE_CURRENT_SOURCE_DIR}/bags
                 ${PROJECT_SOURCE_DIR}/../shared/data/dfki_double_pendulum_sysid)
set_tests_properties(bags.replay_equals_csv PROPERTIES LABELS cli TIMEOUT 300)
# cmake --install and a project built against the installed tree alone.
add_test(NAME install.consumer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install.consumer PROPERTIES LABELS cli)
set_tests_properties(layering.analysis PROPERTIES LABELS cli)
# sasmc estimate: the estimators on failures of known probability, stops, resume, bad input.
add_test(NAME estimate.cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/estimate_cli.sh $<TARGET_FILE:sasmc> ${CMAKE_CURRENT_SOURCE_DIR}/estimates)
set_tests_properties(estimate.cli PROPERTIES LABELS cli TIMEOUT 300)
# The estimators' validation suite: known-probability failures on the parameters alone over many
# seeds (coverage, refusals, points, relative error); 10 seeds, or 100 with SASMC_CI_DEPTH=nightly.
add_executable(sasmc_estimate_coverage estimate_coverage.cpp)
target_link_libraries(sasmc_estimate_coverage PRIVATE sasmc::analysis TBB::tbb sasmc::warnings)
add_test(NAME estimate.coverage COMMAND sasmc_estimate_coverage)
set_tests_properties(estimate.coverage PROPERTIES LABELS estimate_coverage TIMEOUT 1800)
# A simulated failure monotone in one parameter (its threshold by bisection): 3 seeds, 100 at nightly depth.
add_test(NAME estimate.monotone COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/estimate_monotone.sh $<TARGET_FILE:sasmc> ${CMAKE_CURRENT_SOURCE_DIR}/estimates)
set_tests_properties(estimate.monotone PROPERTIES LABELS cli TIMEOUT 1800)
# The nightly gate: compare's status rates and sweep identity, the base scenario in the
# store, Ctrl-C, command-line errors.
add_test(NAME sweep.nightly_gate
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_gate.sh $<TARGET_FILE:sasmc> ${CMAKE_CURRENT_SOURCE_DIR}/sweeps)
set_tests_properties(sweep.nightly_gate PROPERTIES LABELS cli TIMEOUT 300)
# Cluster runs: --shard i/N + merge give the single-process rows (and merge refuses what it must).
add_test(NAME sweep.shard_merge
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_shard.sh $<TARGET_FILE:sasmc> ${CMAKE_CURRENT_SOURCE_DIR}/sweeps)
set_tests_properties(sweep.shard_merge PROPERTIES LABELS cli TIMEOUT 300)
if(SASMC_HAVE_MPI)
  add_test(NAME sweep.mpi
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_mpi.sh $<TARGET_FILE:sasmc-mpi> ${CMAKE_CURRENT_SOURCE_DIR}/sweeps ${MPIEXEC_EXECUTABLE}
                   $<TARGET_FILE:sasmc>)
  # Two ranks on this 2-core machine: not alongside other tests' processes for the kill timing.
  set_tests_properties(sweep.mpi PROPERTIES LABELS "cli;mpi" TIMEOUT 600 PROCESSORS 2)
endif()

# Theorem checks and falsification (proofs_checks/).
sasmc_cli_test(check_paper_sim_continuous 0 "SASMC I — continuous loop.*theorem5_43 +holds.*0 violated"
               "check|${PROJECT_SOURCE_DIR}/scenarios/paper-sim.toml|--mode|continuous")
# The sampled loop of 6-4: m̂_p rises above β_max = 6 inside Ω = (−0.00001, 6.00001), so (9) is violated
# by a relative 1.7e-6 (a finding; Checks.Assumption9PaperBoxExceedsBetaMax): exit 1.
sasmc_cli_test(check_paper_sim_sampled 1 "SASMC I — sampled loop.*assumption_9 +violated"
               "check|${PROJECT_SOURCE_DIR}/scenarios/paper-sim.toml|--mode|sampled|--controller|SASMC I")
# check reads the committed mutation table and says which held checks were seen to fail.
sasmc_cli_test(check_mutation_provenance 0
               "mutation table \\(tests/mutation/TABLE.md, [0-9-]+\\): [0-9]+ of the [0-9]+ checks that held here were seen to fail under a seeded fault"
               "check|${PROJECT_SOURCE_DIR}/scenarios/paper-sim.toml|--mode|continuous")
sasmc_cli_test(check_bad_mode 2 "--mode = \"hybrid\": expected both, continuous or sampled"
               "check|${PROJECT_SOURCE_DIR}/scenarios/paper-sim.toml|--mode|hybrid")
sasmc_cli_test(check_unknown_controller 2 "--controller = \"SASMC III\""
               "check|${PROJECT_SOURCE_DIR}/scenarios/paper-sim.toml|--controller|SASMC III")
sasmc_cli_test(falsify_unknown_check 2 "--check = \"theorem9\": expected one of property1"
               "falsify|${PROJECT_SOURCE_DIR}/scenarios/paper-sim.toml|--check|theorem9|--controller|SASMC I")
sasmc_cli_test(falsify_needs_controller 2 "--controller = \\(none\\): expected one of the scenario's controllers"
               "falsify|${PROJECT_SOURCE_DIR}/scenarios/paper-sim.toml|--check|theorem5_43")
sasmc_cli_test(falsify_wrong_law 2 "a check that fits the law of SASMC I"
               "falsify|${PROJECT_SOURCE_DIR}/scenarios/paper-sim.toml|--check|theorem1_13|--controller|SASMC I|--evals|4")
# Theorem 5 (43) holds under the search (exit 0), and the worst case re-runs from its file.
sasmc_cli_test(falsify_theorem5 0 "optimizer crs2.*random sampling.*reproduced bit for bit"
               "falsify|${PROJECT_SOURCE_DIR}/scenarios/paper-sim.toml|--check|theorem5_43|--controller|SASMC I|--evals|16|--out|${CMAKE_CURRENT_BINARY_DIR}/falsify-theorem5.toml")
# Remark 9 as printed is violated inside every assumption (a finding): exit 1 with the counterexample.
sasmc_cli_test(falsify_remark9_literal 1 "optimizer crs2.*verdict violated.*reproduced bit for bit"
               "falsify|${CMAKE_CURRENT_SOURCE_DIR}/falsify/sasmc2.toml|--check|remark9_literal|--evals|200|--out|${CMAKE_CURRENT_BINARY_DIR}/falsify-remark9.toml")
sasmc_cli_test(sweep_bad_check 2 "sweep.checks = \"theorem9\": expected a check name"
               "sweep|${CMAKE_CURRENT_SOURCE_DIR}/sweeps_bad/unknown_check.toml|--db|/tmp/sasmc_never.db")
# The README's sweep-file example is examples/first-sweep.toml and runs.
add_test(NAME readme.sweep_example COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readme_sweep_example.sh $<TARGET_FILE:sasmc> ${PROJECT_SOURCE_DIR})
set_tests_properties(readme.sweep_example PROPERTIES LABELS cli TIMEOUT 120)
add_test(NAME sweep.checks COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_checks.sh $<TARGET_FILE:sasmc> ${CMAKE_CURRENT_SOURCE_DIR}/sweeps)
set_tests_properties(sweep.checks PROPERTIES LABELS cli TIMEOUT 300)

# Logs and replay (hw_replay/): run --log, then replay through the same controller, bit for bit.
# Asking for the series (--report, --csv) changes no printed or written number (one loop for both).
add_test(NAME cli.outputs_same_numbers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_outputs_same_numbers.sh $<TARGET_FILE:sasmc> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.outputs_same_numbers PROPERTIES LABELS cli TIMEOUT 300)
add_test(NAME cli.run_log_replay
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_log_replay.sh $<TARGET_FILE:sasmc> ${PROJECT_SOURCE_DIR}/scenarios/paper-sim.toml)
set_tests_properties(cli.run_log_replay PROPERTIES LABELS cli)
set(dfki_dir ${PROJECT_SOURCE_DIR}/../shared/data/dfki_double_pendulum_sysid)
# All four modes on both DFKI recordings, with both parameter files.
foreach(traj 00 02)
  foreach(model 3.0 3.1)
    sasmc_cli_test(replay_dfki_${traj}_${model} 0
                   "rows 49[79][39].*Omega_beta invariance \\(36\\): holds.*indices.*quantiles.*whole log.*diverged 0"
                   "replay|${dfki_dir}/design_C.0_sysid_trajectory_${traj}.csv|--map|dfki|--model|dfki|--params|${dfki_dir}/design_C.0_model_${model}_parameters.yml|--mode|controller,indices,residual,resim")
  endforeach()
endforeach()
sasmc_cli_test(replay_bad_mode 2 "--mode = \"fit\": expected controller, indices, residual or resim"
               "replay|${dfki_dir}/design_C.0_sysid_trajectory_00.csv|--map|dfki|--model|dfki|--params|${dfki_dir}/design_C.0_model_3.0_parameters.yml|--mode|residual,fit")
sasmc_cli_test(replay_dfki_needs_params 2 "--params = \\(none\\)"
               "replay|${dfki_dir}/design_C.0_sysid_trajectory_00.csv|--map|dfki|--model|dfki")
sasmc_cli_test(replay_bad_velocity 2 "--velocity = \"raw\""
               "replay|${dfki_dir}/design_C.0_sysid_trajectory_00.csv|--map|dfki|--model|dfki|--params|${dfki_dir}/design_C.0_model_3.0_parameters.yml|--mode|resim|--velocity|raw")
sasmc_cli_test(replay_bad_sg 2 "--sg-half-width = 0"
               "replay|${dfki_dir}/design_C.0_sysid_trajectory_00.csv|--map|dfki|--model|dfki|--params|${dfki_dir}/design_C.0_model_3.0_parameters.yml|--mode|residual|--sg-half-width|0")
sasmc_cli_test(replay_bad_horizon 2 "--horizon = -1"
               "replay|${dfki_dir}/design_C.0_sysid_trajectory_00.csv|--map|dfki|--model|dfki|--params|${dfki_dir}/design_C.0_model_3.0_parameters.yml|--mode|resim|--horizon|-1")
sasmc_cli_test(replay_map_file 0 "rows 4993.*quantiles"
               "replay|${dfki_dir}/design_C.0_sysid_trajectory_00.csv|--map|${CMAKE_CURRENT_SOURCE_DIR}/data/dfki_map.toml|--model|dfki|--params|${dfki_dir}/design_C.0_model_3.0_parameters.yml|--mode|residual")
sasmc_cli_test(replay_bad_map_name 2 "--map = \"dfky\": expected sasmc, dfki or a column-map file"
               "replay|${dfki_dir}/design_C.0_sysid_trajectory_00.csv|--map|dfky|--model|dfki|--params|${dfki_dir}/design_C.0_model_3.0_parameters.yml")
# Where the controller's q_d comes from, said next to the torques.
sasmc_cli_test(replay_dfki_says_q_d_zero 0 "controller replay through SASMC I \\(DFKI\\) \\(q_d = 0: the log has no q_d columns"
               "replay|${dfki_dir}/design_C.0_sysid_trajectory_00.csv|--map|dfki|--model|dfki|--params|${dfki_dir}/design_C.0_model_3.0_parameters.yml")
# The indices line says q_d as the controller line does (it said "of the scenario" with no scenario).
sasmc_cli_test(replay_dfki_indices_say_q_d_zero 0 "u from tau1.., q_d = 0: the log has no q_d columns\\) over"
               "replay|${dfki_dir}/design_C.0_sysid_trajectory_00.csv|--map|dfki|--model|dfki|--params|${dfki_dir}/design_C.0_model_3.0_parameters.yml|--mode|indices")
sasmc_cli_test(replay_dfki_reference_log_needs_q_d 2 "--reference = \"log\": expected a log with columns q_d1, q_d2"
               "replay|${dfki_dir}/design_C.0_sysid_trajectory_00.csv|--map|dfki|--model|dfki|--params|${dfki_dir}/design_C.0_model_3.0_parameters.yml|--reference|log")
sasmc_cli_test(replay_bad_reference 2 "--reference = \"sine\": expected auto, log, scenario or zero"
               "replay|${dfki_dir}/design_C.0_sysid_trajectory_00.csv|--map|dfki|--model|dfki|--params|${dfki_dir}/design_C.0_model_3.0_parameters.yml|--reference|sine")
sasmc_cli_test(replay_bad_log 2 "non_numeric.csv:1: column q_dot1: missing column"
               "replay|${CMAKE_CURRENT_SOURCE_DIR}/data/bad_logs/non_numeric.csv|--scenario|${PROJECT_SOURCE_DIR}/scenarios/paper-sim.toml|--controller|SASMC I")

# sasmc latency: percentiles and zero heap allocations in the timed loop; bad options exit 2.
sasmc_cli_test(latency_scara2 0 "p50 +p90 +p99 +p99.9 +p99.99 +max.*histogram.*heap allocations in the timed loop: 0"
               "latency|--preset|SASMC I|--steps|20000|--warmup|1000")
sasmc_cli_test(latency_dfki_log 0 "DFKI columns.*heap allocations in the timed loop: 0"
               "latency|--preset|SASMC I|--model|dfki|--steps|20000|--clock|steady|--log|${PROJECT_SOURCE_DIR}/../shared/data/dfki_double_pendulum_sysid/design_C.0_sysid_trajectory_00.csv")
sasmc_cli_test(latency_unknown_preset 2 "--preset = \"SASMC III\": expected one of SASMC I" "latency|--preset|SASMC III")
sasmc_cli_test(latency_unknown_model 2 "--model = \"puma\": expected scara2 or dfki" "latency|--preset|SASMC I|--model|puma")
sasmc_cli_test(latency_bad_steps 2 "--steps = 0: expected an integer in \\[1, 100000000\\]" "latency|--preset|SASMC I|--steps|0")
sasmc_cli_test(latency_bad_cpu 2 "--pin = 4096: expected a CPU this process may run on" "latency|--preset|SASMC I|--pin|4096")
sasmc_cli_test(latency_dfki_preset 2 "--preset = \"AC\\(i\\)\": expected SASMC I \\(model dfki" "latency|--preset|AC(i)|--model|dfki")

# Reports with plots (analysis/src/report_*.cpp): built and validated by report_check (libpng).
find_package(PNG REQUIRED)
add_executable(report_check report_check.cpp)
target_link_libraries(report_check PRIVATE PNG::PNG)
add_test(NAME report.reproduce_and_sweeps
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh $<TARGET_FILE:sasmc> $<TARGET_FILE:report_check>
                 ${CMAKE_CURRENT_SOURCE_DIR}/sweeps)
set_tests_properties(report.reproduce_and_sweeps PROPERTIES LABELS cli TIMEOUT 600)

# A store cut in half is said to be damaged, with what to do; compare prints no empty table.
add_test(NAME cli.store_messages
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/store_messages.sh $<TARGET_FILE:sasmc> ${CMAKE_CURRENT_SOURCE_DIR}/sweeps/small.toml)
set_tests_properties(cli.store_messages PROPERTIES LABELS cli)

# A failed command leaves no output file (falsify --out, sample --out; replay's in run_log_replay.sh).
add_test(NAME cli.failed_outputs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/failed_outputs.sh $<TARGET_FILE:sasmc> ${PROJECT_SOURCE_DIR}/scenarios/paper-sim.toml
                 ${CMAKE_CURRENT_SOURCE_DIR}/sweeps/small.toml)
set_tests_properties(cli.failed_outputs PROPERTIES LABELS cli)
