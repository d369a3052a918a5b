#include <strata/errors.h>
#include <strata/file_source.h>
#include <strata/rosmsg/recording_source.h>

#include <cmath>
#include <sstream>

namespace strata::rosmsg {

namespace {
constexpr double kDeg = 180.0 / 3.14159265358979323846;
}

RecordingSource::~RecordingSource() = default;

ParamSchema RecordingSource::recordingSchema(const std::string& fileDescription) {
  ParamSchema s;
  s.required("file", ParamType::Path).describe(fileDescription);
  declareRecordingParams(s);
  return s;
}

void declareRecordingParams(ParamSchema& s) {
  s.labels("topics", "")
      .describe(
          "sensor topics read (sensor_msgs/LaserScan, PointCloud2, Imu); empty: every one there "
          "is");
  s.string("frame_topic", "")
      .describe(
          "topic whose messages make frames (empty: the first PointCloud2 topic, else the first "
          "LaserScan topic, else the first Imu topic)");
  s.string("odometry_topic", "auto")
      .describe(
          "nav_msgs/Odometry topic of the odometry, 'tf' (odom_frame -> base_frame in the tf "
          "topic), "
          "'none', or 'auto' (the only Odometry topic besides the ground truth, else the one "
          "named odom, else tf)");
  s.string("ground_truth_topic", "auto")
      .describe(
          "nav_msgs/Odometry, geometry_msgs/PoseStamped or PoseWithCovarianceStamped topic of the "
          "true robot pose; 'auto': ground_truth when there is one (as the writers name it); "
          "empty: none");
  s.string("tf_topic", "tf")
      .describe(
          "topic of the transforms that change (tf2_msgs/TFMessage; topic names are compared "
          "with or without their leading slash)");
  s.string("tf_static_topic", "tf_static").describe("topic of the static transforms");
  s.string("base_frame", "base_link")
      .describe("the robot's frame (REP-105): sensor poses are given on it");
  s.string("odom_frame", "odom").describe("the odometry frame (REP-105) for odometry from tf");
  s.choice("missing_sensor_pose", "identity", {"identity", "error"})
      .describe(
          "a sensor frame that tf does not connect to base_frame: the sensor at the robot's "
          "origin (counted in the report), or a data error");
  s.choice("stamps", "header", {"header", "record"})
      .describe(
          "time of a message: its header stamp (the record time when the stamp is 0), or the "
          "time it was recorded");
  s.real("reorder_window", 0.5)
      .unitIs("s")
      .range(0, 60)
      .describe(
          "a frame is complete once a message stamped this much past the midpoint to the next "
          "frame has been read (messages arrive in recording order, not stamp order)");
  s.real("max_extrapolation", 0.2)
      .unitIs("s")
      .range(0, 10)
      .describe(
          "tf, odometry and ground truth are held at their nearest sample at most this far "
          "beyond their data; farther, a frame has none");
  s.string("ring_field", "ring")
      .describe(
          "PointCloud2 field of the laser ring: a cloud with it and a time field is a rotating "
          "scan (empty: clouds are always point clouds)");
  s.labels("time_fields", "time, t, timestamp, time_stamp, offset_time")
      .describe(
          "PointCloud2 fields tried, in order, for the point time (floats: s after the stamp, "
          "or absolute s above 1e8; 32-bit integers: ns after the stamp)");
  s.real("range_resolution", 0.001)
      .unitIs("m")
      .range(1e-5, 1)
      .describe("metres per range unit of the rotating scans' range images");
  s.integer("ring_count", 0)
      .range(0, 1024)
      .describe("rows of the rotating scans (0: the largest ring value + 1 of each cloud)");
  s.real("cloud_max_range", 0)
      .unitIs("m")
      .min(0)
      .describe("maxRange of the rotating scans (0: the largest range the image holds)");
  declareFrameRange(s, "recording order");
}

RecordingOptions readRecordingOptions(const Params& params, const std::string& cfg) {
  const std::string& section = params.instance();
  RecordingOptions o;
  o.topics = params.getLabels("topics");
  o.frameTopic = params.getString("frame_topic");
  o.odometryTopic = params.getString("odometry_topic");
  o.groundTruthTopic = params.getString("ground_truth_topic");
  o.tfTopic = params.getString("tf_topic");
  o.tfStaticTopic = params.getString("tf_static_topic");
  o.baseFrame = params.getString("base_frame");
  o.odomFrame = params.getString("odom_frame");
  o.missingSensorPose = params.getString("missing_sensor_pose") == "error"
                            ? RecordingOptions::MissingPose::Error
                            : RecordingOptions::MissingPose::Identity;
  o.stamps = params.getString("stamps") == "record" ? RecordingOptions::Stamps::Record
                                                    : RecordingOptions::Stamps::Header;
  o.reorderWindow = params.getReal("reorder_window");
  o.maxExtrapolation = params.getReal("max_extrapolation");
  o.cloud.ringField = params.getString("ring_field");
  o.cloud.timeFields = params.getLabels("time_fields");
  o.cloud.rangeResolution = params.getReal("range_resolution");
  o.cloud.ringCount = static_cast<std::size_t>(params.getInt("ring_count"));
  o.cloud.maxRange = params.getReal("cloud_max_range");
  o.frames = readFrameRange(params, cfg);
  if (!o.frameTopic.empty() && !o.topics.empty() &&
      std::find(o.topics.begin(), o.topics.end(), o.frameTopic) == o.topics.end())
    throw ConfigError(cfg, section, "frame_topic",
                      "'" + o.frameTopic + "' is not among the topics read (topics = " +
                          params.getString("topics") + ")");
  return o;
}

void RecordingSource::configure(const Params& params) {
  const std::string& section = params.instance();
  const std::string& cfg = context().configFile;
  RecordingOptions o = readRecordingOptions(params, cfg);
  const std::string file = existingFile(params, "file", cfg);
  try {
    reader_ = std::make_unique<RecordingReader>(open(file), std::move(o));
  } catch (const OptionError& e) {
    throw ConfigError(cfg, section, e.key(), e.what());
  }
  checkNamedTopics(params);
}

void RecordingSource::checkNamedTopics(const Params& params) const {
  if (!reader_->source().indexed()) return;  // topics appear while reading
  const auto names = reader_->topicNames();
  auto has = [&](const std::string& t) {
    for (const auto& n : names)
      if (n == t || n == "/" + t || "/" + n == t) return true;
    return false;
  };
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  auto check = [&](const std::string& key, const std::string& topic) {
    if (!topic.empty() && !has(topic))
      throw ConfigError(context().configFile, params.instance(), key,
                        "no topic '" + topic + "' in " + reader_->source().name() +
                            " (topics: " + (list.empty() ? "none" : list) + ")");
  };
  for (const auto& t : params.getLabels("topics")) check("topics", t);
  check("frame_topic", params.getString("frame_topic"));
  if (params.getString("ground_truth_topic") != "auto")
    check("ground_truth_topic", params.getString("ground_truth_topic"));
  const std::string odom = params.getString("odometry_topic");
  if (odom != "auto" && odom != "tf" && odom != "none") check("odometry_topic", odom);
}

bool RecordingSource::next(Frame& frame) { return reader_->next(frame); }

std::optional<std::size_t> RecordingSource::sizeHint() const { return reader_->expectedFrames(); }

std::optional<double> RecordingSource::progress() const { return reader_->progress(); }

InputSummary RecordingSource::describeInput() { return reader_->describe(); }

void warnMissingTransforms(const RecordingReader& reader, const Logger& log) {
  for (const auto& [frame, count] : reader.stats().missingTransforms)
    log.warn("no transform from " + reader.options().baseFrame + " to " + frame + " for " +
             std::to_string(count) + " observations: their sensor pose is the robot's origin");
}

void RecordingSource::finalize() { warnMissingTransforms(*reader_, context().log); }

Report RecordingSource::report() const { return recordingReport(*reader_); }

Report recordingReport(const RecordingReader& reader) {
  Report r;
  const RecordingStats& s = reader.stats();
  auto n = [&](const std::string& key, std::size_t v) { r.numbers[key] = static_cast<double>(v); };
  n("messages", s.messages);
  n("messages_unused", s.unusedMessages);
  n("frames", s.framesProduced);
  n("frames_skipped", s.framesSkipped);
  n("observations", s.observations);
  n("late_messages", s.late);
  n("frames_with_odometry", s.framesWithOdometry);
  n("frames_with_ground_truth", s.framesWithGroundTruth);
  n("extrapolated_samples", s.extrapolated);
  n("stamps_from_record_time", s.stampsFromRecordTime);
  n("messages_with_trailing_bytes", s.trailingBytes);
  n("cloud_invalid_points", s.cloudInvalidPoints);
  n("cloud_shared_cells", s.cloudSharedCells);
  n("cloud_beyond_range", s.cloudBeyondRange);
  for (const auto& t : s.topics) n("topics." + t.topic + ".messages", t.messages);
  if (reader.options().settledFrames) {
    n("frames_settled_early", s.framesSettledEarly);
    n("frames_before_their_signals", s.framesBeforeTheirSignals);
  }
  r.texts["file"] = reader.source().name();
  r.texts["frame_topic"] = s.frameTopic.empty() ? "none" : s.frameTopic;
  r.texts["odometry"] = s.odometrySource;
  for (const auto& [frame, count] : s.missingTransforms)
    n("observations_without_transform." + frame, count);
  for (const auto& [label, elevations] : s.ringElevations) {
    double lo = 1e9, hi = -1e9;
    for (double e : elevations)
      if (std::isfinite(e)) lo = std::min(lo, e), hi = std::max(hi, e);
    if (lo > hi) continue;
    std::ostringstream text;
    text.precision(4);
    text << elevations.size() << " rings from " << lo * kDeg << " to " << hi * kDeg
         << " deg (first scan; virtual_scans' rotating_elevations)";
    r.texts["ring_elevations." + label] = text.str();
  }
  return r;
}

}  // namespace strata::rosmsg
