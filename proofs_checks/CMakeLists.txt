# Theorem-bound verification (PAPER_NOTES, theorem map): bound calculators, monitors, verdicts,
# and falsification with NLopt.
find_package(NLopt REQUIRED)
# The monitors (checks.hpp's evaluate_checks): src/monitors/, one file per group of theorems, each
# compiled once for both models behind explicit instantiations.
add_library(sasmc_proofs_checks src/catalogue.cpp src/run_checks.cpp src/falsify.cpp
            src/monitors/monitors.cpp src/monitors/monitor_run.cpp src/monitors/monitors_properties.cpp
            src/monitors/monitors_sliding.cpp src/monitors/monitors_adaptive.cpp src/monitors/monitors_conformance.cpp)
add_library(sasmc::checks ALIAS sasmc_proofs_checks)  # its one name, in the tree and installed (sasmcConfig.cmake)
set_target_properties(sasmc_proofs_checks PROPERTIES EXPORT_NAME checks)
target_include_directories(sasmc_proofs_checks PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(sasmc_proofs_checks PUBLIC sasmc::scenarios PRIVATE NLopt::nlopt sasmc::toml $<BUILD_INTERFACE:sasmc::warnings>)
