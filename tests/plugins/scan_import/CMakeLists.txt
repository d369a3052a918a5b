find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)

# Unit tests: analytic frame conversions and files written by the tests themselves.
strata_add_test(test_scan_import
  SOURCES test_frame_conversion.cpp test_readers.cpp test_reader_bounds.cpp test_organise.cpp
          test_scanner_model.cpp
          test_plugins.cpp
          ${PROJECT_SOURCE_DIR}/plugins/scan_import/plugin.cpp
          ${PROJECT_SOURCE_DIR}/plugins/scan_import/source_params.cpp
  LIBRARIES strata_scan_import_core strata::framework ZLIB::ZLIB BZip2::BZip2
  LABELS unit)

# On the real scans of ../shared/datasets (3dtk_uos, octomap); skipped when absent. Writes the
# preview PNGs into <build>/scan_import_previews.
strata_add_test(test_scan_import_data
  SOURCES test_scan_import_data.cpp ${PROJECT_SOURCE_DIR}/plugins/scan_import/plugin.cpp
          ${PROJECT_SOURCE_DIR}/plugins/scan_import/source_params.cpp
  LIBRARIES strata_scan_import_core strata::framework
  LABELS integration SYSTEM_CASES RealUosScans.Hannover1RawScansFromTheEstimatedModel)
