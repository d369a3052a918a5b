# Unit tests of the core and of the plugin through the harness (synthetic room, no data).
strata_add_test(test_model_localizer
  SOURCES test_model_localizer.cpp ${PROJECT_SOURCE_DIR}/plugins/model_localizer/plugin.cpp
  LIBRARIES strata_model_localizer_core strata::framework
  LABELS unit)
target_compile_options(test_model_localizer PRIVATE -Wall -Wextra)

# The simulated office (datasets/worlds/office.world) with a model from the world's true
# quads; the test frames are simulated in process.
strata_add_test(test_model_localizer_office
  SOURCES test_model_localizer_office.cpp office_model.cpp
          ${PROJECT_SOURCE_DIR}/plugins/model_localizer/plugin.cpp
  LIBRARIES strata_model_localizer_core strata_sim_world_core strata::framework
  LABELS integration)
target_compile_options(test_model_localizer_office PRIVATE -Wall -Wextra)
