# colored_2d_map: the core on synthetic scans at known poses and a ray-cast room, and the plugin
# glue through the test harness (no plugin library loaded, no data): a unit test.
strata_add_test(test_colored_2d_map
  SOURCES test_colored_2d_map.cpp ${PROJECT_SOURCE_DIR}/plugins/colored_2d_map/plugin.cpp
  LIBRARIES strata_colored_2d_map_core strata::framework
  LABELS unit)

# The simulated campus through the `strata` command (true poses, and network_slam's; grid_astar
# on the grid), scored against sim_world's true occupancy (its core is linked for the ground
# truth only).
if(TARGET strata AND TARGET strata_sim_world AND TARGET strata_virtual_scans
   AND TARGET strata_network_slam AND TARGET strata_grid_astar AND TARGET strata_sim_world_core)
  strata_add_test(test_colored_2d_map_campus
    SOURCES test_campus.cpp
    LIBRARIES strata_sim_world_core strata::framework mrpt::maps mrpt::io mrpt::serialization
    LABELS system)
  add_dependencies(test_colored_2d_map_campus strata strata_sim_world strata_virtual_scans
                   strata_network_slam strata_grid_astar strata_colored_2d_map)
endif()
