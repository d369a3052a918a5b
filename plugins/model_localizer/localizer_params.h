/// @file localizer_params.h
/// The parameters of `model_localizer`: the geometry and texture matching groups (bound to the
/// core's options) and the plugin's own keys (model, candidates, observations, evaluation).
#pragma once

#include "localizer_core.h"

#include <strata/param_binding.h>

#include <string>

namespace strata::model_localizer {

/// The core's defaults (the paper's) with the plugin's two departures: a capped geometry SAD
/// (bin_difference_cap 0.6 m) and a texture yaw search (12 deg).
LocalizerOptions pluginCoreDefaults();

/// Everything the plugin reads. `core.hypothesisSeparation` (bins) and `core.textureRows`
/// are derived from the keys by the plugin.
struct LocalizerSettings {
  std::string modelDir;                 ///< textured_model's output folder (required)
  std::string candidates = "all";       ///< "all" or a count of candidates.tum's points
  int kept = 20;                        ///< candidates kept for the texture matching
  int localFrames = 10;                 ///< frames of the local 3D map (Sec. VII)
  double hypothesisSeparationDeg = 30;  ///< deg between two orientation hypotheses
  int yawRefineBins = 3;
  double correctDistance = 1.5;  ///< m (Sec. VII)
  std::string tableRows = "50/5, 50/10, 100/10, 100/20";
  std::string scanLabel, pointsLabel = "OMNI_POINTS", imageLabel;
  int pointStride = 1;
  bool useLrf = true, useStereo = true, useTexture = true;
  LocalizerOptions core = pluginCoreDefaults();
};

const strata::ParamBinding<LocalizerSettings>& localizerBinding();

}  // namespace strata::model_localizer
