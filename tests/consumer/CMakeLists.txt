# A project of a user of sasmc: it knows nothing of sasmc's source tree, only the
# installed package (find_package with CMAKE_PREFIX_PATH=the install prefix). tests/consumer/run.sh
# installs sasmc, builds this and compares its numbers with the installed `sasmc reproduce`.
cmake_minimum_required(VERSION 3.25)
project(sasmc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

set(SASMC_REQUIRED_VERSION 0.1 CACHE STRING "The sasmc version this project asks for")
find_package(sasmc ${SASMC_REQUIRED_VERSION} REQUIRED)
message(STATUS "sasmc ${sasmc_VERSION}, math path: ${sasmc_MATH_PATH}")

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE sasmc::scenarios sasmc::checks sasmc::replay)
target_compile_definitions(consumer PRIVATE SASMC_PACKAGE_VERSION="${sasmc_VERSION}")
