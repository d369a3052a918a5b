#include "tracking_params.h"

namespace strata::icp_odometry {

namespace {

using Binding = strata::ParamBinding<Options>;

Binding scanAndMapKeys() {
  return Binding()
      .real("min_range", &Options::minRange)
      .unitIs("m")
      .range(0, 100)
      .describe("drop returns shorter than this (robot body, dust)")
      .real("max_range", &Options::maxRange)
      .unitIs("m")
      .range(0.1, 1000)
      .describe("drop returns longer than this (and those beyond the scan's own maxRange)")
      .real("point_spacing", &Options::pointSpacing)
      .unitIs("m")
      .range(0, 2)
      .describe("merge consecutive scan points closer than this before matching")
      .integer("min_scan_points", &Options::minScanPoints)
      .range(1, 100000)
      .describe("scans with fewer valid points are dead-reckoned and not added to the map")
      .real("keyframe_distance", &Options::keyframeDistance)
      .unitIs("m")
      .range(0, 100)
      .describe(
          "distance travelled since the last keyframe that adds the current scan to the local map")
      .angle("keyframe_angle", &Options::keyframeAngle)
      .unitIs("deg")
      .range(0, 360)
      .describe(
          "heading change since the last keyframe that adds the current scan to the local map")
      .integer("local_map_keyframes", &Options::localMapKeyframes)
      .range(1, 10000)
      .describe("number of most recent keyframe scans forming the local map matched against")
      .real("map_voxel_size", &Options::mapVoxelSize)
      .unitIs("m")
      .range(0, 10)
      .describe(
          "the local map keeps one point (the centroid) per square cell of this size (0 = keep "
          "all keyframe points); smaller, faster KD-tree")
      .choice("prediction_without_odometry", &Options::noOdometry,
              {{"constant_velocity", NoOdometryPrediction::ConstantVelocity},
               {"identity", NoOdometryPrediction::Identity}})
      .describe("motion prior for frames without an odometry increment")
      .pose2d("initial_pose", &Options::initialPose)
      .describe("world pose of the robot at the first frame");
}

Binding acceptanceKeys() {
  return Binding()
      .real("min_goodness", &Options::minGoodness)
      .range(0, 1)
      .describe(
          "minimum CICP goodness (fraction of scan points with a correspondence) to accept a "
          "match")
      .real("max_correction_distance", &Options::maxCorrectionDistance)
      .unitIs("m")
      .range(0, 100)
      .describe(
          "reject a match whose position differs from the odometry prediction by more than this")
      .angle("max_correction_angle", &Options::maxCorrectionAngle)
      .unitIs("deg")
      .range(0, 180)
      .describe(
          "reject a match whose heading differs from the odometry prediction by more than this")
      .boolean("retry_priors", &Options::retryPriors)
      .describe(
          "when the match from the odometry prior is rejected, retry from the constant-velocity "
          "and no-motion priors and from the prediction turned by +-k*retry_heading_step")
      .real("retry_below_goodness", &Options::retryBelowGoodness)
      .range(0, 1)
      .describe(
          "also retry when the odometry-prior match is accepted with a goodness below this and "
          "keep "
          "the retry with the highest goodness (0 = off; helps data without odometry, where a "
          "constant-velocity prior can trap ICP in a local minimum at the start of turns)")
      .angle("retry_heading_step", &Options::retryHeadingStep)
      .unitIs("deg")
      .range(0.1, 90)
      .describe("heading offset between the turned priors of a retry")
      .integer("retry_heading_count", &Options::retryHeadingCount)
      .range(0, 20)
      .describe("turned priors on each side of the odometry prediction in a retry")
      .integer("reset_after_failures", &Options::resetAfterFailures)
      .range(0, 1000000)
      .describe(
          "consecutive rejected matches after which the local map restarts from the current "
          "scan (0 = never)")
      .boolean("skip_when_stationary", &Options::skipWhenStationary)
      .describe(
          "dead-reckon, without ICP, scans taken while the odometry reports no motion for two "
          "frames in a row")
      .real("stationary_distance", &Options::stationaryDistance)
      .unitIs("m")
      .range(0, 1)
      .describe("odometry translation per frame up to which the robot counts as standing still")
      .angle("stationary_angle", &Options::stationaryAngle)
      .unitIs("deg")
      .range(0, 10)
      .describe("odometry rotation per frame up to which the robot counts as standing still");
}

}  // namespace

const strata::ParamBinding<Options>& trackingBinding() {
  static const auto b = Binding().append(scanAndMapKeys()).append(acceptanceKeys());
  return b;
}

}  // namespace strata::icp_odometry
