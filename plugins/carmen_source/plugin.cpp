#include "carmen_source_plugin.h"

#include <strata/errors.h>
#include <strata/file_source.h>
#include <strata/param_binding.h>
#include <strata/registry.h>

namespace strata::carmen_source {

namespace {

enum class LaserSelection { All, Front, Rear };

struct SourceSettings {
  std::string file;  ///< required
  LaserSelection lasers = LaserSelection::All;
  CarmenFrameOptions frames;  ///< front/rearLasers follow `lasers`; `frames` from readFrameRange()
};

const ParamBinding<SourceSettings>& sourceBinding() {
  using S = SourceSettings;
  using F = CarmenFrameOptions;
  using O = ScanOptions;
  const auto scanKeys =
      ParamBinding<O>()
          .string("laser_label", &O::frontLabel)
          .describe("sensor label of front laser scans")
          .string("rear_laser_label", &O::rearLabel)
          .describe("sensor label of rear laser scans")
          .angle("fov", &O::fov)
          .unitIs("deg")
          .range(1, 360)
          .describe(
              "field of view of FLASER/RLASER lines (they have no FOV field): N beams from "
              "-fov/2 at fov/N (even N: 180, 360) or fov/(N-1) (odd N: 181, 361)")
          .real("max_range", &O::maxRange)
          .unitIs("m")
          .min(0)
          .describe(
              "ranges at or beyond are no-returns (invalid); a ROBOTLASER line's own maximum "
              "range applies when smaller (ACES writes no-returns as 50.00)")
          .real("min_range", &O::minRange)
          .unitIs("m")
          .min(0)
          .describe("ranges at or below are invalid")
          .pose3d("front_laser_pose", &O::frontPose)
          .describe(
              "mount of the front laser on the robot (empty: the log's PARAM "
              "robot_frontlaser_offset, side_offset, angular_offset, else zero)")
          .pose3d("rear_laser_pose", &O::rearPose)
          .describe(
              "mount of the rear laser (empty: the log's robot_rearlaser_* PARAMs, yawed "
              "180 deg)");
  static const auto b =
      ParamBinding<S>()
          .path("file", &S::file)
          .required()
          .describe("CARMEN log (.clf/.log; plain, .gz or .bz2, detected from the content)")
          .choice("lasers", &S::lasers,
                  {{"all", LaserSelection::All},
                   {"front", LaserSelection::Front},
                   {"rear", LaserSelection::Rear}})
          .describe(
              "laser lines that make frames: FLASER+ROBOTLASER1 (front), RLASER+ROBOTLASER2 "
              "(rear), or both")
          .group(&S::frames,
                 ParamBinding<F>()
                     .group(&F::scan, scanKeys)
                     .string("odometry_label", &F::odometryLabel)
                     .describe("label of the CObservationOdometry added to each "
                               "frame (empty: none)")
                     .choice("timestamps", &F::timestamps,
                             {{"ipc", TimestampSource::Ipc}, {"logger", TimestampSource::Logger}})
                     .describe("frame time: the IPC timestamp (what relation files "
                               "use) or the logger's relative timestamp"));
  return b;
}

}  // namespace

ParamSchema CarmenSourcePlugin::schema() {
  ParamSchema s;
  sourceBinding().declare(s);
  declareFrameRange(s, "file order (one frame per laser line)");
  return s;
}

void CarmenSourcePlugin::configure(const Params& params) {
  const std::string& section = params.instance();
  const std::string& cfg = context().configFile;
  SourceSettings settings = sourceBinding().read(params);
  CarmenFrameOptions& o = settings.frames;
  o.frontLasers = settings.lasers != LaserSelection::Rear;
  o.rearLasers = settings.lasers != LaserSelection::Front;
  if (o.scan.minRange >= o.scan.maxRange)
    throw ConfigError(cfg, section, "min_range",
                      "must be below max_range (" + std::to_string(o.scan.maxRange) + " m)");
  o.frames = readFrameRange(params, cfg);
  const std::string file = existingFile(params, "file", cfg);
  maxRange_ = o.scan.maxRange;
  reader_ = std::make_unique<CarmenFrameReader>(file, std::move(o));
}

bool CarmenSourcePlugin::next(Frame& frame) { return reader_->next(frame); }

std::optional<std::size_t> CarmenSourcePlugin::sizeHint() const {
  return reader_->expectedFrames();
}

std::optional<double> CarmenSourcePlugin::progress() const { return reader_->progress(); }

void CarmenSourcePlugin::finalize() {
  if (const std::string hint = noReturnHint(reader_->stats(), maxRange_); !hint.empty())
    context().log.warn(hint);
}

Report CarmenSourcePlugin::report() const {
  Report r;
  const CarmenStats& s = reader_->stats();
  auto n = [&](const std::string& key, std::size_t v) { r.numbers[key] = static_cast<double>(v); };
  n("frames", s.framesProduced);
  n("frames_skipped", s.framesSkipped);
  n("laser_lines", s.laserLines);
  n("ignored_laser_lines", s.ignoredLaserLines);
  n("odom_lines", s.odomLines);
  n("truepos_lines", s.truePosLines);
  n("param_lines", s.paramLines);
  n("rays", s.rays);
  n("invalid_rays", s.invalidRanges);
  n("non_increasing_timestamps", s.nonIncreasingTimestamps);
  for (const auto& [name, count] : reader_->reader().skipped()) n("skipped_lines." + name, count);
  r.texts["file"] = reader_->reader().path();
  r.texts["compression"] = strata::compressionName(reader_->reader().compression());
  return r;
}

}  // namespace strata::carmen_source

STRATA_EXPORT_PLUGINS(strata::pluginEntry<strata::carmen_source::CarmenSourcePlugin>(
    "carmen_source", "1.0.0",
    "Streams CARMEN logs (FLASER, RLASER, ROBOTLASER1/2, ODOM; plain/gz/bz2) as 2D scans with "
    "odometry and exact timestamps"))
