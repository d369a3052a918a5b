/// @file ros_topic_source.h
/// `ros_topic_source`: live ROS 1 topics as frames. LiveTopics (live_topics.h) subscribes and
/// queues; topics, frames, transforms and odometry follow strata::rosmsg::RecordingReader, the
/// rules rosbag_source and mcap_source share, with frames completed as soon as later messages
/// cannot change them (settledFrames). next() waits for data and returns false on SIGINT /
/// SIGTERM or after idle_timeout; a lost master is a DataError (exit 3) after the frames before.
#pragma once

#include "live_topics.h"

#include <strata/param_binding.h>
#include <strata/rosmsg/recording_reader.h>
#include <strata/sensor.h>

#include <memory>

namespace strata::ros1 {

/// The parameters of the process's ROS node, which ros_topic_source and ros_publisher share.
const ParamBinding<RosNodeOptions>& nodeBinding();
void declareNodeParams(ParamSchema& s);
/// The node of those parameters (started on first use); RosNodeError becomes a ConfigError.
std::shared_ptr<RosNode> acquireNode(const Params& params, const std::string& configFile);

class RosTopicSource : public Source {
 public:
  /// queue_size and idle_timeout (after the recording and node keys).
  static const ParamBinding<LiveTopicsOptions>& queueBinding();
  static ParamSchema schema();
  void configure(const Params& params) override;
  bool next(Frame& frame) override;
  /// Warns (log) of sensor frames tf never connected to the base, as the file sources do.
  void finalize() override;
  Report report() const override;

 private:
  std::shared_ptr<RosNode> node_;
  const LiveTopics* topics_ = nullptr;  // owned by reader_
  std::unique_ptr<rosmsg::RecordingReader> reader_;
  double firstFrameWall_ = 0, lastFrameWall_ = 0;
  std::size_t frames_ = 0;
};

}  // namespace strata::ros1
