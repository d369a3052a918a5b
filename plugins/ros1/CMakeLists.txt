# The ROS 1 plugins (rosbag_source, rosbag_writer, ros_topic_source, ros_publisher): one library
# on Debian's ROS 1 packages. Without them the folder is skipped with a message.
set(strata_ros1_missing "")
find_package(mrpt-ros1bridge QUIET CONFIG)
find_path(STRATA_ROSBAG_INCLUDE_DIR rosbag/bag.h)
find_library(STRATA_ROSBAG_LIBRARY rosbag_storage)
# rosbag/bag.h includes pluginlib, which Debian installs in ROS 2's layout (include/<pkg>/<pkg>),
# with the headers it includes in turn.
set(strata_ros1_layout_dirs "")
foreach(header pluginlib/class_loader.hpp class_loader/class_loader.hpp
               rcpputils/shared_library.hpp rcutils/logging_macros.h
               ament_index_cpp/get_resource.hpp)
  get_filename_component(pkg ${header} DIRECTORY)
  find_path(STRATA_${pkg}_INCLUDE_DIR ${header} PATH_SUFFIXES ${pkg} NO_CACHE)
  if(STRATA_${pkg}_INCLUDE_DIR)
    list(APPEND strata_ros1_layout_dirs ${STRATA_${pkg}_INCLUDE_DIR})
  else()
    list(APPEND strata_ros1_missing ${pkg})
  endif()
endforeach()
find_library(STRATA_CONSOLE_BRIDGE_LIBRARY console_bridge)
# The live plugins: roscpp and topic_tools' ShapeShifter (messages of any type as bytes).
find_path(STRATA_ROSCPP_INCLUDE_DIR ros/node_handle.h)
find_library(STRATA_ROSCPP_LIBRARY roscpp)
find_library(STRATA_ROSCONSOLE_LIBRARY rosconsole)
find_library(STRATA_ROSTIME_LIBRARY rostime)
find_library(STRATA_ROSCPP_SERIALIZATION_LIBRARY roscpp_serialization)
find_path(STRATA_TOPIC_TOOLS_INCLUDE_DIR topic_tools/shape_shifter.h)
find_library(STRATA_TOPIC_TOOLS_LIBRARY topic_tools)
find_path(STRATA_STD_MSGS_INCLUDE_DIR std_msgs/String.h)
find_path(STRATA_ROS_MSGS_INCLUDE_DIR NAMES sensor_msgs/LaserScan.h nav_msgs/OccupancyGrid.h)
find_path(STRATA_TF2_MSGS_INCLUDE_DIR tf2_msgs/TFMessage.h)
foreach(v mrpt-ros1bridge_FOUND STRATA_ROSBAG_INCLUDE_DIR STRATA_ROSBAG_LIBRARY
          STRATA_CONSOLE_BRIDGE_LIBRARY STRATA_ROS_MSGS_INCLUDE_DIR STRATA_TF2_MSGS_INCLUDE_DIR)
  if(NOT ${v})
    list(APPEND strata_ros1_missing ${v})
  endif()
endforeach()
if(strata_ros1_missing)
  message(STATUS "plugins/ros1 (rosbag_source, rosbag_writer, ros_topic_source, ros_publisher) "
                 "skipped: ROS 1 packages not found (${strata_ros1_missing}); install "
                 "librosbag-storage-dev libmrpt-ros1bridge-dev libsensor-msgs-dev "
                 "libnav-msgs-dev libgeometry-msgs-dev libtf2-msgs-dev")
  set(STRATA_ROS1_LIVE OFF CACHE INTERNAL "the live ROS 1 plugins are built")
  return()
endif()
set(strata_ros1_live_missing "")
foreach(v STRATA_ROSCPP_INCLUDE_DIR STRATA_ROSCPP_LIBRARY STRATA_ROSCONSOLE_LIBRARY
          STRATA_ROSTIME_LIBRARY STRATA_ROSCPP_SERIALIZATION_LIBRARY
          STRATA_TOPIC_TOOLS_INCLUDE_DIR STRATA_TOPIC_TOOLS_LIBRARY STRATA_STD_MSGS_INCLUDE_DIR)
  if(NOT ${v})
    list(APPEND strata_ros1_live_missing ${v})
  endif()
endforeach()
if(strata_ros1_live_missing)
  message(STATUS "plugins/ros1: the live plugins (ros_topic_source, ros_publisher) skipped: "
                 "ROS 1 packages not found (${strata_ros1_live_missing}); install "
                 "libroscpp-dev libtopic-tools-dev libstd-msgs-dev")
  set(STRATA_ROS1_LIVE OFF CACHE INTERNAL "the live ROS 1 plugins are built")
else()
  set(STRATA_ROS1_LIVE ON CACHE INTERNAL "the live ROS 1 plugins are built")
endif()

set(strata_ros1_core_sources bag_format.cpp bag_reader.cpp bag_writer.cpp grid_message.cpp
    ros1_types.cpp)
set(strata_ros1_libraries strata::rosmsg mrpt::ros1bridge ${STRATA_ROSBAG_LIBRARY}
    ${STRATA_CONSOLE_BRIDGE_LIBRARY})
set(strata_ros1_plugin_sources plugin.cpp rosbag_writer.cpp)
if(STRATA_ROS1_LIVE)
  list(APPEND strata_ros1_core_sources ros_node.cpp raw_subscription.cpp live_topics.cpp
       stop_signals.cpp publisher_sink.cpp goal_inbox.cpp)
  list(APPEND strata_ros1_libraries ${STRATA_TOPIC_TOOLS_LIBRARY} ${STRATA_ROSCPP_LIBRARY}
       ${STRATA_ROSCPP_SERIALIZATION_LIBRARY} ${STRATA_ROSCONSOLE_LIBRARY}
       ${STRATA_ROSTIME_LIBRARY})
  list(APPEND strata_ros1_plugin_sources ros_topic_source.cpp ros_publisher.cpp)
endif()

strata_add_core(ros1 SOURCES ${strata_ros1_core_sources} LIBRARIES ${strata_ros1_libraries})
target_include_directories(strata_ros1_core PUBLIC ${STRATA_ROSBAG_INCLUDE_DIR})
target_include_directories(strata_ros1_core SYSTEM PUBLIC ${strata_ros1_layout_dirs})

strata_add_plugin(ros1 SOURCES ${strata_ros1_plugin_sources} LIBRARIES strata_ros1_core)
if(STRATA_ROS1_LIVE)
  target_compile_definitions(strata_ros1 PRIVATE STRATA_ROS1_LIVE=1)
endif()
