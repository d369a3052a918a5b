/// @file icp_odometry.h
/// Incremental 2D laser odometry: each scan is registered with MRPT's CICP against a local point
/// map made of the last keyframe scans, starting from the odometry prediction.
///
/// Frames: the world frame is the frame of the initial pose (by default the robot pose of the
/// first scan). Poses are robot (base) poses; scans are placed with their own `sensorPose`.
#pragma once

#include <mrpt/core/bits_math.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/slam/CICP.h>

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace strata::icp_odometry {

/// How the pose is predicted for a scan that comes without an odometry increment.
enum class NoOdometryPrediction { ConstantVelocity, Identity };

/// CICP's settings as the plugin's defaults set them (MRPT's for the keys the plugin does not
/// expose; the covariance and the quality figure are skipped: they are not used).
mrpt::slam::CICP::TConfigParams defaultCicpParams();

/// Every setting of the odometry. The initializers are the plugin's defaults (tracking_params.cpp
/// and cicp_params.cpp bind each member to its key).
struct Options {
  /// Passed to CICP as is (algorithm, thresholds, ALFA, iterations, decimation, kernel, LM).
  mrpt::slam::CICP::TConfigParams icp = defaultCicpParams();

  double minRange = 0.05;      ///< m; shorter returns are dropped (robot body, dust)
  double maxRange = 30;        ///< m; longer returns are dropped (also beyond the scan's maxRange)
  double pointSpacing = 0.05;  ///< m; consecutive scan points closer than this are merged
  double keyframeDistance = 0.4;               ///< m travelled since the last keyframe to add one
  double keyframeAngle = mrpt::DEG2RAD(10.0);  ///< rad turned since the last keyframe to add one
  std::size_t localMapKeyframes = 60;          ///< keyframes in the sliding-window local map
  /// m; the local map keeps one point (the centroid) per square cell of this size (0 = all
  /// keyframe points).
  double mapVoxelSize = 0.08;
  double minGoodness = 0.6;  ///< CICP goodness (fraction of matched points) to accept a match
  double maxCorrectionDistance = 0.5;  ///< m; reject a match this far from the prediction
  double maxCorrectionAngle = mrpt::DEG2RAD(15.0);  ///< rad; reject a match turned this far
  std::size_t minScanPoints = 20;  ///< scans with fewer valid points are not matched
  /// When the match from the odometry prior is rejected, retry from the constant-velocity and
  /// the no-motion priors and from the prediction turned by ±k·retryHeadingStep
  /// (k = 1..retryHeadingCount); keep the accepted result with the highest goodness.
  bool retryPriors = true;
  double retryHeadingStep = mrpt::DEG2RAD(5.0);  ///< rad
  /// Also retry when the odometry-prior match is accepted with a goodness below this (a match
  /// trapped in a local minimum matches fewer points than the right one).
  double retryBelowGoodness = 0;
  std::size_t retryHeadingCount = 2;
  /// Consecutive rejected matches after which the local map restarts from the current scan
  /// (0 = never).
  std::size_t resetAfterFailures = 10;
  /// Skip ICP (dead-reckon) on a scan whose odometry increment, and the previous frame's, are
  /// within stationaryDistance / stationaryAngle: the robot stands still.
  bool skipWhenStationary = true;
  double stationaryDistance = 0.001;             ///< m
  double stationaryAngle = mrpt::DEG2RAD(0.05);  ///< rad
  NoOdometryPrediction noOdometry = NoOdometryPrediction::ConstantVelocity;
  mrpt::poses::CPose2D initialPose;  ///< world pose of the robot at the first scan
};

/// What happened to one scan.
struct ScanResult {
  mrpt::poses::CPose2D pose;        ///< estimated robot pose in the world frame
  mrpt::poses::CPose2D prediction;  ///< the prior (previous pose ⊕ odometry increment)
  bool matched = false;             ///< ICP ran (local map and scan were not empty)
  bool accepted = false;            ///< the ICP result was used (else the pose is the prediction)
  bool keyframe = false;            ///< the scan was added to the local map
  bool skipped = false;             ///< not matched: the odometry says the robot stands still
  double goodness = 0;              ///< CICP goodness in [0, 1] (0 when ICP did not run)
  unsigned iterations = 0;          ///< CICP iterations
  std::size_t points = 0;           ///< valid scan points used
  double seconds = 0;               ///< processing time of this scan (prediction, ICP, map update)
};

/// Running statistics, for reports.
struct Statistics {
  std::size_t scans = 0;            ///< scans processed
  std::size_t predictions = 0;      ///< frames without a scan (dead reckoning only)
  std::size_t matches = 0;          ///< scans on which ICP ran
  std::size_t accepted = 0;         ///< matches used
  std::size_t lowGoodness = 0;      ///< odometry-prior matches with goodness below minGoodness
  std::size_t gated = 0;            ///< odometry-prior matches too far from the prediction
  std::size_t tooFewPoints = 0;     ///< scans with fewer than minScanPoints valid points
  std::size_t keyframes = 0;        ///< keyframes created (the window keeps the last N)
  std::size_t retries = 0;          ///< extra ICP runs from alternative priors
  std::size_t recovered = 0;        ///< matches improved or saved by a retry
  std::size_t mapResets = 0;        ///< local map restarts after repeated failures
  std::size_t stationarySkips = 0;  ///< scans not matched because the robot stood still
  double totalSeconds = 0, maxSeconds = 0;  ///< per-scan processing time
  double goodnessSum = 0, goodnessMin = 1;  ///< over matches
  std::size_t iterationsSum = 0;            ///< over matches

  /// Matches whose odometry-prior result was rejected and no retry was accepted.
  std::size_t failed() const { return matches - accepted; }
  double meanSeconds() const { return scans ? totalSeconds / static_cast<double>(scans) : 0; }
  double meanGoodness() const { return matches ? goodnessSum / static_cast<double>(matches) : 0; }
};

/// Converts a scan to 2D points in the robot frame (sensorPose applied, z dropped), keeping valid
/// ranges within [minRange, min(maxRange, scan.maxRange)) and merging points closer than
/// `spacing` to the previously kept one.
void scanToPoints(const mrpt::obs::CObservation2DRangeScan& scan, double minRange, double maxRange,
                  double spacing, mrpt::maps::CSimplePointsMap& out);

class IcpOdometry {
 public:
  /// Throws std::invalid_argument for inconsistent options (checked again by the schema).
  explicit IcpOdometry(const Options& options);

  /// Register one scan. `odometryIncrement` is the robot motion since the previous call
  /// (robot frame), when the data has one.
  ScanResult process(const mrpt::obs::CObservation2DRangeScan& scan,
                     const std::optional<mrpt::poses::CPose2D>& odometryIncrement);

  /// Dead-reckon a frame without a usable scan; returns the predicted pose.
  mrpt::poses::CPose2D predictOnly(const std::optional<mrpt::poses::CPose2D>& odometryIncrement);

  /// Current robot pose estimate (the initial pose before the first call).
  const mrpt::poses::CPose2D& pose() const { return pose_; }
  const Statistics& statistics() const { return stats_; }
  /// The local map (world frame) the next scan is matched against.
  const mrpt::maps::CSimplePointsMap& localMap() const { return localMap_; }
  const Options& options() const { return options_; }

 private:
  enum class Verdict { Accepted, LowGoodness, Gated };
  struct Attempt {
    mrpt::poses::CPose2D pose;
    double goodness = 0;
    unsigned iterations = 0;
    Verdict verdict = Verdict::LowGoodness;
  };
  /// ICP from `prior`; the gate compares the result with the odometry `prediction`.
  Attempt match(const mrpt::poses::CPose2D& prior, const mrpt::poses::CPose2D& prediction);

  struct Keyframe {
    mrpt::poses::CPose2D pose;
    mrpt::maps::CSimplePointsMap points;  ///< robot frame
  };

  mrpt::poses::CPose2D predict(const std::optional<mrpt::poses::CPose2D>& increment) const;
  void advance(const mrpt::poses::CPose2D& newPose);
  void addKeyframe(const mrpt::maps::CSimplePointsMap& points);
  void rebuildLocalMap();

  Options options_;
  mrpt::slam::CICP icp_;
  mrpt::poses::CPose2D pose_;
  mrpt::poses::CPose2D lastIncrement_;  ///< last estimated motion (constant-velocity model)
  bool started_ = false;
  std::size_t consecutiveFailures_ = 0;
  bool previousStationary_ = false;
  std::deque<Keyframe> keyframes_;
  mrpt::maps::CSimplePointsMap localMap_;
  mrpt::maps::CSimplePointsMap scanPoints_;  ///< reused buffer
  struct Voxel {
    double x = 0, y = 0;
    int n = 0;
  };
  std::unordered_map<std::uint64_t, Voxel> voxels_;  ///< by strata::packCell2 key; reused
  std::vector<std::uint64_t> voxelOrder_;
  Statistics stats_;
};

}  // namespace strata::icp_odometry
