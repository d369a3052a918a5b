# The core, and the plugin glue compiled in (no plugin library loaded): a unit test.
strata_add_test(test_grid_astar
  SOURCES test_grid_astar.cpp test_cost_grid_map.cpp ${PROJECT_SOURCE_DIR}/plugins/grid_astar/plugin.cpp
  LIBRARIES strata_grid_astar_core strata::framework
  LABELS unit)

# Both plugin libraries loaded through the registry, the mapper's product feeding the planner.
strata_add_test(test_grid_pipeline
  SOURCES test_grid_pipeline.cpp
  LIBRARIES strata::framework mrpt::maps
  LABELS integration)
if(TARGET strata_occupancy_grid_2d)
  add_dependencies(test_grid_pipeline strata_grid_astar strata_occupancy_grid_2d)
endif()

# A real map from Debian's mrpt-common (always installed by the project's setup).
strata_add_test(test_grid_astar_data
  SOURCES test_grid_astar_data.cpp ${PROJECT_SOURCE_DIR}/plugins/grid_astar/plugin.cpp
  LIBRARIES strata_grid_astar_core strata::framework
  LABELS system)
