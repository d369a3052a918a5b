# ompl_planner: the urban navigator's planner ([urban] Sec. III.B and IV.B) through OMPL 1.5's
# sampling planners, on strata::grid's CostGrid (grid_astar's classification, safe and avoid
# zones and collision re-check). The core knows nothing of plugins; plugin.cpp is the glue.
find_package(ompl QUIET)
if(NOT ompl_FOUND AND NOT OMPL_FOUND)
  message(STATUS "ompl_planner: OMPL not found (Debian: libompl-dev), plugin not built")
  return()
endif()

# libompl alone: Debian's omplConfig.cmake also lists the boost development symlinks (not
# installed with libompl-dev's dependencies) and "ode"; libompl.so carries its own DT_NEEDED.
find_library(STRATA_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIRS} NO_DEFAULT_PATH)
if(NOT STRATA_OMPL_LIBRARY OR NOT OMPL_INCLUDE_DIR)
  message(STATUS "ompl_planner: libompl or its headers not found, plugin not built")
  return()
endif()

strata_add_core(ompl_planner
  SOURCES grid_space.cpp sampling_planner.cpp
  LIBRARIES strata::grid ${STRATA_OMPL_LIBRARY})
# OMPL's headers (only its own folder, not /usr/include) as system headers: -Wextra is about ours.
target_include_directories(strata_ompl_planner_core SYSTEM PUBLIC ${OMPL_INCLUDE_DIR})

strata_add_plugin(ompl_planner SOURCES plugin.cpp LIBRARIES strata_ompl_planner_core)
