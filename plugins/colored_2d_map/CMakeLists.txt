# colored_2d_map: the urban paper's Colored 2D map ([urban] Sec. III and IV, Fig. 8) and the
# grid map made from its obstacle points. The core knows nothing of plugins; plugin.cpp is the
# glue. Cell classes, inflation, the zone picture and the .gridmap.gz writer come from the SDK's
# strata::grid.
strata_add_core(colored_2d_map
  SOURCES colored_map.cpp obstacle_grid.cpp map_render.cpp
  LIBRARIES strata::grid mrpt::maps mrpt::obs mrpt::img strata::framework)

strata_add_plugin(colored_2d_map SOURCES plugin.cpp LIBRARIES strata_colored_2d_map_core)
