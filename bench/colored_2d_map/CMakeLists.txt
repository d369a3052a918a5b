# colored_2d_map benchmark: its obstacle grid against MRPT's Bayesian occupancy grid (through
# occupancy_grid_2d's GridBuilder) from the same virtual obstacle scans of the simulated campus,
# time and agreement with the world's true occupancy, in one run.
if(TARGET strata_sim_world_core AND TARGET strata_virtual_scans_core
   AND TARGET strata_occupancy_grid_2d_core)
  add_executable(bench_colored_2d_map bench_colored_2d_map.cpp)
  target_link_libraries(bench_colored_2d_map PRIVATE strata_colored_2d_map_core
    strata_occupancy_grid_2d_core strata_virtual_scans_core strata_sim_world_core)
  target_include_directories(bench_colored_2d_map PRIVATE
    ${PROJECT_SOURCE_DIR}/tests/plugins/colored_2d_map)
  target_compile_definitions(bench_colored_2d_map PRIVATE
    STRATA_BENCH_WORLDS="${PROJECT_SOURCE_DIR}/datasets/worlds")
endif()
