# voxel_map: the indoor paper's Bayesian 3D obstacle map (Sec. III, Fig. 3, eqs. 1-2) from the
# omnidirectional stereo points and the LRF, with two backends (our blocked hash grid, OctoMap's
# OcTree); writes .bt / .ot / .3Dscene and publishes the obstacle voxel centres. The core knows
# nothing of plugins; plugin.cpp is the glue.
find_package(octomap REQUIRED)

strata_add_core(voxel_map
  SOURCES labeling.cpp walk_kernels.cpp voxel_store.cpp observations.cpp voxel_mapper.cpp map_io.cpp
          map_params.cpp
  LIBRARIES strata::framework mrpt::maps mrpt::obs mrpt::opengl mrpt::io mrpt::serialization
            mrpt::img ${OCTOMAP_LIBRARIES})
target_include_directories(strata_voxel_map_core SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})

strata_add_plugin(voxel_map SOURCES plugin.cpp LIBRARIES strata_voxel_map_core)
