# omnistereo_points: the indoor paper's omnidirectional stereo (Sec. II-A) as a virtual sensor.
# The core (OpenCV block matching on the transposed panoramas, triangulation with the
# cylindrical camera model, uncertainty propagation, the output observation) is a static library
# linked by the plugin, the tests and the benchmark; plugin.cpp is the glue.
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d imgcodecs)

strata_add_core(omnistereo_points
  SOURCES disparity.cpp triangulation.cpp range_scan_output.cpp image_input.cpp debug_images.cpp
          sensor_params.cpp
  LIBRARIES strata::framework mrpt::obs mrpt::img ${OpenCV_LIBS})
target_include_directories(strata_omnistereo_points_core PUBLIC ${OpenCV_INCLUDE_DIRS})

strata_add_plugin(omnistereo_points SOURCES plugin.cpp LIBRARIES strata_omnistereo_points_core)
