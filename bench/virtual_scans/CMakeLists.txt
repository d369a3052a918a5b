# virtual_scans benchmark: the urban paper's 3D perception on one 65,160-point scan (360 vertical
# raw scans x 181 points, ray cast from the tests' synthetic street) against the paper's 4.8 s
# acquisition time of such a scan; with --rawlog, every 3D scan of recorded rawlogs.
add_executable(bench_virtual_scans bench_virtual_scans.cpp
               ${PROJECT_SOURCE_DIR}/tests/plugins/virtual_scans/synthetic_scene.cpp)
target_include_directories(bench_virtual_scans PRIVATE ${PROJECT_SOURCE_DIR}/tests/plugins/virtual_scans)
target_link_libraries(bench_virtual_scans PRIVATE strata_virtual_scans_core strata_rawlog_source_core)
# With the simulator built, also a scan of the simulated campus.
if(TARGET strata_sim_world_core)
  target_link_libraries(bench_virtual_scans PRIVATE strata_sim_world_core)
  target_compile_definitions(bench_virtual_scans PRIVATE STRATA_VS_BENCH_CAMPUS
    STRATA_VS_CAMPUS_WORLD="${PROJECT_SOURCE_DIR}/datasets/worlds/campus.world")
endif()
