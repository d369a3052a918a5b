# libFuzzer targets, one per parser (tests/fuzz/README.md). Built only with STRATA_BUILD_FUZZ=ON
# in a clang build folder; every library of that build is instrumented for coverage, ASan and
# UBSan (top-level CMakeLists.txt). ctest runs each target for a short fixed budget on its seed
# corpus and its regression inputs (label `fuzz`).
find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)
find_package(GTest REQUIRED)

# In a sanitizer build folder (STRATA_SANITIZE=ON too, as CI has it) only the libraries the
# targets call get libFuzzer's coverage (and line tables for the findings' stack traces).
if(STRATA_SANITIZE)
  foreach(lib strata_framework strata_rosmsg strata_carmen_source_core strata_rawlog_source_core
              strata_scan_import_core strata_sim_world_core strata_ros1_core strata_mcap_core)
    if(TARGET ${lib})
      target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link -gline-tables-only)
    endif()
  endforeach()
endif()

set(STRATA_FUZZ_SEEDS ${CMAKE_CURRENT_BINARY_DIR}/seeds)
set(STRATA_FUZZ_SECONDS 15 CACHE STRING "Seconds each fuzz target runs under ctest")

# The seed corpora, generated into the build folder (tests/fuzz/make_seeds.cpp).
add_executable(strata_fuzz_seeds make_seeds.cpp)
target_link_libraries(strata_fuzz_seeds PRIVATE strata::framework mrpt::obs mrpt::maps
  mrpt::serialization mrpt::io ZLIB::ZLIB BZip2::BZip2 GTest::gtest)
target_include_directories(strata_fuzz_seeds PRIVATE
  ${PROJECT_SOURCE_DIR}/tests/plugins/carmen_source
  ${PROJECT_SOURCE_DIR}/tests/plugins/rawlog_source
  ${PROJECT_SOURCE_DIR}/tests/plugins/scan_import)
add_test(NAME fuzz.seeds COMMAND strata_fuzz_seeds ${PROJECT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/../shared/datasets /usr/share/mrpt/datasets ${STRATA_FUZZ_SEEDS})
set_tests_properties(fuzz.seeds PROPERTIES FIXTURES_SETUP fuzz_seeds LABELS fuzz)
add_custom_target(strata_fuzz DEPENDS strata_fuzz_seeds)

# strata_add_fuzz(<corpus name> SOURCES <files...> LIBRARIES <targets...>
#                 [SEEDS <seed dir> FIXTURE <ctest fixture making it>])
# Builds fuzz_<corpus name> and its ctest run (tests/fuzz/run_fuzz.sh); the seeds are
# ${STRATA_FUZZ_SEEDS}/<corpus name> (fixture fuzz_seeds) unless SEEDS says otherwise.
function(strata_add_fuzz corpus)
  cmake_parse_arguments(ARG "" "SEEDS;FIXTURE" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_SEEDS)
    set(ARG_SEEDS ${STRATA_FUZZ_SEEDS}/${corpus})
    set(ARG_FIXTURE fuzz_seeds)
  endif()
  set(target fuzz_${corpus})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBRARIES})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(strata_fuzz ${target})
  add_test(NAME fuzz.${corpus}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:${target}>
            ${ARG_SEEDS} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${corpus}
            ${CMAKE_CURRENT_BINARY_DIR}/runs/${corpus} -max_total_time=${STRATA_FUZZ_SECONDS})
  set_tests_properties(fuzz.${corpus} PROPERTIES FIXTURES_REQUIRED ${ARG_FIXTURE} LABELS fuzz
    TIMEOUT 300)
endfunction()

strata_add_fuzz(config SOURCES fuzz_config.cpp LIBRARIES strata::framework)
target_include_directories(fuzz_config PRIVATE ${PROJECT_SOURCE_DIR}/framework/src)
strata_add_fuzz(tum SOURCES fuzz_tum.cpp LIBRARIES strata::framework)
strata_add_fuzz(relations SOURCES fuzz_relations.cpp LIBRARIES strata::framework)
if(TARGET strata_carmen_source_core)
  strata_add_fuzz(carmen SOURCES fuzz_carmen.cpp LIBRARIES strata_carmen_source_core)
endif()
if(TARGET strata_rawlog_source_core)
  strata_add_fuzz(rawlog SOURCES fuzz_rawlog.cpp throwing_new.cpp
    LIBRARIES strata_rawlog_source_core)
endif()
if(TARGET strata_scan_import_core)
  foreach(corpus uos_scan uos_pose uos_frames xyz pcd ply)
    strata_add_fuzz(${corpus} SOURCES fuzz_${corpus}.cpp LIBRARIES strata_scan_import_core)
  endforeach()
endif()
if(TARGET strata_sim_world_core)
  strata_add_fuzz(world SOURCES fuzz_world.cpp LIBRARIES strata_sim_world_core)
endif()

# The recording containers, on the memory buffer (recording_target.h); their seeds are written
# by the containers' own sinks (recording_seeds.h), plus cut slices of the generated worlds' bags.
if(TARGET strata_ros1_core)
  add_executable(strata_fuzz_bag_seeds make_bag_seeds.cpp)
  target_link_libraries(strata_fuzz_bag_seeds PRIVATE strata_ros1_core)
  add_dependencies(strata_fuzz strata_fuzz_bag_seeds)
  add_test(NAME fuzz.bag_seeds COMMAND strata_fuzz_bag_seeds
    ${PROJECT_SOURCE_DIR}/datasets/worlds/generated ${CMAKE_CURRENT_BINARY_DIR}/seeds_bag)
  set_tests_properties(fuzz.bag_seeds PROPERTIES FIXTURES_SETUP fuzz_bag_seeds LABELS fuzz)
  strata_add_fuzz(bag SOURCES fuzz_bag.cpp LIBRARIES strata_ros1_core
    SEEDS ${CMAKE_CURRENT_BINARY_DIR}/seeds_bag FIXTURE fuzz_bag_seeds)
endif()
if(TARGET strata_mcap_core)
  add_executable(strata_fuzz_mcap_seeds make_mcap_seeds.cpp)
  target_link_libraries(strata_fuzz_mcap_seeds PRIVATE strata_mcap_core)
  add_dependencies(strata_fuzz strata_fuzz_mcap_seeds)
  add_test(NAME fuzz.mcap_seeds COMMAND strata_fuzz_mcap_seeds
    ${CMAKE_CURRENT_BINARY_DIR}/seeds_mcap)
  set_tests_properties(fuzz.mcap_seeds PROPERTIES FIXTURES_SETUP fuzz_mcap_seeds LABELS fuzz)
  strata_add_fuzz(mcap SOURCES fuzz_mcap.cpp LIBRARIES strata_mcap_core
    SEEDS ${CMAKE_CURRENT_BINARY_DIR}/seeds_mcap FIXTURE fuzz_mcap_seeds)
endif()
