if(NOT TARGET strata_sim_world_core)
  return()
endif()
add_executable(bench_sim_world bench_sim_world.cpp)
target_link_libraries(bench_sim_world PRIVATE strata_sim_world_core mrpt::maps)
target_compile_definitions(bench_sim_world PRIVATE
  STRATA_WORLDS_DIR="${PROJECT_SOURCE_DIR}/datasets/worlds")
