# The MCAP plugins (mcap_source, mcap_writer): the MCAP container and CDR messages, no ROS.
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STRATA_MCAP_LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(STRATA_MCAP_ZSTD REQUIRED IMPORTED_TARGET libzstd)

strata_add_core(mcap
  SOURCES mcap_records.cpp mcap_reader.cpp mcap_file_writer.cpp ros2_definitions.cpp
  LIBRARIES strata::rosmsg ZLIB::ZLIB PkgConfig::STRATA_MCAP_LZ4 PkgConfig::STRATA_MCAP_ZSTD)

strata_add_plugin(mcap SOURCES plugin.cpp mcap_writer.cpp LIBRARIES strata_mcap_core)
