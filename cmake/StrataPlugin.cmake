# A plugin and its core link the SDK (strata::*) and external libraries, never another plugin's
# core `strata_<other>_core`: what plugins share belongs in the SDK (strata::grid, for instance).
# Tests, benchmarks and tools may link any core.
function(_strata_refuse_other_cores caller name)
  foreach(lib IN LISTS ARGN)
    if(lib MATCHES "^strata_(.+)_core$" AND NOT CMAKE_MATCH_1 STREQUAL name)
      message(FATAL_ERROR
        "${caller}(${name}): LIBRARIES names ${lib}, the private core of plugin "
        "'${CMAKE_MATCH_1}'; a plugin links only the SDK (strata::*) and external libraries: "
        "move what both need into the SDK")
    endif()
  endforeach()
endfunction()

# strata_target_warnings(<target> [PEDANTIC])
#
# The project's warning flags, set here once: -Wall -Wextra (and -Wpedantic with PEDANTIC, the
# SDK's libraries and the strata command). Every plugin and core gets them from the helpers
# below; the tests from strata_add_test(), benchmarks and tools from their folders' CMakeLists.
function(strata_target_warnings target)
  cmake_parse_arguments(ARG "PEDANTIC" "" "" ${ARGN})
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    return()
  endif()
  if(ARG_PEDANTIC)
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  else()
    target_compile_options(${target} PRIVATE -Wall -Wextra)
  endif()
endfunction()

# strata_directory_warnings(<dir>)
#
# strata_target_warnings() on every executable and library that folder <dir> defines (the
# benchmarks' and tools' folders).
function(strata_directory_warnings dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    if(type MATCHES "EXECUTABLE|LIBRARY")
      strata_target_warnings(${target})
    endif()
  endforeach()
endfunction()

# strata_add_plugin(<name> SOURCES <files...> [LIBRARIES <targets...>])
#
# Builds plugin library `libstrata_<name>.so` against strata::framework into the folder the
# host searches (build tree: lib/strata/plugins; install: <libdir>/strata/plugins), with
# -Wall -Wextra. Used by the project's own plugins and, through find_package(strata), by plugins
# written out of tree. LIBRARIES may name the plugin's own core, not another plugin's.
function(strata_add_plugin name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "strata_add_plugin(${name}): SOURCES is required")
  endif()
  _strata_refuse_other_cores(strata_add_plugin ${name} ${ARG_LIBRARIES})
  set(target strata_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE strata::framework ${ARG_LIBRARIES})
  strata_target_warnings(${target})
  # Installed plugins find the SDK's component libraries (libstrata_rosmsg) beside libstrata:
  # <prefix>/lib from <prefix>/lib/strata/plugins, or where they were linked from.
  set_target_properties(${target} PROPERTIES
    PREFIX "lib"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    INSTALL_RPATH "$ORIGIN/../.."
    INSTALL_RPATH_USE_LINK_PATH ON)
  if(DEFINED STRATA_BUILD_PLUGIN_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${STRATA_BUILD_PLUGIN_DIR})
  endif()
  if(DEFINED STRATA_INSTALL_PLUGIN_DIR)
    install(TARGETS ${target} LIBRARY DESTINATION ${STRATA_INSTALL_PLUGIN_DIR})
  endif()
endfunction()

# strata_add_core(<name> SOURCES <files...> [LIBRARIES <targets...>])
#
# A plugin's algorithm core as a static library `strata_<name>_core`, linked by the plugin and by
# its unit tests (which then need no host), with -Wall -Wextra. LIBRARIES may not name another
# plugin's core. It exports the plugins/ folder, not its own: code outside the plugin (tests,
# benchmarks, tools) includes its headers by path, `#include "grid_astar/astar.h"`, so that the
# plugins' same-named headers (plugin.h, render.h, options.h, ...) never collide.
function(strata_add_core name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  _strata_refuse_other_cores(strata_add_core ${name} ${ARG_LIBRARIES})
  set(target strata_${name}_core)
  add_library(${target} STATIC ${ARG_SOURCES})
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(${target} PUBLIC ${ARG_LIBRARIES})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  strata_target_warnings(${target})
endfunction()
