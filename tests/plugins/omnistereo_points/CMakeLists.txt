# omnistereo_points: the cores and the plugin glue on synthetic pairs with analytic answers (no
# data, no plugin library): a unit test.
strata_add_test(test_omnistereo_points
  SOURCES synthetic_pair.cpp test_triangulation.cpp test_disparity.cpp test_output.cpp
          test_plugin.cpp ${PROJECT_SOURCE_DIR}/plugins/omnistereo_points/plugin.cpp
  LIBRARIES strata_omnistereo_points_core strata::framework
  LABELS unit)
target_include_directories(test_omnistereo_points PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Against the simulator's ground truth on the office world (the simulator's core renders the
# pairs with per-pixel true range; skipped from the build when plugins/sim_world is not built).
if(TARGET strata_sim_world_core)
  strata_add_test(test_omnistereo_points_office
    SOURCES test_office.cpp ${PROJECT_SOURCE_DIR}/plugins/omnistereo_points/plugin.cpp
    LIBRARIES strata_omnistereo_points_core strata_sim_world_core strata::framework
    LABELS integration)
  target_compile_definitions(test_omnistereo_points_office PRIVATE
    STRATA_WORLDS_DIR="${PROJECT_SOURCE_DIR}/datasets/worlds")
endif()

# Through the `strata` command with the simulator's source plugin (both plugin libraries loaded
# by the host).
if(TARGET strata AND TARGET strata_sim_world AND TARGET strata_rawlog_writer)
  strata_add_test(test_omnistereo_points_pipeline
    SOURCES test_pipeline.cpp
    LIBRARIES strata_omnistereo_points_core strata::framework
    LABELS integration)
  target_compile_definitions(test_omnistereo_points_pipeline PRIVATE
    STRATA_WORLDS_DIR="${PROJECT_SOURCE_DIR}/datasets/worlds")
  add_dependencies(test_omnistereo_points_pipeline strata strata_omnistereo_points
                   strata_sim_world strata_rawlog_writer)
endif()
