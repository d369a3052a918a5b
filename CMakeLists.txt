cmake_minimum_required(VERSION 3.16)
project(strata VERSION 0.1.0 LANGUAGES CXX)

option(STRATA_BUILD_TESTS "Build the test suite" ON)
option(STRATA_BUILD_BENCH "Build the benchmarks" ON)
option(STRATA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STRATA_BUILD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; ASan + UBSan)" OFF)
set(STRATA_PLUGINS "all" CACHE STRING "Plugins to build: 'all', 'none' or a ;-list of folder names")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

if(STRATA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# A fuzz build instruments every library for libFuzzer's coverage and for ASan + UBSan; only the
# fuzz targets link libFuzzer's main (tests/fuzz). -O1 (after the build type's flags) keeps the
# clang build of the parsers short; line tables give the findings' stack traces.
if(STRATA_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "STRATA_BUILD_FUZZ needs clang's libFuzzer: configure a separate build "
                        "folder with -DCMAKE_CXX_COMPILER=clang++ (tests/fuzz/README.md)")
  endif()
  if(STRATA_SANITIZE)
    # CI's sanitizer folder (scripts/run_tests.sh): ASan + UBSan are on everywhere already;
    # libFuzzer's coverage goes only on the libraries the fuzz targets call
    # (tests/fuzz/CMakeLists.txt), so the other sanitized tests run without it.
  else()
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                        -fno-sanitize-recover=undefined -fno-omit-frame-pointer -O1
                        -gline-tables-only)
    add_link_options(-fsanitize=address,undefined)
  endif()
endif()

# Where the build tree puts plugin libraries; the host searches it first.
set(STRATA_BUILD_PLUGIN_DIR ${CMAKE_BINARY_DIR}/lib/strata/plugins)
set(STRATA_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/strata/plugins)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_package(mrpt-maps REQUIRED)
find_package(mrpt-slam REQUIRED)
find_package(mrpt-obs REQUIRED)
find_package(mrpt-poses REQUIRED)
find_package(mrpt-config REQUIRED)
find_package(mrpt-io REQUIRED)
find_package(mrpt-system REQUIRED)
find_package(mrpt-serialization REQUIRED)
find_package(mrpt-img REQUIRED)
find_package(Threads REQUIRED)

include(StrataPlugin)  # strata_target_warnings(), and the plugin helpers
add_subdirectory(framework)

# Every folder of plugins/ with a CMakeLists.txt is a plugin; adding one needs no edit here.
file(GLOB strata_plugin_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/plugins/*)
list(SORT strata_plugin_dirs)
foreach(dir ${strata_plugin_dirs})
  get_filename_component(plugin_name ${dir} NAME)
  if(NOT EXISTS ${dir}/CMakeLists.txt)
    continue()
  endif()
  if(STRATA_PLUGINS STREQUAL "all" OR plugin_name IN_LIST STRATA_PLUGINS)
    add_subdirectory(${dir})
    list(APPEND strata_built_plugins ${plugin_name})
  endif()
endforeach()

add_subdirectory(tools)

if(STRATA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STRATA_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
if(STRATA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
