/// @file obstacle_scan.h
/// The virtual obstacle scan (urban paper, Sec. II.E): per vertical raw scan, the object point
/// nearest to the robot whose height over ground is smaller than the robot height.
///
/// Height over ground, as the paper approximates it: the ground of column i is the straight
/// line (in the column's r-z plane) from the robot's foot point F = (r = 0, z = groundZ) to the
/// most distant ground point G_i of the column,
///
///   ground_i(r) = groundZ + (G_i,z - groundZ) * r / G_i,r      (flat, z = groundZ, without G_i),
///
/// and the height over ground of P is P_z - ground_i(P_r) (the line is extended beyond G_i).
/// An obstacle point is an object point (eq. 2) with a height over ground below the robot
/// height; the ray gets the smallest P_r of the column's obstacle points.
///
/// "Most distant ground point", two readings (`GroundFarPoint`):
/// - Farthest: the ground point (valid, not an object point) with the largest P_r: the paper
///   as written.
/// - Chained (default): the most distant ground point reachable from F through ground points
///   in row order, each step going outward (r increasing) and changing height by at most
///   H_min + tan(maxSlope) * dr. Eq. (2) leaves the lowest H_min of every object, and the
///   lowest points of anything with no point under it within R_max (a canopy over sparse far
///   ground, a car roof over its occluded body), classified as ground; as the far end of the
///   line such a point would tilt the ground of the whole column upwards and let canopies in.
///   The chain skips them.
#pragma once

#include "range_image.h"
#include "virtual_scan.h"

#include <cstdint>
#include <vector>

namespace strata::virtual_scans {

enum class GroundFarPoint { Chained, Farthest };

struct ObstacleParams {
  double robotHeight = 1.25;  ///< m
  double groundZ = 0.0;       ///< height of the robot's foot point in the robot frame (m)
  GroundFarPoint farPoint = GroundFarPoint::Chained;
  double maxSlopeRad = 10.0 * (M_PI / 180.0);  ///< chained: largest ground slope between points
  double stepTolerance = 0.15;  ///< chained: height change allowed on top of the slope (H_min)
};

struct ObstacleCounts {
  std::size_t points = 0;         ///< columns with an obstacle point
  std::size_t candidates = 0;     ///< object points below the robot height
  std::size_t columnsGround = 0;  ///< columns with a far ground point
};

/// `groundFar` (optional): per column, the pixel of G_i or -1.
ObstacleCounts extractObstacles(const RangeImage& image, const std::vector<std::uint8_t>& object,
                                const ObstacleParams& params, VirtualScan& out,
                                std::vector<std::int32_t>* groundFar = nullptr);

}  // namespace strata::virtual_scans
