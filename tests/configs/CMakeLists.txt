# Every shipped config in configs/ is run end to end, and its `; expect` lines are checked.
strata_add_test(test_shipped_configs SOURCES test_shipped_configs.cpp
  LIBRARIES strata::framework LABELS system
  PROPERTIES TIMEOUT 900 FIXTURES_REQUIRED generated_rawlogs)
add_dependencies(test_shipped_configs strata)

# Shipped configs read the simulated rawlogs that datasets/worlds/generate_rawlogs.sh writes
# (never committed): generated once before them, kept while up to date.
add_test(NAME datasets.generate_rawlogs
  COMMAND sh ${PROJECT_SOURCE_DIR}/datasets/worlds/generate_rawlogs.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR}/datasets/worlds/generated)
set_tests_properties(datasets.generate_rawlogs PROPERTIES
  LABELS system FIXTURES_SETUP generated_rawlogs TIMEOUT 900)

# The generated config reference must match the schemas (only meaningful with every plugin).
if(STRATA_PLUGINS STREQUAL "all" AND STRATA_TESTS STREQUAL "all")
  add_test(NAME docs.config_reference_is_current
    COMMAND ${CMAKE_COMMAND} -DSTRATA=$<TARGET_FILE:strata>
            -DEXPECTED=${PROJECT_SOURCE_DIR}/docs/config-reference.md
            -DACTUAL=${CMAKE_CURRENT_BINARY_DIR}/config-reference.md
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_config_reference.cmake)
  set_tests_properties(docs.config_reference_is_current PROPERTIES LABELS integration)
endif()
