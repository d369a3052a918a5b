# The ROS message component without ROS: wire formats, conversions, clouds, transforms.
strata_add_test(test_rosmsg
  SOURCES test_wire_codec.cpp test_conversions.cpp test_pointcloud.cpp test_tf_buffer.cpp
          test_recording_reader.cpp test_message_writer.cpp test_cloud_layouts.cpp
  LIBRARIES strata::rosmsg LABELS unit SDK)
# The conversion's numeric helpers (framework/rosmsg/src) are tested against their references.
target_include_directories(test_rosmsg PRIVATE ${PROJECT_SOURCE_DIR}/framework/rosmsg/src)
