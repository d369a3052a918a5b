/// @file options.h
/// The parameters of `network_slam`, composed from the groups of its components
/// (scan_params.h, idc_matcher_params.h, cicp_matcher_params.h, network_slam_params.h; defaults
/// in the components' option structs), the rules across groups, and the core objects built
/// from them.
#pragma once

#include "cicp_matcher.h"
#include "idc_matcher.h"
#include "network_slam.h"
#include "scan.h"

#include <strata/params.h>

#include <map>
#include <memory>
#include <string>

namespace strata::network_slam {

enum class MatcherKind { Idc, Cicp };

struct Options {
  std::string scanLabel;  ///< empty: the first 2D scan of each frame
  ScanFilter filter;
  MatcherKind matcher = MatcherKind::Idc;
  IdcOptions idc;
  CicpOptions cicp;
  SlamOptions slam;
  bool graphPng = true;
  double pngPixelsPerMetre = 20;
  bool pngScans = true;
};

strata::ParamSchema schema();

/// Options from validated parameters; throws ConfigError (naming the instance and key) for
/// combinations the schema cannot express.
Options optionsFromParams(const strata::Params& params);

/// The schema defaults with some keys overridden (for tests and benchmarks).
Options defaultOptions(const std::map<std::string, std::string>& overrides = {});

/// The matcher the options name.
std::unique_ptr<ScanMatcher> makeMatcher(const Options& options);

/// The SLAM engine with its matcher and solver. Throws std::invalid_argument like its parts.
std::unique_ptr<NetworkSlam> makeSlam(const Options& options);

}  // namespace strata::network_slam
