# Hardware log replay: the strict streaming CSV log reader and its writer; the replay
# modes build on them. ROS 2 bags: CDR, MCAP (liblz4, libzstd, zlib's CRC-32) and rosbag2's
# sqlite3 storage (SQLite), with a mapping file (toml++) and metadata.yaml (yaml-cpp). The DFKI arm's parameter files are read by scenarios/ (a scenario's robot).
add_library(sasmc_hw_replay src/log_csv.cpp src/column_map_toml.cpp src/cdr.cpp src/mcap.cpp
            src/bag_mapping.cpp src/bag_storage.cpp src/bag.cpp)
add_library(sasmc::replay ALIAS sasmc_hw_replay)  # its one name, in the tree and installed (sasmcConfig.cmake)
set_target_properties(sasmc_hw_replay PROPERTIES EXPORT_NAME replay)
target_include_directories(sasmc_hw_replay PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(sasmc_hw_replay PUBLIC sasmc::scenarios PRIVATE $<BUILD_INTERFACE:sasmc::warnings>)
# The column-map files (src/column_map_toml.cpp) and bag mappings (src/bag_mapping.cpp) use toml++ like the scenario parser (scenarios/CMakeLists.txt).
target_link_libraries(sasmc_hw_replay PRIVATE sasmc::toml)
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
target_link_libraries(sasmc_hw_replay PRIVATE SQLite::SQLite3 ZLIB::ZLIB yaml-cpp PkgConfig::LZ4 PkgConfig::ZSTD)
