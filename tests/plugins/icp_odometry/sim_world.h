// A synthetic indoor world for icp_odometry tests: a walled room with boxes and pillars as an
// occupancy grid, a known closed path through it, simulated 180-beam scans and odometry with a
// deterministic bias and noise.
#pragma once

#include "laser_test_world.h"

#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/random/RandomGenerators.h>

#include <cmath>
#include <random>
#include <vector>

namespace strata::icp_odometry::sim {

/// The room: 16 m x 12 m, 2 cm cells, free inside, with walls, boxes and pillars so that every
/// scan constrains all three degrees of freedom.
inline mrpt::maps::COccupancyGridMap2D makeRoom() {
  mrpt::maps::COccupancyGridMap2D grid;
  grid.setSize(-2.0f, 18.0f, -2.0f, 14.0f, 0.02f, 1.0f);
  auto box = [&](double x0, double y0, double x1, double y1) {
    for (int cx = grid.x2idx(x0); cx <= grid.x2idx(x1); ++cx)
      for (int cy = grid.y2idx(y0); cy <= grid.y2idx(y1); ++cy) grid.setCell(cx, cy, 0.0f);
  };
  box(-0.1, -0.1, 16.1, 0.0);  // walls
  box(-0.1, 12.0, 16.1, 12.1);
  box(-0.1, -0.1, 0.0, 12.1);
  box(16.0, -0.1, 16.1, 12.1);
  box(5.0, 4.0, 11.0, 8.0);   // central block the path goes around
  box(3.0, 10.5, 3.6, 12.0);  // wall stubs and pillars
  box(12.0, 0.0, 12.5, 1.2);
  box(14.5, 6.0, 16.0, 6.4);
  box(1.5, 5.5, 1.9, 5.9);
  box(13.8, 9.5, 14.2, 9.9);
  box(8.0, 10.8, 8.3, 11.1);
  return grid;
}

/// A closed loop around the central block (about 30 m), sampled every `step` metres, with the
/// heading following the path: straight sides at x in [3, 13], y in [2, 10], corner radius 1.5 m.
inline std::vector<mrpt::poses::CPose2D> loopPath(double step = 0.1) {
  return strata::testing::roundedRectanglePath(3, 2, 13, 10, 1.5, step);
}

using strata::testing::seedScanNoise;

/// A 180-beam, 180° scan (20 m range) simulated at `pose` with Gaussian range noise.
inline mrpt::obs::CObservation2DRangeScan simulateScan(const mrpt::maps::COccupancyGridMap2D& grid,
                                                       const mrpt::poses::CPose2D& pose,
                                                       double rangeNoise = 0.01) {
  return strata::testing::simulateScan(grid, pose, 20.0, rangeNoise);
}

/// Odometry increments for a path: the true increments with a 4 % scale error, a heading bias
/// of 1.5° per metre and per-step Gaussian noise, from a fixed seed.
inline std::vector<mrpt::poses::CPose2D> noisyOdometry(
    const std::vector<mrpt::poses::CPose2D>& path, unsigned seed = 7) {
  return strata::testing::driftingOdometry(path, {1.04, 0.026, 0.005, 0.002}, seed);
}

}  // namespace strata::icp_odometry::sim
