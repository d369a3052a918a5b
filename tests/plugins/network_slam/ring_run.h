// The network_slam plugin driven over the simulated ring of loop_world.h (for the tests of
// test_network_slam.cpp and test_network_slam_wide.cpp): frames with a simulated scan, drifting
// odometry and ground truth, the run's trajectory, report and network.
#pragma once

#include "loop_world.h"
#include "network_slam/options.h"
#include "network_slam/plugin.h"
#include "network_slam/pose_graph.h"
#include "network_slam/scan.h"

#include <strata/evaluation.h>
#include <strata/testing.h>

#include <gtest/gtest.h>
#include <mrpt/core/bits_math.h>
#include <mrpt/math/wrap2pi.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace strata::network_slam::testring {

using mrpt::poses::CPose2D;

inline ScanFilter defaultFilter() { return defaultOptions().filter; }

/// A simulated scan of `grid` at `pose` as the matchers see it.
inline Scan2D simulated(const mrpt::maps::COccupancyGridMap2D& grid, const CPose2D& pose,
                        double noise = 0.0) {
  const auto obs = testworld::simulateScan(grid, pose, noise);
  return makeScan(obs, defaultFilter());
}

inline double translationError(const CPose2D& a, const CPose2D& b) {
  return std::hypot(a.x() - b.x(), a.y() - b.y());
}
inline double angleErrorDeg(const CPose2D& a, const CPose2D& b) {
  return std::abs(mrpt::RAD2DEG(mrpt::math::wrapToPi(a.phi() - b.phi())));
}

/// The direction of translation (unit, in the edge's `from` frame) along which an edge says
/// nothing (a ridge closure: its information there is nil), if any.
inline std::optional<Eigen::Vector2d> freeDirection(const GraphEdge& e) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(e.information.topLeftCorner<2, 2>());
  if (eigen.eigenvalues()(0) > 1e-6 * eigen.eigenvalues()(1)) return std::nullopt;
  return eigen.eigenvectors().col(0);
}

/// Translation error of an edge's measurement against the true relative pose, across its free
/// direction for a ridge closure (what the edge claims to know).
inline double edgeError(const GraphEdge& e, const CPose2D& truth) {
  Eigen::Vector2d d(e.measurement.x() - truth.x(), e.measurement.y() - truth.y());
  if (const auto free = freeDirection(e)) d -= d.dot(*free) * *free;
  return d.norm();
}

struct RingRun {
  std::vector<StampedPose> estimate, truth, odometry;
  Report report;
  std::size_t revision = 0;
  std::string outputDir;
  std::vector<CPose2D> path;
  PoseGraph graph;  ///< the final network
  /// m, largest error of a loop-closure edge (edgeError: across a ridge closure's free
  /// direction).
  double worstLoopError = 0;
};

inline Frame makeFrame(std::size_t i, double t, const mrpt::obs::CObservation2DRangeScan* scan,
                       const std::optional<CPose2D>& increment, const CPose2D& truth) {
  Frame f;
  f.index = i;
  f.timestamp = mrpt::Clock::fromDouble(t);
  f.sourceRecord = "sim#" + std::to_string(i);
  if (scan) {
    auto obs = std::make_shared<mrpt::obs::CObservation2DRangeScan>(*scan);
    obs->timestamp = f.timestamp;
    f.observations.insert(obs);
  }
  if (increment) {
    mrpt::poses::CPose3DPDFGaussian inc;
    inc.mean = mrpt::poses::CPose3D(*increment);
    f.odometryIncrement = inc;
  }
  f.groundTruth = mrpt::poses::CPose3D(truth);
  return f;
}

/// `laps` of the ring path from its `startAt`-th pose (`step` m apart), with odometry of
/// `errors` (default: testworld::driftingOdometry), in `world` (default: the ring).
inline RingRun runRing(const std::map<std::string, std::string>& params, double laps = 1.15,
                       const strata::testing::OdometryErrors* errors = nullptr,
                       const mrpt::maps::COccupancyGridMap2D* world = nullptr,
                       std::size_t startAt = 0, double step = 0.15) {
  const auto grid = world ? *world : testworld::makeRing();
  testworld::seedNoise(21);
  const double lap = 2 * 29.0 + 2 * 19.0 + 2 * M_PI;  // the ring path's length (m)
  auto path = testworld::ringPath(step, laps + static_cast<double>(startAt) * step / lap);
  path.erase(path.begin(), path.begin() + static_cast<long>(startAt));
  const auto odo = errors ? strata::testing::driftingOdometry(path, *errors, 4)
                          : testworld::driftingOdometry(path, 4);
  strata::testing::Harness<NetworkSlamLocalizer> h(params);
  RingRun run;
  CPose2D dead = path.front();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const double t = 100.0 + 0.2 * step / 0.15 * static_cast<double>(i);
    const auto scan = testworld::simulateScan(grid, path[i], 0.01);
    std::optional<CPose2D> inc;
    if (i > 0) {
      inc = odo[i - 1];
      dead = dead + odo[i - 1];
    }
    Frame f = makeFrame(i, t, &scan, inc, path[i]);
    h.plugin().process(f);
    EXPECT_TRUE(f.pose.has_value());
    run.truth.push_back({t, mrpt::poses::CPose3D(path[i])});
    run.odometry.push_back({t, mrpt::poses::CPose3D(dead)});
  }
  h.finish();
  run.estimate = stampedPoses(h.plugin().trajectory());
  run.report = h.plugin().report();
  run.revision = h.plugin().trajectory().revision();
  run.outputDir = h.outputDir();
  run.path = path;
  run.graph = h.plugin().core().graph();
  for (const GraphEdge& e : run.graph.edges()) {
    if (e.kind != EdgeKind::LoopClosure) continue;
    const auto& nodes = run.graph.nodes();
    const CPose2D truth = path[nodes[e.to].frame] - path[nodes[e.from].frame];
    run.worstLoopError = std::max(run.worstLoopError, edgeError(e, truth));
  }
  return run;
}

}  // namespace strata::network_slam::testring
