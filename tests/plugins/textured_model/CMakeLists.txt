# The core and the plugin glue compiled in (no plugin library loaded), synthetic scenes only.
if(NOT TARGET strata_textured_model_core)
  return()
endif()
strata_add_test(test_textured_model
  SOURCES test_textured_model.cpp ${PROJECT_SOURCE_DIR}/plugins/textured_model/plugin.cpp
  LIBRARIES strata_textured_model_core strata::framework mrpt::obs
  LABELS unit)

# Textures extracted from the simulator's panoramas of datasets/worlds/office.world against
# the world's own surface colours, and the model's render against the simulator's view.
if(TARGET strata_sim_world_core)
  strata_add_test(test_textured_model_office
    SOURCES test_textured_model_office.cpp
    LIBRARIES strata_textured_model_core strata_sim_world_core strata::framework
    LABELS integration)
endif()
