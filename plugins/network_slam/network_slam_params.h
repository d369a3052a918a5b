/// @file network_slam_params.h
/// The keys of SlamOptions: nodes, match acceptance, edges, loop closure (local and wide-basin),
/// the network solver. Two bindings, because the plugin's key order puts the matchers' keys
/// between the node keys and the rest.
#pragma once

#include "network_slam.h"

#include <strata/param_binding.h>

namespace strata::network_slam {

/// min_scan_points, node_policy, node_distance, node_angle.
const strata::ParamBinding<SlamOptions>& slamNodeBinding();

/// Acceptance, edges, loop closure, wide_*, solver, optimise_*, final_iterations, initial_pose.
const strata::ParamBinding<SlamOptions>& slamNetworkBinding();

}  // namespace strata::network_slam
