#include "options.h"

#include "cicp_params.h"
#include "tracking_params.h"

#include <strata/errors.h>
#include <strata/param_binding.h>

namespace strata::icp_odometry {

namespace {

const strata::ParamBinding<Settings>& settingsBinding() {
  static const auto odometry =
      strata::ParamBinding<Options>().append(trackingBinding()).group(&Options::icp, cicpBinding());
  static const auto b =
      strata::ParamBinding<Settings>()
          .string("scan_label", &Settings::scanLabel)
          .describe("sensorLabel of the 2D scan to use; empty = the first 2D scan of each frame")
          .group(&Settings::odometry, odometry);
  return b;
}

}  // namespace

strata::ParamSchema schema() {
  strata::ParamSchema s;
  settingsBinding().declare(s);
  return s;
}

Settings settingsFromParams(const strata::Params& p) {
  Settings s = settingsBinding().read(p);
  const Options& o = s.odometry;
  if (o.icp.smallestThresholdDist > o.icp.thresholdDist)
    throw ConfigError("", p.instance(), "smallest_threshold_dist",
                      "must not exceed threshold_dist (" + std::to_string(o.icp.thresholdDist) +
                          " m): ICP would stop before its first threshold reduction");
  if (o.minRange >= o.maxRange)
    throw ConfigError("", p.instance(), "min_range", "must be below max_range");
  return s;
}

Options optionsFromParams(const strata::Params& p) { return settingsFromParams(p).odometry; }

Options defaultOptions(const std::map<std::string, std::string>& overrides) {
  static const strata::ParamSchema s = schema();
  return optionsFromParams(strata::resolveParams(s, overrides, "icp_odometry", "<defaults>", ""));
}

}  // namespace strata::icp_odometry
