# ompl_planner benchmark: each OMPL planner beside grid_astar's A* on a 1000 x 1000 city grid and
# on the campus world's true occupancy (sim_world core, ground truth only).
if(NOT TARGET strata_ompl_planner_core OR NOT TARGET strata_grid_astar_core
   OR NOT TARGET strata_sim_world_core)
  return()
endif()
add_executable(bench_ompl_planner bench_ompl_planner.cpp)
target_link_libraries(bench_ompl_planner PRIVATE strata_ompl_planner_core strata_grid_astar_core
                      strata_sim_world_core)
target_compile_definitions(bench_ompl_planner PRIVATE
  STRATA_WORLDS_DIR="${PROJECT_SOURCE_DIR}/datasets/worlds")
