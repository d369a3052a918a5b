# strata::grid: the vocabulary of planning and mapping on 2D grids (SDK component, installed):
# cell classes, the cost grid with its safe and avoid zones and parameters, the distance
# transform, the segment and endpoint checks, plan pictures and legends, and the grid files the
# field reads (.gridmap.gz, ROS map_server PGM + YAML, PNG). Every plugin on grids links it
# (grid_astar, ompl_planner, colored_2d_map, occupancy_grid_2d), so none needs another plugin's
# core. Consumers: find_package(strata COMPONENTS grid).
file(GLOB strata_grid_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(strata_grid SHARED ${strata_grid_sources})
add_library(strata::grid ALIAS strata_grid)
set_target_properties(strata_grid PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME grid)
target_include_directories(strata_grid
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(strata_grid PUBLIC strata::framework mrpt::maps mrpt::img
  PRIVATE mrpt::io mrpt::serialization)
strata_target_warnings(strata_grid PEDANTIC)

install(TARGETS strata_grid EXPORT strataTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/strata DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
