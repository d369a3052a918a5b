# Unit tests of the simulator core (no plugin libraries, no data files).
strata_add_test(test_sim_world_geometry
  SOURCES test_geometry.cpp
  LIBRARIES strata_sim_world_core strata::framework LABELS unit)
strata_add_test(test_sim_world_format
  SOURCES test_format.cpp
  LIBRARIES strata_sim_world_core strata::framework LABELS unit)
strata_add_test(test_sim_world_sensors
  SOURCES test_sensors.cpp
  LIBRARIES strata_sim_world_core strata::framework mrpt::serialization LABELS unit)
# The shipped worlds, the plugins through the harness, and rawlog bytes through the host.
strata_add_test(test_sim_world_worlds
  SOURCES test_worlds.cpp ../../../plugins/sim_world/plugin.cpp
          ../../../plugins/sim_world/sim_params.cpp
  LIBRARIES strata_sim_world_core strata::framework mrpt::serialization LABELS integration)
target_compile_definitions(test_sim_world_worlds PRIVATE
  STRATA_WORLDS_DIR="${PROJECT_SOURCE_DIR}/datasets/worlds")
foreach(dep strata strata_sim_world strata_rawlog_writer)
  if(TARGET ${dep})
    add_dependencies(test_sim_world_worlds ${dep})
  endif()
endforeach()

# Real stereo matching (OpenCV SGBM) on the rendered panoramas: enough texture for block matching.
find_package(OpenCV QUIET COMPONENTS core imgproc calib3d)
if(OpenCV_FOUND)
  strata_add_test(test_sim_world_stereo
    SOURCES test_stereo_matching.cpp
    LIBRARIES strata_sim_world_core ${OpenCV_LIBS} LABELS integration)
  target_include_directories(test_sim_world_stereo PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(test_sim_world_stereo PRIVATE
    STRATA_WORLDS_DIR="${PROJECT_SOURCE_DIR}/datasets/worlds")
endif()
