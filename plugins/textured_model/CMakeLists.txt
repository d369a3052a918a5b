# textured_model: Sec. V-VI of the indoor omnistereo paper. Texture extraction and mapping onto
# the layered_contours plane segments, the model files (README.md), .3Dscene and rendered views.
# The core (plain C++ on OpenCV images, MRPT poses and the SDK's camera model) knows nothing
# of plugins.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
strata_add_core(textured_model
  SOURCES model.cpp extraction.cpp render.cpp
  LIBRARIES strata::framework mrpt::poses mrpt::opengl mrpt::io mrpt::serialization mrpt::img
            opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(strata_textured_model_core PUBLIC ${OpenCV_INCLUDE_DIRS})

strata_add_plugin(textured_model SOURCES plugin.cpp
  LIBRARIES strata_textured_model_core mrpt::obs)
