# grid_astar: A* on an occupancy grid with safe and avoid zones and a collision-checked spline
# ([urban] Sec. III.B and IV.B). The core knows nothing of plugins; the cost grid, its
# parameters, the segment check and the pictures come from the SDK's strata::grid; plugin.cpp is
# the glue.
strata_add_core(grid_astar
  SOURCES astar.cpp smoothing.cpp grid_planner.cpp
  LIBRARIES strata::grid)

strata_add_plugin(grid_astar SOURCES plugin.cpp LIBRARIES strata_grid_astar_core)
