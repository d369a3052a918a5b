/// @file idc_matcher_params.h
/// The keys of IdcOptions: the match quality shared by both matchers (inlier_distance,
/// min_sigma) and IDC's own (idc_*).
#pragma once

#include "idc_matcher.h"

#include <strata/param_binding.h>

namespace strata::network_slam {

const strata::ParamBinding<IdcOptions>& idcBinding();

}  // namespace strata::network_slam
