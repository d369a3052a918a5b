find_package(ZLIB REQUIRED)

strata_add_core(rawlog_writer
  SOURCES rawlog_file_writer.cpp
  LIBRARIES strata::framework mrpt::obs mrpt::serialization mrpt::io ZLIB::ZLIB)

strata_add_plugin(rawlog_writer SOURCES plugin.cpp LIBRARIES strata_rawlog_writer_core)
