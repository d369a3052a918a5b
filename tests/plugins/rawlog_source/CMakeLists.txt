# Unit tests: rawlogs written by the tests themselves.
strata_add_test(test_rawlog_source
  SOURCES test_rawlog_source.cpp ${PROJECT_SOURCE_DIR}/plugins/rawlog_source/plugin.cpp
  LIBRARIES strata_rawlog_source_core strata::framework mrpt::maps
  LABELS unit)

# On the SENA rawlog of Debian's mrpt-common and the built plugin library.
strata_add_test(test_rawlog_source_sena
  SOURCES test_rawlog_source_sena.cpp ${PROJECT_SOURCE_DIR}/plugins/rawlog_source/plugin.cpp
  LIBRARIES strata_rawlog_source_core strata::framework mrpt::maps
  LABELS integration)
add_dependencies(test_rawlog_source_sena strata_rawlog_source)
target_compile_definitions(test_rawlog_source_sena PRIVATE
  RAWLOG_SOURCE_PLUGIN="$<TARGET_FILE:strata_rawlog_source>")
