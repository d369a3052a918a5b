# grid_astar: A* on an occupancy grid with safe and avoid zones and a collision-checked spline
# (paper 001, III.B and IV.B). The core knows nothing of plugins (grid_plan_params: the schema
# pieces every grid planner shares); plugin.cpp is the glue.
strata_add_core(grid_astar
  SOURCES distance_transform.cpp cost_grid.cpp astar.cpp smoothing.cpp grid_planner.cpp
          grid_plan_params.cpp
          render.cpp
  LIBRARIES mrpt::maps mrpt::img strata::framework)
target_compile_options(strata_grid_astar_core PRIVATE -Wall -Wextra)

strata_add_plugin(grid_astar SOURCES plugin.cpp LIBRARIES strata_grid_astar_core)
target_compile_options(strata_grid_astar PRIVATE -Wall -Wextra)
