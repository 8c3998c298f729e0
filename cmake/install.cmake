# cmake --install BUILD --prefix P: bin/sasmc, the static libraries, the public
# headers of core/, scenarios/, proofs_checks/ and hw_replay/, and lib/cmake/sasmc/ with
# sasmcConfig.cmake (imported targets sasmc::core, sasmc::scenarios, sasmc::checks, sasmc::replay;
# their dependencies found by find_dependency) and sasmcConfigVersion.cmake. tests/consumer/ is a
# project built against such a tree (ctest install.consumer).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SASMC_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/sasmc")
install(TARGETS sasmc_core sasmc_scenarios sasmc_proofs_checks sasmc_hw_replay sasmc_toml
        EXPORT sasmcTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        INCLUDES DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
install(TARGETS sasmc RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
if(TARGET sasmc-mpi)
  install(TARGETS sasmc-mpi RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
endif()
install(DIRECTORY core/include/ scenarios/include/ proofs_checks/include/ hw_replay/include/
        DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}" FILES_MATCHING PATTERN "*.hpp")
install(EXPORT sasmcTargets NAMESPACE sasmc:: DESTINATION "${SASMC_CMAKE_DIR}")

# The math path the libraries were built with (the lanes' SLEEF and its flags; the generic loop's
# libm is the system's), for a consumer to state with its results, as sasmc --version does.
set(SASMC_MATH_PATH "lanes: SLEEF ${SLEEF_VERSION}, -ffp-contract=off; generic loop: the system's libm")
configure_package_config_file(cmake/sasmcConfig.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/sasmcConfig.cmake"
                              INSTALL_DESTINATION "${SASMC_CMAKE_DIR}")
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/sasmcConfigVersion.cmake"
                                 VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/sasmcConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/sasmcConfigVersion.cmake"
        DESTINATION "${SASMC_CMAKE_DIR}")
