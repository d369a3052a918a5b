# Configured by the test sdk.plugin_links_other_core_refused, which expects it to fail: a plugin
# (or a core) that names another plugin's private core in LIBRARIES stops the configuration.
# WHICH picks strata_add_plugin or strata_add_core.
cmake_minimum_required(VERSION 3.16)
project(other_core_refused LANGUAGES NONE)
include(${STRATA_PLUGIN_CMAKE})
if(WHICH STREQUAL "core")
  strata_add_core(my_planner SOURCES my_planner.cpp LIBRARIES strata_grid_astar_core)
else()
  strata_add_plugin(my_planner SOURCES plugin.cpp LIBRARIES strata_my_planner_core
                    strata_grid_astar_core)
endif()
message(STATUS "configured (the helper did not refuse the other plugin's core)")
