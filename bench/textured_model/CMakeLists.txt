if(NOT TARGET strata_textured_model_core OR NOT TARGET strata_sim_world_core)
  return()
endif()
add_executable(bench_textured_model bench_textured_model.cpp)
target_link_libraries(bench_textured_model PRIVATE strata_textured_model_core strata_sim_world_core)
target_include_directories(bench_textured_model PRIVATE
  ${PROJECT_SOURCE_DIR}/tests/plugins/textured_model)
target_compile_definitions(bench_textured_model PRIVATE STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
