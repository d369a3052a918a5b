# rosbag_source against MRPT's rosbag2rawlog (Debian's mrpt-apps) + rawlog_source on the same
# ROS 1 bag, rawlog_source on the rawlog `strata convert` writes from it, and mcap_source on the
# same recording as MCAP: time side by side and the observations compared, in one run.
find_program(STRATA_ROSBAG2RAWLOG rosbag2rawlog)
if(TARGET strata_ros1_core AND TARGET strata_mcap_core AND TARGET strata_rawlog_source_core
   AND STRATA_ROSBAG2RAWLOG)
  add_executable(bench_rosbag bench_rosbag.cpp)
  target_link_libraries(bench_rosbag PRIVATE strata_ros1_core strata_mcap_core
    strata_rawlog_source_core)
  target_compile_definitions(bench_rosbag PRIVATE
    STRATA_CLI="$<TARGET_FILE:strata>"
    STRATA_ROSBAG2RAWLOG="${STRATA_ROSBAG2RAWLOG}"
    STRATA_BENCH_GENERATED="${PROJECT_SOURCE_DIR}/datasets/worlds/generated"
    STRATA_SHARED_DATASETS="${PROJECT_SOURCE_DIR}/../shared/datasets")
  add_dependencies(bench_rosbag strata strata_ros1 strata_mcap strata_rawlog_source
    strata_rawlog_writer)
elseif(NOT STRATA_ROSBAG2RAWLOG)
  message(STATUS "bench/rosbag skipped: no rosbag2rawlog (Debian's mrpt-apps)")
endif()
