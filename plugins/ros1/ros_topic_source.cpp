#include "ros_topic_source.h"

#include <strata/errors.h>
#include <strata/rosmsg/recording_source.h>

namespace strata::ros1 {

const ParamBinding<RosNodeOptions>& nodeBinding() {
  using O = RosNodeOptions;
  static const auto b =
      ParamBinding<O>()
          .string("node_name", &O::name)
          .describe(
              "name of this process's ROS node (one per process: the live plugins of a "
              "config share it; a second node of the same name makes the master shut the "
              "first down)")
          .string("master_uri", &O::masterUri)
          .describe("the ROS master, http://HOST:PORT (empty: ROS_MASTER_URI, as every ROS node)")
          .real("master_timeout", &O::masterTimeout)
          .unitIs("s")
          .range(0.1, 60)
          .describe("a call to the master that takes longer fails (the master is taken as gone)");
  return b;
}

void declareNodeParams(ParamSchema& s) { nodeBinding().declare(s); }

std::shared_ptr<RosNode> acquireNode(const Params& params, const std::string& configFile) {
  const RosNodeOptions o = nodeBinding().read(params);
  try {
    return RosNode::acquire(o);
  } catch (const RosNodeError& e) {
    throw ConfigError(configFile, params.instance(), e.key(), e.what());
  }
}

const ParamBinding<LiveTopicsOptions>& RosTopicSource::queueBinding() {
  using O = LiveTopicsOptions;
  static const auto b =
      ParamBinding<O>()
          .integer("queue_size", &O::queueSize)
          .range(1, 100000)
          .describe(
              "messages waiting per topic; a message arriving at a full topic drops its "
              "oldest (counted in the report)")
          .real("idle_timeout", &O::idleTimeout)
          .unitIs("s")
          .range(0, 1e6)
          .describe(
              "end the run after this long without a message, once messages came (0: run "
              "until SIGINT / SIGTERM)");
  return b;
}

ParamSchema RosTopicSource::schema() {
  ParamSchema s;
  rosmsg::declareRecordingParams(s);
  declareNodeParams(s);
  queueBinding().declare(s);
  return s;
}

void RosTopicSource::configure(const Params& params) {
  const std::string& cfg = context().configFile;
  rosmsg::RecordingOptions o = rosmsg::readRecordingOptions(params, cfg);
  o.settledFrames = true;
  LiveTopicsOptions lo = queueBinding().read(params);
  for (const auto& t : o.topics) lo.named.insert(rootName(t));
  for (const std::string& t : {o.frameTopic, o.tfTopic, o.tfStaticTopic})
    if (!t.empty()) lo.named.insert(rootName(t));
  if (o.odometryTopic != "auto" && o.odometryTopic != "tf" && o.odometryTopic != "none")
    lo.named.insert(rootName(o.odometryTopic));
  if (!o.groundTruthTopic.empty())
    lo.named.insert(o.groundTruthTopic == "auto" ? "/ground_truth" : rootName(o.groundTruthTopic));
  lo.allSensorTopics = o.topics.empty();
  lo.odometryTopics = o.odometryTopic == "auto";

  node_ = acquireNode(params, cfg);
  auto topics = std::make_unique<LiveTopics>(node_, lo);
  topics_ = topics.get();
  try {
    reader_ = std::make_unique<rosmsg::RecordingReader>(std::move(topics), std::move(o));
  } catch (const rosmsg::OptionError& e) {
    throw ConfigError(cfg, params.instance(), e.key(), e.what());
  }
}

bool RosTopicSource::next(Frame& frame) {
  if (!reader_->next(frame)) return false;
  lastFrameWall_ = RosNode::wallNow();
  if (frames_++ == 0) firstFrameWall_ = lastFrameWall_;
  return true;
}

void RosTopicSource::finalize() { rosmsg::warnMissingTransforms(*reader_, context().log); }

Report RosTopicSource::report() const {
  Report r = rosmsg::recordingReport(*reader_);
  r.texts.erase("file");
  r.texts["master"] = node_->masterUri();
  r.texts["node"] = node_->name();
  r.texts["clock"] = node_->simTime() ? "/clock (use_sim_time)" : "wall";
  if (!topics_->endReason().empty()) r.texts["end"] = topics_->endReason();
  std::size_t dropped = 0;
  for (const auto& f : topics_->figures()) {
    const std::string key = "live." + f.topic + ".";
    r.numbers[key + "received"] = static_cast<double>(f.received);
    r.numbers[key + "dropped"] = static_cast<double>(f.dropped);
    if (f.received > 1 && f.lastWall > f.firstWall)
      r.numbers[key + "rate_hz"] = static_cast<double>(f.received - 1) / (f.lastWall - f.firstWall);
    dropped += f.dropped;
  }
  r.numbers["messages_dropped"] = static_cast<double>(dropped);
  r.numbers["queue_high_water"] = static_cast<double>(topics_->highWater());
  if (frames_ > 1 && lastFrameWall_ > firstFrameWall_)
    r.numbers["frame_rate_hz"] =
        static_cast<double>(frames_ - 1) / (lastFrameWall_ - firstFrameWall_);
  return r;
}

}  // namespace strata::ros1
