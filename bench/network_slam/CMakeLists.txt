# network_slam benchmark on ACES (../shared/datasets/radish): per-node SLAM update time against
# MRPT's CICP scan-to-scan odometry per scan, and the relation error of both, in one run.
if(TARGET strata_network_slam_core AND TARGET strata_carmen_source_core)
  add_executable(bench_network_slam bench_network_slam.cpp)
  target_link_libraries(bench_network_slam PRIVATE strata_network_slam_core
    strata_carmen_source_core strata::framework)
  target_compile_definitions(bench_network_slam PRIVATE
    BENCH_SHARED_DATASETS="${PROJECT_SOURCE_DIR}/../shared/datasets")
endif()
