# Unit tests of the core and of the plugin through the harness (synthetic room, no data).
strata_add_test(test_model_localizer
  SOURCES test_model_localizer.cpp ${PROJECT_SOURCE_DIR}/plugins/model_localizer/plugin.cpp
  LIBRARIES strata_model_localizer_core strata::framework
  LABELS unit)

if(NOT TARGET strata_sim_world_core)
  message(STATUS "model_localizer office tests: plugins/sim_world is not built, tests left out")
  return()
endif()

# The simulated office (datasets/worlds/office.world) with a model from the world's true
# quads (office_model.h); the test frames are simulated in process.
strata_add_test(test_model_localizer_office
  SOURCES test_model_localizer_office.cpp office_model.cpp
          ${PROJECT_SOURCE_DIR}/plugins/model_localizer/plugin.cpp
  LIBRARIES strata_model_localizer_core strata_sim_world_core strata::framework
  LABELS integration SYSTEM_CASES OfficeTable1.*)

# Frames of the generated office test rawlog (ctest fixture generated_rawlogs), read by the
# rawlog_source core as the host reads them.
if(TARGET strata_rawlog_source_core)
  strata_add_test(test_model_localizer_rawlog
    SOURCES test_model_localizer_rawlog.cpp office_model.cpp
            ${PROJECT_SOURCE_DIR}/plugins/model_localizer/plugin.cpp
    LIBRARIES strata_model_localizer_core strata_sim_world_core strata_rawlog_source_core
              strata::framework
    LABELS system
    PROPERTIES FIXTURES_REQUIRED generated_rawlogs)
endif()
