/// @file options.h
/// The parameters of icp_odometry, composed from its groups (tracking_params.h, cicp_params.h;
/// defaults in the core's Options), the rules across keys, and the plugin's own settings.
#pragma once

#include "icp_odometry.h"

#include <strata/params.h>

#include <map>
#include <string>

namespace strata::icp_odometry {

/// What the plugin reads: the scan it matches and the core's options.
struct Settings {
  std::string scanLabel;  ///< empty: the first 2D scan of each frame
  Options odometry;
};

/// Every parameter with its unit, range and default.
strata::ParamSchema schema();

/// Settings from validated parameters (angles given in degrees are converted to radians).
/// Throws ConfigError naming the instance for combinations the schema cannot express.
Settings settingsFromParams(const strata::Params& params);

/// The core's options of settingsFromParams().
Options optionsFromParams(const strata::Params& params);

/// The schema defaults as Options (for tests and tools that run the core directly), with
/// optional overrides given as textual parameter values.
Options defaultOptions(const std::map<std::string, std::string>& overrides = {});

}  // namespace strata::icp_odometry
