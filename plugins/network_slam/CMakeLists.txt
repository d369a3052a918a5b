# network_slam: scan-based SLAM over a network of poses (urban paper Sec. III.A, Lu & Milios 1997).
# MRPT's graph SLAM (solver = mrpt_spa) needs libmrpt-graphslam-dev; without it the plugin is built
# with the Lu & Milios solver only and `solver = mrpt_spa` is a config error.
find_package(mrpt-graphs REQUIRED)
find_package(mrpt-graphslam QUIET)
find_package(Eigen3 REQUIRED NO_MODULE)

set(network_slam_sources
  scan.cpp reference_scan.cpp match_quality.cpp point_alignment.cpp match_covariance.cpp
  idc_matcher.cpp cicp_matcher.cpp pose_graph.cpp lu_milios_solver.cpp make_solver.cpp
  correlative_matcher.cpp ridge.cpp network_slam.cpp graph_image.cpp options.cpp
  scan_params.cpp idc_matcher_params.cpp cicp_matcher_params.cpp network_slam_params.cpp)
set(network_slam_libraries mrpt::slam mrpt::maps mrpt::obs mrpt::graphs mrpt::img Eigen3::Eigen
  strata::framework)
if(mrpt-graphslam_FOUND)
  list(APPEND network_slam_sources mrpt_spa_solver.cpp)
  list(APPEND network_slam_libraries mrpt::graphslam)
endif()

strata_add_core(network_slam SOURCES ${network_slam_sources} LIBRARIES ${network_slam_libraries})
if(mrpt-graphslam_FOUND)
  target_compile_definitions(strata_network_slam_core PRIVATE STRATA_NETWORK_SLAM_HAVE_GRAPHSLAM)
else()
  message(STATUS "network_slam: libmrpt-graphslam-dev not found, solver = mrpt_spa unavailable")
endif()

strata_add_plugin(network_slam SOURCES plugin.cpp LIBRARIES strata_network_slam_core)
