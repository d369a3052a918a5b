# model_localizer: localization against a textured layered-contour model (indoor omnistereo
# paper, Sec. VII and Table I). The core (model files, distance distributions, texture SAD,
# local map; the Table I evaluation is the SDK's place_recognition.h) is a static library linked by the plugin, the tests and the
# benchmark; plugin.cpp is the glue.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

strata_add_core(model_localizer
  SOURCES model_files.cpp geometry_matching.cpp texture_matching.cpp localizer_core.cpp
          observations.cpp localizer_params.cpp
  LIBRARIES strata::framework mrpt::obs mrpt::img mrpt::poses ${OpenCV_LIBS})
target_include_directories(strata_model_localizer_core PUBLIC ${OpenCV_INCLUDE_DIRS})

strata_add_plugin(model_localizer SOURCES plugin.cpp LIBRARIES strata_model_localizer_core)
