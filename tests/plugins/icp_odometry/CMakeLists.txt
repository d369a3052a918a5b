strata_add_test(test_icp_odometry
  SOURCES test_icp_odometry.cpp ${PROJECT_SOURCE_DIR}/plugins/icp_odometry/plugin.cpp
  LIBRARIES strata_icp_odometry_core strata::framework
  LABELS unit)

# Real MRPT rawlog from Debian's mrpt-common (always installed by the project's setup).
strata_add_test(test_icp_odometry_rawlog
  SOURCES test_icp_odometry_rawlog.cpp
  LIBRARIES strata_icp_odometry_core strata::framework
  LABELS integration)

# ACES (../shared/datasets) through the project's CARMEN reader; skips when the data is absent.
if(TARGET strata_carmen_source_core)
  strata_add_test(test_icp_odometry_aces
    SOURCES test_icp_odometry_aces.cpp
    LIBRARIES strata_icp_odometry_core strata_carmen_source_core strata::framework
    LABELS system)
else()
  message(STATUS "test_icp_odometry_aces: plugins/carmen_source is missing, test not built")
endif()

foreach(t test_icp_odometry test_icp_odometry_rawlog test_icp_odometry_aces)
  if(TARGET ${t})
  endif()
endforeach()
