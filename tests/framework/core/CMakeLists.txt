find_package(nlohmann_json REQUIRED)
strata_add_test(test_framework_core
  SOURCES test_params.cpp test_param_binding.cpp test_config.cpp test_products_outputs.cpp test_trajectory.cpp
    test_file_source.cpp test_cell_key.cpp test_utf8.cpp test_log.cpp
  LIBRARIES strata::framework nlohmann_json::nlohmann_json LABELS unit SDK)
# Internal host headers (config.h, text_util.h, json_file.h) are tested too.
target_include_directories(test_framework_core PRIVATE ${PROJECT_SOURCE_DIR}/framework/src)
