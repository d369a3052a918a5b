#include <strata/errors.h>
#include <strata/outputs.h>
#include <strata/rosmsg/conversions.h>
#include <strata/rosmsg/recording_settings.h>
#include <strata/rosmsg/recording_writer.h>

#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationRobotPose.h>

#include <algorithm>
#include <filesystem>

namespace strata::rosmsg {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
}

RecordingWriter::~RecordingWriter() = default;

MessageWriterOptions toMessageWriterOptions(const MessageWriterSettings& settings,
                                            const std::string& cfg, const std::string& section) {
  MessageWriterOptions o = settings.options;
  const std::string& elevations = settings.rotatingElevations;
  if (!elevations.empty()) {
    for (const auto& v : parse::labels(elevations)) {
      const auto d = parse::real(v);
      if (!d)
        throw ConfigError(cfg, section, "rotating_elevations",
                          "'" + v + "' is not a number of degrees");
      o.rotatingElevations.push_back(*d * kDeg);
    }
    if (o.rotatingElevations.size() < 2)
      throw ConfigError(cfg, section, "rotating_elevations",
                        "needs two values (lowest, highest) or one per ring");
  }
  return o;
}

void RecordingWriter::configureRecording(const std::string& section, const std::string& file,
                                         const RecordingWriterSettings& settings) {
  const std::string& cfg = context().configFile;
  fileName_ = file;
  const std::filesystem::path p(fileName_);
  if (fileName_.empty() || p.is_absolute() || p.lexically_normal().string().rfind("..", 0) == 0)
    throw ConfigError(cfg, section, "file",
                      "'" + fileName_ + "' must be a relative path inside the output folder");
  RecordingWriterOptions o;
  o.messages = toMessageWriterOptions(settings.messages, cfg, section);
  o.labels = settings.labels;
  o.odometryTopic = rootTopic(settings.odometryTopic);
  o.groundTruthTopic = rootTopic(settings.groundTruthTopic);
  o.pathTopic = rootTopic(settings.pathTopic);
  o.trajectory = settings.trajectory;
  o.grids = settings.grids;
  o.plans = settings.plans;
  writer_ = MessageWriter(o.messages);
  options_ = std::move(o);
}

std::vector<ProductDecl> RecordingWriter::needs() const {
  std::vector<ProductDecl> out;
  for (const auto& g : options_.grids)
    out.push_back(ProductDecl::of<mrpt::maps::COccupancyGridMap2D>(g, "COccupancyGridMap2D"));
  for (const auto& p : options_.plans)
    out.push_back(ProductDecl::of<PlanResult>(p, "strata::PlanResult"));
  return out;
}

std::string RecordingWriter::outputPath() const { return joinPath(context().outputDir, fileName_); }

MessageSink& RecordingWriter::sink() {
  if (!sink_) {
    sink_ = openSink(outputPath());
    writer_.setSink(*sink_);
  }
  return *sink_;
}

void RecordingWriter::process(const Frame& frame, const Trajectory& /*trajectory*/) {
  sink();
  const Time stamp = toRosTime(frame.timestamp);
  for (const auto& o : frame.observations) {
    if (!o) continue;
    // Odometry and ground truth observations are the frame's odometry and ground truth below.
    if (dynamic_cast<const mrpt::obs::CObservationOdometry*>(o.get()) ||
        dynamic_cast<const mrpt::obs::CObservationRobotPose*>(o.get()))
      continue;
    if (!options_.labels.empty() && std::find(options_.labels.begin(), options_.labels.end(),
                                              o->sensorLabel) == options_.labels.end())
      continue;
    if (!writer_.observation(*o)) ++skipped_[o->GetRuntimeClass()->className];
  }
  if (frame.odometryAbsolute) {
    odometry_ = frame.odometryAbsolute;
  } else if (frame.odometryIncrement) {
    odometry_ = (odometry_ ? *odometry_ : mrpt::poses::CPose3D()) + frame.odometryIncrement->mean;
  }
  const MessageWriterOptions& m = options_.messages;
  if (odometry_) {
    writer_.put(options_.odometryTopic, MessageType::Odometry, stamp,
                toOdometry(*odometry_, frame.timestamp, m.odomFrame, m.baseFrame));
    writer_.transform(m.odomFrame, m.baseFrame, *odometry_, stamp, false);
  }
  if (frame.groundTruth)
    writer_.put(options_.groundTruthTopic, MessageType::Odometry, stamp,
                toOdometry(*frame.groundTruth, frame.timestamp, m.mapFrame, m.baseFrame));
  frames_.push_back({frame.index, stamp, odometry_});
}

void RecordingWriter::trajectoryFinal(const Trajectory& trajectory) {
  final_ = trajectory;
  haveFinal_ = true;
}

void RecordingWriter::writeTrajectory() {
  if (!options_.trajectory || !haveFinal_ || final_.empty()) return;
  const MessageWriterOptions& m = options_.messages;
  for (const auto& p : final_.poses()) {
    // The frame's odometry, when it had one: map -> odom (REP-105), else map -> base.
    auto it = std::lower_bound(frames_.begin(), frames_.end(), p.frameIndex,
                               [](const FrameRecord& f, std::size_t i) { return f.index < i; });
    const std::optional<mrpt::poses::CPose3D> odometry =
        it != frames_.end() && it->index == p.frameIndex ? it->odometry : std::nullopt;
    writer_.transform(m.mapFrame, odometry ? m.odomFrame : m.baseFrame, mapToOdom(p.pose, odometry),
                      toRosTime(p.timestamp), false);
  }
  if (!options_.pathTopic.empty()) {
    const Path path = writer_.path(final_.poses());
    writer_.put(options_.pathTopic, MessageType::Path, path.header.stamp, path, true);
  }
}

void RecordingWriter::writeProducts() {
  const Time stamp = frames_.empty() ? Time{} : frames_.back().stamp;
  for (const auto& g : options_.grids) {
    const auto grid = context().products->find<mrpt::maps::COccupancyGridMap2D>(g);
    if (!grid) {
      context().log.warn("grid " + g + " was not published: not written");
      continue;
    }
    if (writer_.grid(productTopic(g), *grid, stamp))
      ++gridsWritten_;
    else
      context().log.warn("grid " + g + " not written: this format writes no grids");
  }
  for (const auto& name : options_.plans) {
    const auto plan = context().products->find<PlanResult>(name);
    if (!plan) {
      context().log.warn("plan " + name + " was not published: not written");
      continue;
    }
    writer_.put(productTopic(name), MessageType::Path, stamp, writer_.planPath(*plan, stamp), true);
    ++plansWritten_;
  }
}

void RecordingWriter::save() {
  // Also reached after an upstream error: what was seen so far makes a valid file.
  sink();
  writeTrajectory();
  writeProducts();
  sink_->commit();
}

Report RecordingWriter::report() const {
  Report r;
  r.numbers["frames"] = static_cast<double>(frames_.size());
  r.numbers["messages"] = static_cast<double>(writer_.messages());
  r.numbers["grids_written"] = static_cast<double>(gridsWritten_);
  r.numbers["plans_written"] = static_cast<double>(plansWritten_);
  for (const auto& [topic, n] : writer_.written())
    r.numbers["topics." + topic] = static_cast<double>(n);
  for (const auto& [cls, n] : skipped_)
    r.numbers["observations_not_written." + cls] = static_cast<double>(n);
  if (sink_) r.texts["file"] = sink_->path();
  return r;
}

}  // namespace strata::rosmsg
