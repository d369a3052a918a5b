/// @file scan_params.h
/// The keys of ScanFilter (which returns become points, how the reference polyline is joined).
#pragma once

#include "scan.h"

#include <strata/param_binding.h>

namespace strata::network_slam {

/// min_range, max_range, point_spacing, join_distance, join_range_factor, join_gap_rays.
const strata::ParamBinding<ScanFilter>& scanFilterBinding();

}  // namespace strata::network_slam
