# The ompl_planner core and its plugin glue compiled in (no plugin library loaded), with
# grid_astar's core for the A* reference: a unit test.
if(NOT TARGET strata_ompl_planner_core)
  return()
endif()
if(TARGET strata_grid_astar_core)
  strata_add_test(test_ompl_planner
    SOURCES test_ompl_planner.cpp ${PROJECT_SOURCE_DIR}/plugins/ompl_planner/plugin.cpp
    LIBRARIES strata_ompl_planner_core strata_grid_astar_core strata::framework
    LABELS unit)
endif()

# The plugin library as the host loads it (manifest, schema, factory), planning on a product.
strata_add_test(test_ompl_planner_library
  SOURCES test_ompl_planner_library.cpp
  LIBRARIES strata::framework mrpt::maps
  LABELS integration)
add_dependencies(test_ompl_planner_library strata_ompl_planner)
