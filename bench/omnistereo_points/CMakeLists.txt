# omnistereo_points benchmark: matching + triangulation of one 720 x 100 office pair against a
# plain OpenCV StereoSGBM call on the same pair (single thread), with the accuracy of each
# matcher variant against the simulator's true ranges. Needs the simulator's core.
if(TARGET strata_sim_world_core AND TARGET strata_omnistereo_points_core)
  add_executable(bench_omnistereo_points bench_omnistereo_points.cpp)
  target_link_libraries(bench_omnistereo_points PRIVATE strata_omnistereo_points_core
                        strata_sim_world_core)
  target_compile_definitions(bench_omnistereo_points PRIVATE
    STRATA_WORLDS_DIR="${PROJECT_SOURCE_DIR}/datasets/worlds")
else()
  message(STATUS "bench_omnistereo_points: plugins/sim_world or omnistereo_points not built, skipped")
endif()
