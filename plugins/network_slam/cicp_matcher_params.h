/// @file cicp_matcher_params.h
/// The keys of CicpOptions (matcher = icp): MRPT's CICP settings (icp_*) and the reference
/// polyline's fill (icp_fill_*).
#pragma once

#include "cicp_matcher.h"

#include <strata/param_binding.h>

namespace strata::network_slam {

const strata::ParamBinding<CicpOptions>& cicpBinding();

}  // namespace strata::network_slam
