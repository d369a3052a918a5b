# A plugin written outside the tree, built against the *installed* SDK (find_package(strata)) and
# run by the installed `strata` through STRATA_PLUGIN_PATH.
add_test(NAME sdk.out_of_tree_plugin
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_sdk_test.sh
          ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/pose_logger
          ${CMAKE_CURRENT_BINARY_DIR}/work ${STRATA_FIXTURE_DIR}/noop)
set_tests_properties(sdk.out_of_tree_plugin PROPERTIES LABELS system TIMEOUT 600)

# A planner written outside the tree against the installed SDK (strata::framework + strata::grid)
# on colored_2d_map's grid product in the simulated campus pipeline, beside grid_astar.
if("sim_world" IN_LIST strata_built_plugins AND "virtual_scans" IN_LIST strata_built_plugins
   AND "colored_2d_map" IN_LIST strata_built_plugins AND "grid_astar" IN_LIST strata_built_plugins)
  add_test(NAME sdk.out_of_tree_planner
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_sdk_planner_test.sh
            ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/wavefront_planner
            ${CMAKE_CURRENT_BINARY_DIR}/work_planner ${PROJECT_SOURCE_DIR}/datasets/worlds/campus.world)
  set_tests_properties(sdk.out_of_tree_planner PROPERTIES LABELS system TIMEOUT 600)
endif()

# The CMake helpers refuse a plugin or a core that links another plugin's private core.
foreach(which plugin core)
  if(NOT STRATA_TESTS STREQUAL "all")  # unit tests: not in a build of the system tests only
    break()
  endif()
  add_test(NAME sdk.${which}_links_other_core_refused
    COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/other_core_refused
            -B ${CMAKE_CURRENT_BINARY_DIR}/other_core_refused_${which} -DWHICH=${which}
            -DSTRATA_PLUGIN_CMAKE=${PROJECT_SOURCE_DIR}/cmake/StrataPlugin.cmake)
  set_tests_properties(sdk.${which}_links_other_core_refused PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "strata_add_${which}\\(my_planner\\): LIBRARIES names[ \n]+strata_grid_astar_core"
    FAIL_REGULAR_EXPRESSION "did not refuse")
endforeach()
