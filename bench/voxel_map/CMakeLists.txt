# voxel_map benchmark: integrating the simulated office's stereo points (100 observations of the
# acquisition route) with our backend against OctoMap's own OcTree::insertPointCloud and MRPT's
# COccupancyGridMap3D::insertPointCloud, single thread, same points, with the classification
# agreement and the memory per mapped voxel. Needs the simulator's core for the data.
if(TARGET strata_sim_world_core AND TARGET strata_voxel_map_core)
  add_executable(bench_voxel_map bench_voxel_map.cpp
                 ${PROJECT_SOURCE_DIR}/tests/plugins/voxel_map/office_observations.cpp)
  target_include_directories(bench_voxel_map PRIVATE ${PROJECT_SOURCE_DIR}/tests/plugins/voxel_map)
  target_link_libraries(bench_voxel_map PRIVATE strata_voxel_map_core strata_sim_world_core
                        mrpt::maps)
  target_compile_definitions(bench_voxel_map PRIVATE
    STRATA_VM_OFFICE_WORLD="${PROJECT_SOURCE_DIR}/datasets/worlds/office.world")
endif()
