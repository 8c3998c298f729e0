add_library(sasmc_analysis src/claims.cpp src/reproduce.cpp src/output.cpp src/sweep_file.cpp src/sweep_engine.cpp
            src/summary.cpp src/stats.cpp src/store.cpp src/check_cmd.cpp src/falsify_cmd.cpp src/replay_cmd.cpp
            src/latency_cmd.cpp src/merge.cpp)
add_library(sasmc::analysis ALIAS sasmc_analysis)
target_include_directories(sasmc_analysis PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
find_package(SQLite3 REQUIRED)
target_link_libraries(sasmc_analysis PUBLIC sasmc::scenarios sasmc::proofs_checks sasmc::hw_replay
                      PRIVATE nlohmann_json::nlohmann_json SQLite::SQLite3 TBB::tbb tomlplusplus::tomlplusplus sasmc::warnings)
target_compile_definitions(sasmc_analysis PRIVATE SASMC_VERSION="${PROJECT_VERSION}")

# latency_cmd.cpp finds the DFKI model file here by default.
set_source_files_properties(src/latency_cmd.cpp PROPERTIES COMPILE_DEFINITIONS
                            SASMC_DFKI_DIR="${PROJECT_SOURCE_DIR}/../shared/data/dfki_double_pendulum_sysid")

# alloc_counter.cpp: the counting global operator new that `sasmc latency` reads (this binary only).
add_executable(sasmc src/main.cpp src/alloc_counter.cpp)
target_compile_definitions(sasmc PRIVATE SASMC_VERSION="${PROJECT_VERSION}"
                           SASMC_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
target_link_libraries(sasmc PRIVATE sasmc::analysis CLI11::CLI11 sasmc::warnings)
