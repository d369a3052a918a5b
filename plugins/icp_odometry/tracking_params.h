/// @file tracking_params.h
/// The keys of the odometry's own settings (Options but its CICP settings): scan filter, local
/// map and keyframes, prior, match acceptance and recovery, standing still.
#pragma once

#include "icp_odometry.h"

#include <strata/param_binding.h>

namespace strata::icp_odometry {

const strata::ParamBinding<Options>& trackingBinding();

}  // namespace strata::icp_odometry
