# Real-time figures of the live ROS 1 runs (ros_topic_source, ros_publisher) on loopback, with
# the recording's scan period as the anchor (docs/ros.md, docs/benchmarks.md).
if(TARGET strata_ros1 AND STRATA_ROS1_LIVE)
  add_executable(bench_ros_live bench_ros_live.cpp)
  target_include_directories(bench_ros_live PRIVATE ${PROJECT_SOURCE_DIR}/tests/plugins/ros1)
  target_compile_definitions(bench_ros_live PRIVATE STRATA_CLI="$<TARGET_FILE:strata>"
    STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(bench_ros_live strata strata_ros1)
endif()
