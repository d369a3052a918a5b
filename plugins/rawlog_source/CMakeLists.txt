strata_add_core(rawlog_source
  SOURCES rawlog_stream.cpp object_checks.cpp rawlog_reader.cpp
  LIBRARIES strata::framework mrpt::obs mrpt::serialization mrpt::io)

strata_add_plugin(rawlog_source SOURCES plugin.cpp LIBRARIES strata_rawlog_source_core)
