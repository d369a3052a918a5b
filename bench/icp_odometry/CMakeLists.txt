# icp_odometry against MRPT's icp-slam (app and CMetricMapBuilderICP) on ACES. Needs the CARMEN
# reader core of plugins/carmen_source.
if(TARGET strata_carmen_source_core)
  add_executable(bench_icp_odometry bench_icp_odometry.cpp)
  target_link_libraries(bench_icp_odometry PRIVATE
    strata_icp_odometry_core strata_carmen_source_core strata::framework mrpt::slam)
  target_compile_definitions(bench_icp_odometry PRIVATE
    BENCH_SHARED_DATASETS="${PROJECT_SOURCE_DIR}/../shared/datasets")
else()
  message(STATUS "bench_icp_odometry: plugins/carmen_source is missing, benchmark not built")
endif()
