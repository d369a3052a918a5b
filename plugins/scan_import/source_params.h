/// @file source_params.h
/// The parameters of uos_source and pointcloud_source, each bound once to the setting it fills
/// (strata::ParamBinding). The defaults are the initializers of the settings below and of the
/// core's option structs they hold; where a source departs from the core's default, the
/// settings' initializer says so (uos_source's 0.25 m min_range, pointcloud_source's output).
#pragma once

#include "cloud_sequence.h"
#include "plugin.h"
#include "uos_sequence.h"

#include <strata/param_binding.h>
#include <strata/params.h>

#include <string>

namespace strata::scan_import {

/// Everything uos_source reads.
struct UosSettings {
  /// The 3dtk_uos sample scans hold 1,751-1,933 returns within 0.25 m, on the robot's body.
  UosSequenceOptions sequence = [] {
    UosSequenceOptions o;
    o.filter.minRange = 0.25;
    return o;
  }();
  ScanFrameBuilder::Settings frames;  ///< output range_scan
  bool checkUnits = true;             ///< false: no median-range check of the unit
  /// m: returns at or beyond are no return; 0: found in each scan; -1: none (sets the filter).
  double noReturnRange = 0;
  std::string scannerCentre = "auto";  ///< "auto" or "height offset" (m), parsed in configure
};

/// Everything pointcloud_source reads.
struct CloudSettings {
  CloudSequenceOptions sequence;
  ScanFrameBuilder::Settings frames = [] {
    ScanFrameBuilder::Settings f;
    f.output = OutputKind::Auto;  // a range scan only for a scan with a range image
    return f;
  }();
  double noReturnRange = -1;  ///< as UosSettings::noReturnRange (zeros are always no return)
  std::string scannerCentre = "auto";
};

const ParamBinding<UosSettings>& uosBinding();
const ParamBinding<CloudSettings>& cloudBinding();

/// The bindings' read() and what they cannot express: the no-return range into the filter, the
/// scanner centre parsed, the unit check, and the rules across keys. Throws ConfigError naming
/// `configFile`, the section and the key.
UosSettings readUosSettings(const Params& params, const std::string& configFile);
CloudSettings readCloudSettings(const Params& params, const std::string& configFile);

}  // namespace strata::scan_import
