# Unit tests of the core and the plugin glue (no plugin library loaded, no data files).
strata_add_test(test_layered_contours
  SOURCES test_layered_contours.cpp ${PROJECT_SOURCE_DIR}/plugins/layered_contours/plugin.cpp
    ${PROJECT_SOURCE_DIR}/plugins/layered_contours/contour_params.cpp
  LIBRARIES strata_layered_contours_core strata::framework opencv_imgcodecs mrpt::maps
  LABELS unit)

# The simulated office against its true occupancy (needs the world file and the simulator core).
if(TARGET strata_sim_world_core)
  strata_add_test(test_layered_contours_office
    SOURCES test_layered_contours_office.cpp
    LIBRARIES strata_layered_contours_core strata_sim_world_core strata::framework
    LABELS integration)
  target_compile_definitions(test_layered_contours_office PRIVATE
    STRATA_WORLDS_DIR="${PROJECT_SOURCE_DIR}/datasets/worlds")
  # With occupancy_grid_2d built: also the LRF grid as the pipeline makes it.
  if(TARGET strata_occupancy_grid_2d_core)
    target_link_libraries(test_layered_contours_office PRIVATE strata_occupancy_grid_2d_core)
    target_compile_definitions(test_layered_contours_office PRIVATE STRATA_LC_WITH_GRID_BUILDER)
  endif()
endif()

# The pipeline through the host (needs the simulator, the stereo points, the voxel map and the
# grid plugins): one run of the simulated office, about 15 s.
if(TARGET strata_sim_world AND TARGET strata_omnistereo_points AND TARGET strata_voxel_map
   AND TARGET strata_occupancy_grid_2d)
  strata_add_test(test_layered_contours_pipeline
    SOURCES test_layered_contours_pipeline.cpp
    LIBRARIES strata_layered_contours_core strata_sim_world_core strata::framework
    LABELS system)
  target_compile_definitions(test_layered_contours_pipeline PRIVATE
    STRATA_WORLDS_DIR="${PROJECT_SOURCE_DIR}/datasets/worlds")
  add_dependencies(test_layered_contours_pipeline strata strata_sim_world strata_omnistereo_points
                   strata_voxel_map strata_occupancy_grid_2d strata_layered_contours)
endif()
