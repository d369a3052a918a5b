/// @file initial_segments.h
/// Sec. IV-B of the indoor omnistereo paper: initial vertical plane segments on the free space
/// boundary, left and right of the robot, searched every `interval` metres of travel.
#pragma once

#include "layers.h"

#include <array>
#include <vector>

namespace strata::layered_contours {

struct InitialOptions {
  double interval = 3.0;        ///< Sec. IV-B 2): positions every 3 m of travel
  double segmentLength = 0.75;  ///< Sec. IV-B 2): segments of about 75 cm
  double searchRange = 3.0;     ///< lateral search reach (the range data used is within 3 m)
  double step = 0.05;           ///< travel between two lateral searches, metres
  bool searchTail = true;       ///< also search the stretch after the last full interval
  /// Gap edges (splitAtFreeSpaceGaps): an edge with more than this fraction of its length deep
  /// in free space ends its contour; >= 1 never splits.
  double gapFreeFraction = 0.8;
  double gapClearance = 0.10;  ///< m; "deep" = farther than this from any cell that is not free
};

/// The control points of one side's chain of initial segments, in order of travel.
struct Chain {
  int side = +1;  ///< +1 left of the robot, -1 right
  std::vector<Point2> points;
};

/// The boundary point of `free` on one side of a pose: the centre of the first cell that is not
/// free along the ray perpendicular to the heading, within `range`; false when none is found.
bool lateralBoundary(const cv::Mat& free, const Raster& raster, const Pose2& pose, int side,
                     double range, Point2& hit);

/// Sec. IV-B: the start point on each side at the first position (1), then, when the robot
/// reaches position n (n * interval of travel), segments of about segmentLength along the
/// boundary between positions n - 2 and n - 1 (2). Returns the left chain, then the right one.
std::array<Chain, 2> detectInitialSegments(const cv::Mat& free, const Raster& raster,
                                           const std::vector<Pose2>& trajectory,
                                           const InitialOptions& options);

/// Sec. IV-B lists boundary points along the route but not what joins two of them that lie on
/// different obstacles (either side of a doorway, a desk and the wall behind it): the edge
/// between them crosses free space, and a plane segment there would be a wall that is not in
/// the world, one the robot would have driven through. Splits `chain` (pixels) at every edge
/// with more than `maxFreeFraction` of its samples (one per pixel of length) at free cells
/// farther than `clearancePx` from any cell that is not free (`freeDistance`, eq. 9's D_2 map);
/// pieces of a single point are dropped.
std::vector<std::vector<cv::Point>> splitAtFreeSpaceGaps(const std::vector<cv::Point>& chain,
                                                         const cv::Mat& freeDistance,
                                                         double maxFreeFraction,
                                                         double clearancePx);

}  // namespace strata::layered_contours
