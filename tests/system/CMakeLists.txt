# System tests: a shipped pipeline end to end, its outputs checked against the simulated world's
# ground truth (plugins/sim_world's core gives the true geometry).
set(strata_urban_plugins colored_2d_map grid_astar ompl_planner virtual_scans network_slam
    rawlog_source)
set(strata_urban_ready TRUE)
foreach(p strata_sim_world_core ${strata_urban_plugins})
  if(NOT TARGET ${p} AND NOT TARGET strata_${p})
    set(strata_urban_ready FALSE)
  endif()
endforeach()
if(strata_urban_ready)
  strata_add_test(test_urban_system SOURCES test_urban_system.cpp
    LIBRARIES strata_sim_world_core strata::framework LABELS integration
    PROPERTIES TIMEOUT 900 FIXTURES_REQUIRED generated_rawlogs)
  list(TRANSFORM strata_urban_plugins PREPEND strata_)
  add_dependencies(test_urban_system strata ${strata_urban_plugins})
endif()
