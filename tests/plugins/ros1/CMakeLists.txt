# plugins/ros1 is skipped when the ROS 1 packages are missing; so are its tests.
if(NOT TARGET strata_ros1_core)
  return()
endif()

# The bag container against Debian's rosbag_storage (the reference reader and writer).
strata_add_test(test_bag_container SOURCES test_bag_container.cpp
  LIBRARIES strata_ros1_core LABELS unit)

# rosbag_source and rosbag_writer on the simulated recordings and the real two-laser bag: round
# trips through bags, the same trajectory from a rawlog and its bag, broken bags at the command.
if(TARGET strata_rawlog_source_core)
  strata_add_test(test_rosbag_pipelines SOURCES test_rosbag_pipelines.cpp
    LIBRARIES strata_ros1_core strata_rawlog_source_core LABELS system
    PROPERTIES FIXTURES_REQUIRED generated_rawlogs TIMEOUT 300)
  add_dependencies(test_rosbag_pipelines strata strata_ros1 strata_rawlog_source
    strata_rawlog_writer)
endif()

# The live plugins across processes on loopback (a master of the test's own on a free port of
# 127.0.0.1, rosbag play, strata run, live_checker: a plain roscpp node on ROS's own message
# classes). Skipped at run time without the ROS 1 tools.
if(STRATA_ROS1_LIVE AND TARGET strata_rawlog_source_core)
  add_executable(live_checker live_checker.cpp)
  target_include_directories(live_checker SYSTEM PRIVATE ${STRATA_ROSCPP_INCLUDE_DIR}
    ${STRATA_ROS_MSGS_INCLUDE_DIR} ${STRATA_STD_MSGS_INCLUDE_DIR})
  target_link_libraries(live_checker PRIVATE ${STRATA_ROSCPP_LIBRARY}
    ${STRATA_ROSCPP_SERIALIZATION_LIBRARY} ${STRATA_ROSCONSOLE_LIBRARY} ${STRATA_ROSTIME_LIBRARY})
  strata_target_warnings(live_checker)
  strata_add_test(test_live_pipelines SOURCES test_live_pipelines.cpp
    LIBRARIES strata_ros1_core strata_rawlog_source_core LABELS integration
    PROPERTIES FIXTURES_REQUIRED generated_rawlogs TIMEOUT 300)
  target_compile_definitions(test_live_pipelines PRIVATE
    STRATA_LIVE_CHECKER="$<TARGET_FILE:live_checker>")
  add_dependencies(test_live_pipelines strata strata_ros1 strata_rawlog_source live_checker)
  foreach(p icp_odometry occupancy_grid_2d virtual_scans network_slam colored_2d_map grid_astar)
    if(TARGET strata_${p})
      add_dependencies(test_live_pipelines strata_${p})
    endif()
  endforeach()
endif()
