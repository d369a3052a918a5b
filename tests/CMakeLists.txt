find_package(GTest REQUIRED)
include(GoogleTest)

# Folders tests look in. Tests needing ../shared/datasets skip with a message when it is absent.
set(STRATA_SHARED_DATASETS ${PROJECT_SOURCE_DIR}/../shared/datasets)
set(STRATA_MRPT_DATASETS /usr/share/mrpt/datasets)
# Fake and broken plugin libraries (tests/fixtures), one folder each.
set(STRATA_FIXTURE_DIR ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
# Which tests this build folder builds and registers: `all`, or `system` only, as CI's Release
# build does (scripts/run_tests.sh): there every other test is built and run by the sanitizer
# build alone, so that each test is compiled and run once in CI.
set(STRATA_TESTS "all" CACHE STRING "Tests to build and register: 'all' or 'system'")
set_property(CACHE STRATA_TESTS PROPERTY STRINGS all system)
if(NOT STRATA_TESTS MATCHES "^(all|system)$")
  message(FATAL_ERROR "STRATA_TESTS is '${STRATA_TESTS}': expected 'all' or 'system'")
endif()

# strata_add_test(<name> SOURCES <files...> [LIBRARIES <targets...>] [LABELS <labels...>]
#                 [PROPERTIES <ctest properties of every test case...>]
#                 [SYSTEM_CASES <gtest patterns...>])
# One label per test: `unit` for tests that need no plugin libraries and no data (the flag SDK
# marks the framework's own), `system` for the long end-to-end runs of whole pipelines or whole
# data sets, `integration` else. SYSTEM_CASES names such long cases of an executable whose other
# cases are unit or integration tests: they get the label `system`. (One label only: a list
# value inside gtest_discover_tests' PROPERTIES is split into separate properties.) CI runs
# everything in the Release build, and everything but `system` again under ASan + UBSan (target
# strata_sanitized_tests, `ctest -LE system`); with STRATA_TESTS=system a build folder builds
# and registers only the `system` tests and cases (the others stay targets outside `all`).
function(strata_add_test name)
  cmake_parse_arguments(ARG "SDK" "" "SOURCES;LIBRARIES;LABELS;PROPERTIES;SYSTEM_CASES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  strata_target_warnings(${name})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main ${ARG_LIBRARIES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${name} PRIVATE
    STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STRATA_BINARY_DIR="${PROJECT_BINARY_DIR}"
    STRATA_SHARED_DATASETS="${STRATA_SHARED_DATASETS}"
    STRATA_MRPT_DATASETS="${STRATA_MRPT_DATASETS}"
    STRATA_CLI="$<TARGET_FILE:strata>"
    STRATA_FIXTURE_DIR="${STRATA_FIXTURE_DIR}")
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  # A sanitizer build leaves the long system tests to the Release build: strata_sanitized_tests
  # does not build them, so they are not registered with ctest either (no _NOT_BUILT entries).
  if(STRATA_SANITIZE AND "system" IN_LIST ARG_LABELS)
    return()
  endif()
  if(STRATA_TESTS STREQUAL "system" AND NOT "system" IN_LIST ARG_LABELS)
    if(ARG_SYSTEM_CASES)
      list(JOIN ARG_SYSTEM_CASES ":" system_cases)
      gtest_discover_tests(${name} TEST_FILTER "${system_cases}"
        PROPERTIES LABELS system ${ARG_PROPERTIES} DISCOVERY_TIMEOUT 60)
    else()
      set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL TRUE)
    endif()
    return()
  endif()
  if(ARG_SYSTEM_CASES)
    # Two discoveries of one executable: the other cases, and (not in a sanitizer build) the
    # system cases with the label `system`.
    list(JOIN ARG_SYSTEM_CASES ":" system_cases)
    gtest_discover_tests(${name} TEST_FILTER "-${system_cases}"
      PROPERTIES LABELS "${ARG_LABELS}" ${ARG_PROPERTIES} DISCOVERY_TIMEOUT 60)
    if(NOT STRATA_SANITIZE)
      gtest_discover_tests(${name} TEST_FILTER "${system_cases}"
        PROPERTIES LABELS system ${ARG_PROPERTIES} DISCOVERY_TIMEOUT 60)
    endif()
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" ${ARG_PROPERTIES}
      DISCOVERY_TIMEOUT 60)
  endif()
  if("unit" IN_LIST ARG_LABELS)
    set_property(GLOBAL APPEND PROPERTY STRATA_UNIT_TESTS ${name})
  endif()
  if(ARG_SDK)
    set_property(GLOBAL APPEND PROPERTY STRATA_SDK_UNIT_TESTS ${name})
  endif()
  if(NOT "system" IN_LIST ARG_LABELS)
    set_property(GLOBAL APPEND PROPERTY STRATA_SANITIZED_TESTS ${name})
  endif()
endfunction()

# Every folder below tests/framework, tests/plugins/*, tests/cli, ... with a CMakeLists.txt.
file(GLOB strata_test_dirs LIST_DIRECTORIES true
  ${CMAKE_CURRENT_SOURCE_DIR}/framework ${CMAKE_CURRENT_SOURCE_DIR}/cli
  ${CMAKE_CURRENT_SOURCE_DIR}/fixtures ${CMAKE_CURRENT_SOURCE_DIR}/sdk
  ${CMAKE_CURRENT_SOURCE_DIR}/configs ${CMAKE_CURRENT_SOURCE_DIR}/system
  ${CMAKE_CURRENT_SOURCE_DIR}/docs
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/campaign
  ${CMAKE_CURRENT_SOURCE_DIR}/plugins/*)
list(SORT strata_test_dirs)
foreach(dir ${strata_test_dirs})
  get_filename_component(parent ${dir} DIRECTORY)
  get_filename_component(name ${dir} NAME)
  # Tests of a plugin that is not built are left out.
  if(parent STREQUAL "${CMAKE_CURRENT_SOURCE_DIR}/plugins" AND NOT name IN_LIST strata_built_plugins)
    continue()
  endif()
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Everything the `unit` label needs, for the sanitizer job.
get_property(strata_unit_tests GLOBAL PROPERTY STRATA_UNIT_TESTS)
add_custom_target(strata_unit_tests DEPENDS ${strata_unit_tests})
get_property(strata_sdk_unit_tests GLOBAL PROPERTY STRATA_SDK_UNIT_TESTS)
add_custom_target(strata_sdk_unit_tests DEPENDS ${strata_sdk_unit_tests})
# Everything `ctest -LE system` runs: the tests, the command, the fixtures and every plugin
# library (the config reference test loads them all).
get_property(strata_sanitized_tests GLOBAL PROPERTY STRATA_SANITIZED_TESTS)
set(strata_plugin_libraries)
foreach(p ${strata_built_plugins})
  if(TARGET strata_${p})
    list(APPEND strata_plugin_libraries strata_${p})
  endif()
endforeach()
add_custom_target(strata_sanitized_tests
  DEPENDS ${strata_sanitized_tests} strata strata_fixtures ${strata_plugin_libraries})
