add_executable(bench_rawlog_read main.cpp)
target_link_libraries(bench_rawlog_read PRIVATE strata_rawlog_source_core)
target_compile_definitions(bench_rawlog_read PRIVATE
  BENCH_MRPT_DATASETS="/usr/share/mrpt/datasets"
  BENCH_SHARED_DATASETS="${PROJECT_SOURCE_DIR}/../shared/datasets")
