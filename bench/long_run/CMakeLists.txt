# Long runs on the Intel Research Lab log (../shared/datasets/radish/intel.clf.bz2): memory and
# time per frame / per node against frame count through the host (see bench_long_run.cpp).
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs)
if(TARGET strata_carmen_source AND TARGET strata_icp_odometry AND TARGET strata_network_slam
   AND TARGET strata_occupancy_grid_2d AND OpenCV_FOUND)
  add_executable(bench_long_run bench_long_run.cpp)
  target_link_libraries(bench_long_run PRIVATE strata::framework ${OpenCV_LIBS})
  target_include_directories(bench_long_run PRIVATE ${PROJECT_SOURCE_DIR}/framework/src
                                                    ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(bench_long_run PRIVATE
    BENCH_SHARED_DATASETS="${PROJECT_SOURCE_DIR}/../shared/datasets")
  add_dependencies(bench_long_run strata_carmen_source strata_icp_odometry strata_network_slam
                   strata_occupancy_grid_2d)
endif()
