# System tests: a shipped pipeline end to end, its outputs checked against the simulated world's
# ground truth (plugins/sim_world's core gives the true geometry).
if(TARGET strata_sim_world_core AND TARGET strata_colored_2d_map AND TARGET strata_grid_astar
   AND TARGET strata_virtual_scans AND TARGET strata_network_slam AND TARGET strata_rawlog_source)
  strata_add_test(test_urban_system SOURCES test_urban_system.cpp
    LIBRARIES strata_sim_world_core strata::framework LABELS integration
    PROPERTIES TIMEOUT 900 FIXTURES_REQUIRED generated_rawlogs)
  add_dependencies(test_urban_system strata strata_colored_2d_map strata_grid_astar
    strata_virtual_scans strata_network_slam strata_rawlog_source)
  if(TARGET strata_ompl_planner)
    add_dependencies(test_urban_system strata_ompl_planner)
    target_compile_definitions(test_urban_system PRIVATE STRATA_HAVE_OMPL_PLANNER=1)
  endif()
endif()
