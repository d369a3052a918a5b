/// @file scan.h
/// A 2D range scan prepared for scan matching: its points in the robot frame, in beam order,
/// and which consecutive points belong to one surface (joined by a polyline segment).
///
/// Lu & Milios (1997a, "Robot pose estimation in unknown environments by matching 2D range
/// scans", J. Intelligent and Robotic Systems 18) treat the reference scan as the polyline through
/// its points, so that a correspondence can fall between two samples; `joined` says where that
/// polyline is continuous (not across a depth jump or a gap in the scan).
#pragma once

#include <mrpt/obs/CObservation2DRangeScan.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace strata::network_slam {

/// Points of one scan in the robot (base) frame, in beam order. Metres.
struct Scan2D {
  std::vector<Eigen::Vector2d> points;
  /// `joined[i]` (size points.size(), last entry always 0): points i and i+1 are consecutive
  /// beams on one surface, so the segment between them is part of the scan's polyline.
  std::vector<std::uint8_t> joined;

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
};

/// Which returns of a range scan become points, and how the polyline is built. The initializers
/// are the plugin's defaults (scan_params.cpp binds each member to its key).
struct ScanFilter {
  double minRange = 0.05;  ///< m; shorter returns are dropped
  double maxRange = 40;  ///< m; longer returns are dropped (also at or beyond the scan's maxRange)
  /// m; a point closer than this to the previously kept point is dropped (0 = keep all).
  double pointSpacing = 0.02;
  /// Two consecutive kept points are joined when their distance is at most
  /// `maxJoinDistance + joinRangeFactor * range` (range of the nearer point): a fixed part for
  /// the noise and a part growing with the beam spacing at that range.
  double maxJoinDistance = 0.1;   ///< m
  double joinRangeFactor = 0.05;  ///< m per m of range
  /// Invalid rays that may lie between two joined points of a range scan (0: none); across g of
  /// them the range-proportional part is (g + 1) joinRangeFactor.
  std::size_t maxJoinGap = 0;
};

/// The points of `scan` (its sensorPose applied, z dropped) that pass `filter`, in beam order.
/// Invalid rays, non-finite or non-positive ranges are skipped. More than `maxJoinGap` skipped
/// rays in a row break the polyline (the points on both sides of them are not joined).
Scan2D makeScan(const mrpt::obs::CObservation2DRangeScan& scan, const ScanFilter& filter);

/// A scan from points already in the robot frame (beam order); consecutive points are joined
/// by the same rule as makeScan() (ranges measured from the robot origin).
Scan2D makeScan(const std::vector<Eigen::Vector2d>& points, const ScanFilter& filter);

}  // namespace strata::network_slam
