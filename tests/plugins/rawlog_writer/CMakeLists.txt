find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)

# Round trips through rawlog_source (and a CARMEN conversion), on the SENA rawlog of Debian's
# mrpt-common; checks the output with MRPT's rawlog-edit when installed.
strata_add_test(test_rawlog_writer
  SOURCES test_rawlog_writer.cpp ${PROJECT_SOURCE_DIR}/plugins/rawlog_writer/plugin.cpp
  LIBRARIES strata_rawlog_writer_core strata_rawlog_source_core strata_carmen_source_core
            strata::framework mrpt::maps ZLIB::ZLIB BZip2::BZip2
  LABELS integration)
target_include_directories(test_rawlog_writer PRIVATE
  ${PROJECT_SOURCE_DIR}/tests/plugins/rawlog_source ${PROJECT_SOURCE_DIR}/tests/plugins/carmen_source)
