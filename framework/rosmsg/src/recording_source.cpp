#include <strata/errors.h>
#include <strata/file_source.h>
#include <strata/rosmsg/recording_settings.h>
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
  recordingBinding().declare(s);
  declareFrameRange(s, "recording order");
}

RecordingOptions readRecordingOptions(const Params& params, const std::string& cfg) {
  const RecordingSettings settings = recordingBinding().read(params);
  RecordingOptions o = settings.options;
  o.tfTopic = settings.tfTopic;
  o.tfStaticTopic = settings.tfStaticTopic;
  o.frames = readFrameRange(params, cfg);
  if (!o.frameTopic.empty() && !o.topics.empty() &&
      std::find(o.topics.begin(), o.topics.end(), o.frameTopic) == o.topics.end()) {
    std::string topics;
    for (const auto& t : o.topics) topics += (topics.empty() ? "" : ", ") + t;
    throw ConfigError(
        cfg, params.instance(), "frame_topic",
        "'" + o.frameTopic + "' is not among the topics read (topics = " + topics + ")");
  }
  return o;
}

void RecordingSource::configure(const Params& params) {
  const std::string& section = params.instance();
  const std::string& cfg = context().configFile;
  RecordingOptions o = readRecordingOptions(params, cfg);
  const RecordingOptions named = o;  // the topics the config names, checked once open
  const std::string file = existingFile(params, "file", cfg);
  try {
    reader_ = std::make_unique<RecordingReader>(open(file), std::move(o));
  } catch (const OptionError& e) {
    throw ConfigError(cfg, section, e.key(), e.what());
  }
  checkNamedTopics(named, section);
}

void RecordingSource::checkNamedTopics(const RecordingOptions& o,
                                       const std::string& section) const {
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
      throw ConfigError(context().configFile, section, key,
                        "no topic '" + topic + "' in " + reader_->source().name() +
                            " (topics: " + (list.empty() ? "none" : list) + ")");
  };
  for (const auto& t : o.topics) check("topics", t);
  check("frame_topic", o.frameTopic);
  if (o.groundTruthTopic != "auto") check("ground_truth_topic", o.groundTruthTopic);
  const std::string& odom = o.odometryTopic;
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
