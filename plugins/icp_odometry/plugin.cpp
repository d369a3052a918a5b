#include "plugin.h"

#include "options.h"

#include <strata/errors.h>
#include <strata/outputs.h>
#include <strata/registry.h>

#include <stdexcept>

namespace strata::icp_odometry {

strata::ParamSchema IcpOdometryLocalizer::schema() { return icp_odometry::schema(); }

void IcpOdometryLocalizer::configure(const strata::Params& params) {
  const Settings settings = settingsFromParams(params);
  try {
    core_ = std::make_unique<IcpOdometry>(settings.odometry);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(context().configFile, params.instance(), "", e.what());
  }
  scanLabel_ = settings.scanLabel;
}

void IcpOdometryLocalizer::process(strata::Frame& frame) {
  std::optional<mrpt::poses::CPose2D> increment;
  if (frame.odometryIncrement) increment = mrpt::poses::CPose2D(frame.odometryIncrement->mean);

  mrpt::poses::CPose2D pose;
  bool keyframe = false;
  auto scan = frame.find<mrpt::obs::CObservation2DRangeScan>(scanLabel_);
  if (scan) {
    const ScanResult r = core_->process(*scan, increment);
    pose = r.pose;
    keyframe = r.keyframe;
  } else {
    pose = core_->predictOnly(increment);
    ++framesWithoutScan_;
  }
  frame.pose = mrpt::poses::CPose3D(pose);

  TrajectoryPose tp;
  tp.frameIndex = frame.index;
  tp.timestamp = frame.timestamp;
  if (tp.timestamp == mrpt::Clock::time_point{} && scan) tp.timestamp = scan->timestamp;
  tp.pose = *frame.pose;
  tp.keyframe = keyframe;
  trajectory_.append(tp);
}

void IcpOdometryLocalizer::save() {
  trajectory_.saveTum(joinPath(context().outputDir, "trajectory.tum"));
}

strata::Report IcpOdometryLocalizer::report() const {
  strata::Report r;
  if (!core_) return r;
  const Statistics& s = core_->statistics();
  r.numbers["frames"] = static_cast<double>(trajectory_.poses().size());
  r.numbers["frames_without_scan"] = static_cast<double>(framesWithoutScan_);
  r.numbers["scans"] = static_cast<double>(s.scans);
  r.numbers["keyframes"] = static_cast<double>(s.keyframes);
  r.numbers["icp_matches"] = static_cast<double>(s.matches);
  r.numbers["icp_accepted"] = static_cast<double>(s.accepted);
  r.numbers["failed_matches"] = static_cast<double>(s.failed());
  r.numbers["failed_low_goodness"] = static_cast<double>(s.lowGoodness);
  r.numbers["failed_gated"] = static_cast<double>(s.gated);
  r.numbers["scans_too_few_points"] = static_cast<double>(s.tooFewPoints);
  r.numbers["scans_skipped_stationary"] = static_cast<double>(s.stationarySkips);
  r.numbers["icp_retries"] = static_cast<double>(s.retries);
  r.numbers["icp_recovered_by_retry"] = static_cast<double>(s.recovered);
  r.numbers["local_map_resets"] = static_cast<double>(s.mapResets);
  r.numbers["scan_time_mean_ms"] = 1e3 * s.meanSeconds();
  r.numbers["scan_time_max_ms"] = 1e3 * s.maxSeconds;
  r.numbers["icp_goodness_mean"] = s.meanGoodness();
  r.numbers["icp_goodness_min"] = s.matches ? s.goodnessMin : 0.0;
  r.numbers["icp_iterations_mean"] =
      s.matches ? static_cast<double>(s.iterationsSum) / static_cast<double>(s.matches) : 0.0;
  r.texts["trajectory"] = "trajectory.tum";
  r.texts["scan_label"] = scanLabel_.empty() ? "(first 2D scan of each frame)" : scanLabel_;
  return r;
}

}  // namespace strata::icp_odometry

STRATA_EXPORT_PLUGINS(strata::pluginEntry<strata::icp_odometry::IcpOdometryLocalizer>(
    "icp_odometry", "1.0.0",
    "2D laser odometry: MRPT CICP against a sliding keyframe map, odometry as prior"))
