# Command-line tools built on the plugins' cores (each folder one tool; like tests and benchmarks,
# a tool may link any plugin's core, which plugins themselves may not).
file(GLOB strata_tool_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT strata_tool_dirs)
foreach(dir ${strata_tool_dirs})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
    strata_directory_warnings(${dir})
  endif()
endforeach()
