# layered_contours: Sec. IV of the indoor omnistereo paper. Layer maps from obstacle voxels and
# the LRF grid, initial plane segments along the route, active contour refinement (eqs. 3-9).
# The core (plain C++ on MRPT grids and OpenCV images) knows nothing of plugins.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
strata_add_core(layered_contours
  SOURCES layers.cpp initial_segments.cpp active_contour.cpp contours.cpp
  LIBRARIES mrpt::maps mrpt::math opencv_core opencv_imgproc)
target_include_directories(strata_layered_contours_core PUBLIC ${OpenCV_INCLUDE_DIRS})

strata_add_plugin(layered_contours SOURCES plugin.cpp contour_params.cpp
  LIBRARIES strata_layered_contours_core opencv_imgcodecs mrpt::maps)
