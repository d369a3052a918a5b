# Benchmarks print ratios against their anchors measured in one run (see docs/benchmarks.md).
file(GLOB strata_bench_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT strata_bench_dirs)
foreach(dir ${strata_bench_dirs})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
    strata_directory_warnings(${dir})
  endif()
endforeach()
