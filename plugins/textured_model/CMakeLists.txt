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
target_compile_options(strata_textured_model_core PRIVATE -Wall -Wextra)

strata_add_plugin(textured_model SOURCES plugin.cpp
  LIBRARIES strata_textured_model_core mrpt::obs)
target_compile_options(strata_textured_model PRIVATE -Wall -Wextra)

# Figs. 9-10 comparison: the simulator's view from a pose next to the model's render, with the
# mean absolute pixel difference (needs the simulator's core for the true world).
if(TARGET strata_sim_world_core)
  add_executable(textured_model_compare compare_tool.cpp)
  target_link_libraries(textured_model_compare PRIVATE strata_textured_model_core
                        strata_sim_world_core)
  target_compile_options(textured_model_compare PRIVATE -Wall -Wextra)
endif()
