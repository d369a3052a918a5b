/// @file sensor_params.h
/// The parameters of `omnistereo_points`: input and output, the matcher (MatcherParams), the
/// triangulation's limits and uncertainty (TriangulationParams), pictures. Each key is bound to
/// the member it fills; the defaults are the structs' initializers.
#pragma once

#include "disparity.h"
#include "triangulation.h"

#include <strata/param_binding.h>

#include <string>
#include <vector>

namespace strata::omnistereo_points {

enum class MissingInput { Skip, Error };

/// Everything the sensor reads.
struct SensorSettings {
  std::string inputLabel;  ///< empty: the first CObservationStereoImages
  MissingInput missingInput = MissingInput::Skip;
  std::string outputLabel = "OMNI_POINTS";
  float rangeUnits = 0.001f;  ///< m per unit of the uint16 range image
  MatcherParams matcher;
  int opencvThreads = -1;  ///< cv::setNumThreads() at configure; -1: leave OpenCV's setting
  /// `maxRange` 0: all the range image can hold (the plugin resolves it from rangeUnits).
  TriangulationParams triangulation;
  std::vector<std::string> debugFrames;  ///< frame indices or "all"
};

const strata::ParamBinding<SensorSettings>& sensorBinding();

}  // namespace strata::omnistereo_points
