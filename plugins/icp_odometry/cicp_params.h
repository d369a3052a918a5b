/// @file cicp_params.h
/// The keys of MRPT's CICP settings (Options::icp): algorithm, iterations, thresholds, kernel,
/// Levenberg-Marquardt.
#pragma once

#include <strata/param_binding.h>

#include <mrpt/slam/CICP.h>

namespace strata::icp_odometry {

const strata::ParamBinding<mrpt::slam::CICP::TConfigParams>& cicpBinding();

}  // namespace strata::icp_odometry
