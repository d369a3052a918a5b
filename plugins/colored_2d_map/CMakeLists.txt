# colored_2d_map: the urban paper's Colored 2D map (paper 001, Sec. III and IV, Fig. 8) and the
# grid map made from its obstacle points. The core knows nothing of plugins; plugin.cpp is the
# glue. It reuses grid_astar's cell classes, inflation and picture and occupancy_grid_2d's
# .gridmap.gz writer.
strata_add_core(colored_2d_map
  SOURCES colored_map.cpp obstacle_grid.cpp map_render.cpp
  LIBRARIES strata_grid_astar_core mrpt::maps mrpt::obs mrpt::img strata::framework)
target_compile_options(strata_colored_2d_map_core PRIVATE -Wall -Wextra)

strata_add_plugin(colored_2d_map SOURCES plugin.cpp
  LIBRARIES strata_colored_2d_map_core strata_grid_astar_core strata_occupancy_grid_2d_core)
target_compile_options(strata_colored_2d_map PRIVATE -Wall -Wextra)
