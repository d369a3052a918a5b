/// @file sensor_params.h
/// The parameters of `virtual_scans`: input and output, the scan adapter, the perception
/// stages of the urban paper's Sec. II (segmentation, classification, landmark and obstacle
/// scans), pictures. Each key is bound to the member it fills; the defaults are the structs'
/// initializers.
#pragma once

#include "debug_images.h"
#include "perception.h"
#include "scan_adapter.h"

#include <strata/param_binding.h>

#include <string>
#include <vector>

namespace strata::virtual_scans {

enum class MissingInput { Skip, Error };

/// Everything the sensor reads.
struct SensorSettings {
  std::string inputLabel;  ///< empty: the first organised 3D scan
  MissingInput missingInput = MissingInput::Skip;
  std::string landmarkLabel = "LANDMARK_SCAN";
  std::string obstacleLabel = "OBSTACLE_SCAN";
  double rayStep = 0;  ///< rad; 0: a quarter of the raw-scan step
  AdapterOptions adapter;
  /// Degrees, as given ("lowest highest" or one per ring); the plugin parses it into
  /// adapter.rotatingElevationsRad.
  std::string rotatingElevations;
  PerceptionParams perception;
  std::vector<std::string> debugFrames;  ///< frame indices or "all"
  DebugImageOptions debug;
};

const strata::ParamBinding<SensorSettings>& sensorBinding();

}  // namespace strata::virtual_scans
