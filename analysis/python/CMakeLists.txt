# The Python module `sasmc`: the compiled part sasmc/_sasmc (pybind11) and the
# package around it (sasmc/__init__.py, its .pyi stub), assembled in BUILD/python/sasmc so that
# PYTHONPATH=BUILD/python imports it (tests/python, examples/). Built against /usr/bin/python3.
pybind11_add_module(sasmc_python MODULE NO_EXTRAS sasmc_module.cpp)  # no LTO: a link of seconds
set_target_properties(sasmc_python PROPERTIES OUTPUT_NAME _sasmc
                      LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/python/sasmc")
target_link_libraries(sasmc_python PRIVATE sasmc::analysis sasmc::toml nlohmann_json::nlohmann_json sasmc::warnings)
target_compile_definitions(sasmc_python PRIVATE SASMC_VERSION="${PROJECT_VERSION}")
foreach(f __init__.py __init__.pyi py.typed)
  configure_file(sasmc/${f} "${PROJECT_BINARY_DIR}/python/sasmc/${f}" COPYONLY)
endforeach()
