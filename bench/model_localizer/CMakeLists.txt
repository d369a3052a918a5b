# model_localizer on the simulated office's 140 test positions against the indoor paper's
# Table I (the anchor): needs the sim_world core (true model and textures) and the rawlog
# reader; uses the omnistereo_points core for the stereo points when it is built.
if(TARGET strata_sim_world_core AND TARGET strata_rawlog_source_core)
  add_executable(bench_model_localizer bench_model_localizer.cpp
    ${PROJECT_SOURCE_DIR}/tests/plugins/model_localizer/office_model.cpp
    ${PROJECT_SOURCE_DIR}/plugins/model_localizer/plugin.cpp)
  target_include_directories(bench_model_localizer PRIVATE
    ${PROJECT_SOURCE_DIR}/tests/plugins/model_localizer)
  target_link_libraries(bench_model_localizer PRIVATE strata_model_localizer_core
    strata_sim_world_core strata_rawlog_source_core strata::framework)
  if(TARGET strata_omnistereo_points_core)
    target_link_libraries(bench_model_localizer PRIVATE strata_omnistereo_points_core)
    target_compile_definitions(bench_model_localizer PRIVATE BENCH_HAVE_OMNISTEREO_POINTS=1)
  endif()
  target_compile_definitions(bench_model_localizer PRIVATE
    BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
else()
  message(STATUS "bench_model_localizer: sim_world or rawlog_source missing, benchmark not built")
endif()
