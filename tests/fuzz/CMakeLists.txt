# The libFuzzer targets, built in a clang tree configured with -DSASMC_FUZZ=ON (top-level
# CMakeLists.txt: every library is instrumented with -fsanitize=fuzzer-no-link). CI's instrumented
# build (.ci/run step 2, build-san/) adds ASan + UBSan and toml++ header-only, so that the TOML
# parser itself is instrumented too:
#   cmake -S . -B build-san -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DSASMC_SANITIZE=ON -DSASMC_FUZZ=ON
#         -DSASMC_TOML_HEADER_ONLY=ON -DSASMC_BUILD_BENCH=OFF
#   cmake --build build-san --target fuzz_scenario fuzz_log
# .ci/fuzz runs them on the seed corpora.

# fuzz_scenario: parse_scenario (tests/fuzz/fuzz_scenario.cpp), seeds in tests/fuzz/corpus/.
add_executable(fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(fuzz_scenario PRIVATE sasmc::scenarios sasmc::warnings)
target_compile_options(fuzz_scenario PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer)

# fuzz_log: the robot-log reader (tests/fuzz/fuzz_log.cpp), seeds in tests/fuzz/log_corpus/.
add_executable(fuzz_log fuzz_log.cpp)
target_link_libraries(fuzz_log PRIVATE sasmc::replay sasmc::warnings)
target_compile_options(fuzz_log PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_log PRIVATE -fsanitize=fuzzer)

# fuzz_mcap, fuzz_cdr: the ROS 2 bag readers, seeds in tests/fuzz/mcap_corpus/ and
# cdr_corpus/ (written by tests/bags/generate.mjs with @mcap/core and rosmsg2-serialization).
foreach(t mcap cdr)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE sasmc::replay sasmc::warnings)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()

# fuzz_sweep: sweep files through parse_sweep and the sample mapping (tests/fuzz/fuzz_sweep.cpp),
# seeds in tests/fuzz/sweep_corpus/, dictionary tests/fuzz/sweep.dict. fuzz_store: results stores
# (SQLite files) through the summary's read-only reader (tests/fuzz/fuzz_store.cpp), seeds in
# tests/fuzz/store_corpus/.
add_executable(fuzz_sweep fuzz_sweep.cpp)
target_link_libraries(fuzz_sweep PRIVATE sasmc::analysis sasmc::warnings)
target_compile_definitions(fuzz_sweep PRIVATE SASMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(fuzz_store fuzz_store.cpp)
target_link_libraries(fuzz_store PRIVATE sasmc::analysis sasmc::warnings)
foreach(t sweep store)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()

# fuzz_cdr_def: (ros2msg definition, CDR message) pairs through MessageType, FieldReader and decode,
# seeds in tests/fuzz/cdr_def_corpus/ (make_cdr_def_seeds.py). fuzz_bag: an MCAP (or .db3) file
# through BagRows with a [reference] mapping, seeds in bag_corpus/ (make_bag_seeds.py). fuzz_yaml: a
# bag folder's metadata.yaml and a DFKI model_parameters.yml, seeds in yaml_corpus/.
foreach(t cdr_def bag yaml)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE sasmc::replay sasmc::scenarios sasmc::warnings)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
