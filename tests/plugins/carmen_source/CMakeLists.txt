find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)

# Unit tests: CARMEN logs written by the tests.
strata_add_test(test_carmen_source
  SOURCES test_carmen_source.cpp ${PROJECT_SOURCE_DIR}/plugins/carmen_source/plugin.cpp
  LIBRARIES strata_carmen_source_core strata::framework ZLIB::ZLIB BZip2::BZip2
  LABELS unit)

# On ../shared/datasets/radish/aces.clf.bz2 and aces.relations (skipped when absent).
strata_add_test(test_carmen_source_aces
  SOURCES test_carmen_source_aces.cpp
  LIBRARIES strata_carmen_source_core strata::framework mrpt::slam mrpt::maps
  LABELS integration)
