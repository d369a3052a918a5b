#include "scan_params.h"

namespace strata::network_slam {

const strata::ParamBinding<ScanFilter>& scanFilterBinding() {
  static const auto b =
      strata::ParamBinding<ScanFilter>()
          .real("min_range", &ScanFilter::minRange)
          .unitIs("m")
          .range(0, 100)
          .describe("drop returns shorter than this")
          .real("max_range", &ScanFilter::maxRange)
          .unitIs("m")
          .range(0.1, 1000)
          .describe(
              "drop returns longer than this (and those at or beyond the scan's own maxRange)")
          .real("point_spacing", &ScanFilter::pointSpacing)
          .unitIs("m")
          .range(0, 2)
          .describe("drop a scan point closer than this to the previous one kept")
          .real("join_distance", &ScanFilter::maxJoinDistance)
          .unitIs("m")
          .range(0, 10)
          .describe(
              "consecutive points closer than join_distance + join_range_factor * range lie on "
              "one surface: the reference polyline joins them")
          .real("join_range_factor", &ScanFilter::joinRangeFactor)
          .range(0, 10)
          .describe("range-proportional part of the joining distance (m per m of range)")
          .integer("join_gap_rays", &ScanFilter::maxJoinGap)
          .range(0, 100)
          .describe(
              "consecutive points with up to this many invalid rays between them may still be "
              "joined (the range-proportional part grows with the rays spanned); 0: an invalid "
              "ray breaks the polyline. For virtual scans binned finer than their raw scans "
              "(virtual_scans' ray_step)");
  return b;
}

}  // namespace strata::network_slam
