# layered_contours benchmark: the simulated office against the paper's 100 ms per active-contour
# update and the 10 cm goal of the control points' distance to the true boundary.
if(TARGET strata_layered_contours_core AND TARGET strata_sim_world_core)
  add_executable(bench_layered_contours bench_layered_contours.cpp
                 ${PROJECT_SOURCE_DIR}/plugins/layered_contours/plugin.cpp
                 ${PROJECT_SOURCE_DIR}/plugins/layered_contours/contour_params.cpp)
  target_include_directories(bench_layered_contours PRIVATE
                             ${PROJECT_SOURCE_DIR}/tests/plugins/layered_contours)
  target_link_libraries(bench_layered_contours PRIVATE strata_layered_contours_core
                        strata_sim_world_core strata::framework opencv_imgcodecs)
  target_compile_definitions(bench_layered_contours PRIVATE
    STRATA_LC_OFFICE_WORLD="${PROJECT_SOURCE_DIR}/datasets/worlds/office.world")
endif()
