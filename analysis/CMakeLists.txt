# analysis/src in rooms, each using only the rooms below it (cli -> report ->
# sweep -> stats, run), tested by tests/layering.sh from the headers each room owns:
#   cli/     the command line: main and one file per command
#   report/  what a person reads: the HTML reports, `summary` and `compare`, the groups of --by
#   sweep/   Monte Carlo: sweep files, the engine, the results store, merge, MPI, estimates, samples
#   stats/   statistics (quantiles, bootstrap, Clopper-Pearson, tests)
#   run/     runs of a set-up, the paper's claims, output files, the source tree's paths
add_library(sasmc_analysis
            src/run/claims.cpp src/run/reproduce.cpp src/run/output.cpp src/run/source_paths.cpp
            src/stats/stats.cpp
            src/sweep/sweep_file.cpp src/sweep/sweep_parse.cpp src/sweep/sweep_parameters.cpp src/sweep/sweep_design.cpp src/sweep/sweep_setup.cpp src/sweep/sweep_schema.cpp src/sweep/sweep_engine.cpp src/sweep/store.cpp src/sweep/store_export.cpp src/sweep/store_columns.cpp src/sweep/merge.cpp
            src/sweep/estimate.cpp src/sweep/estimate_subset.cpp src/sweep/estimate_ce.cpp src/sweep/sample_cmd.cpp
            src/report/summary.cpp src/report/compare.cpp src/report/chatter.cpp src/report/metric_traits.cpp
            src/report/by_parameter.cpp src/report/report_page.cpp src/report/report_sweep.cpp
            src/report/report_sweep_stats.cpp src/report/report_sweep_figures.cpp
            src/report/report_reproduce.cpp src/report/report_series.cpp src/report/mutation_table.cpp
            src/cli/reproduce_cmd.cpp src/cli/check_cmd.cpp src/cli/falsify_cmd.cpp src/cli/replay_cmd.cpp
            src/cli/latency_cmd.cpp)
add_library(sasmc::analysis ALIAS sasmc_analysis)
target_include_directories(sasmc_analysis PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
find_package(SQLite3 REQUIRED)
target_link_libraries(sasmc_analysis PUBLIC sasmc::scenarios sasmc::checks sasmc::replay
                      PRIVATE nlohmann_json::nlohmann_json SQLite::SQLite3 TBB::tbb sasmc::toml sasmc::latency_harness sasmc::warnings)
target_compile_definitions(sasmc_analysis PRIVATE SASMC_VERSION="${PROJECT_VERSION}")

# The source tree's folders the command line falls back to (the DFKI model file, the shipped
# scenarios): only in run/source_paths.cpp, so that no other compile command names the clone's path.
set_source_files_properties(src/run/source_paths.cpp PROPERTIES COMPILE_DEFINITIONS
                            "SASMC_DFKI_DIR=\"${PROJECT_SOURCE_DIR}/../shared/data/dfki_double_pendulum_sysid\";SASMC_SCENARIO_DIR=\"${PROJECT_SOURCE_DIR}/scenarios\"")

# alloc_counter.cpp: the counting global operator new that `sasmc latency` reads (this binary only).
if(SASMC_PYTHON)
  add_subdirectory(python)
endif()

# The command line (src/cli/command.hpp): main, the usage errors and one file per command in
# src/cli/commands/, registered in the table of src/cli/commands.cpp; compiled once for both
# executables (sasmc and, with MPI, sasmc-mpi). alloc_counter.cpp: the counting global operator new
# that `sasmc latency` reads (these binaries only).
set(sasmc_cli_sources src/cli/main.cpp src/cli/usage.cpp src/cli/commands.cpp src/cli/alloc_counter.cpp)
foreach(c reproduce run sweep merge summary report compare estimate sample export check falsify convert replay latency help)
  list(APPEND sasmc_cli_sources src/cli/commands/${c}.cpp)
endforeach()
add_library(sasmc_cli OBJECT ${sasmc_cli_sources})
target_compile_definitions(sasmc_cli PRIVATE SASMC_VERSION="${PROJECT_VERSION}")
target_link_libraries(sasmc_cli PUBLIC sasmc::analysis CLI11::CLI11 PRIVATE sasmc::warnings)

# sasmc loads no MPI library: every command starts without MPI's dozen shared objects and their
# initialisers. Under an MPI launcher its sweep says to run sasmc-mpi instead (src/sweep/mpi_sweep.cpp).
add_executable(sasmc src/sweep/mpi_sweep.cpp)
target_link_libraries(sasmc PRIVATE sasmc_cli sasmc::warnings)
# Start-up: the command links SQLite's archive (Debian's libsqlite3.a is position-independent), so
# that the dynamic loader does not resolve libsqlite3.so's 1,600 symbol bindings at every start
# (LD_DEBUG=bindings). It follows the two libraries that call SQLite on the link line, and
# --as-needed drops the shared one. Only executables: the Python module keeps libsqlite3.so, since two
# copies of SQLite in one process (the module's and Python's sqlite3) break each other's file locks.
find_library(SASMC_SQLITE_ARCHIVE NAMES libsqlite3.a)
if(SASMC_SQLITE_ARCHIVE)
  target_link_libraries(sasmc PRIVATE sasmc::analysis sasmc::replay "${SASMC_SQLITE_ARCHIVE}")
  target_link_options(sasmc PRIVATE "LINKER:--as-needed")
endif()

# MPI sweeps (mpirun -np N sasmc-mpi sweep, src/sweep/mpi_sweep.cpp): the same commands in a second
# executable that links MPI. AUTO: when OpenMPI (libopenmpi-dev) is found; ON: required; OFF: never
# (sasmc under mpirun then gets an error that names --shard and sasmc merge).
set(SASMC_MPI AUTO CACHE STRING "MPI sweeps: AUTO (when MPI is found), ON (required) or OFF")
set_property(CACHE SASMC_MPI PROPERTY STRINGS AUTO ON OFF)
set(SASMC_HAVE_MPI OFF CACHE INTERNAL "sasmc-mpi is built")
if(NOT SASMC_MPI STREQUAL "OFF")
  # The C API from C++ (the project enables CXX only; no deprecated C++ bindings).
  set(MPI_CXX_SKIP_MPICXX ON CACHE BOOL "" FORCE)
  if(SASMC_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI COMPONENTS CXX)
  endif()
  if(MPI_CXX_FOUND)
    add_executable(sasmc-mpi src/sweep/mpi_sweep.cpp)
    target_link_libraries(sasmc-mpi PRIVATE sasmc_cli MPI::MPI_CXX sasmc::warnings)
    target_compile_definitions(sasmc-mpi PRIVATE SASMC_HAVE_MPI)
    target_compile_definitions(sasmc PRIVATE SASMC_MPI_EXECUTABLE)
    set(SASMC_HAVE_MPI ON CACHE INTERNAL "sasmc-mpi is built")
  else()
    message(STATUS "sasmc: MPI not found, building without MPI sweeps (install libopenmpi-dev for them)")
  endif()
endif()
