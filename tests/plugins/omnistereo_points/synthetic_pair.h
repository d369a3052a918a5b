/// @file synthetic_pair.h
/// Analytic omnistereo pairs for the unit tests: the rig inside a textured vertical cylinder
/// whose radius may change with the azimuth (sectors nearer or farther), so that every pixel's
/// true range and disparity are known exactly.
#pragma once

#include <strata/camera_models.h>

#include <mrpt/obs/CObservationStereoImages.h>

#include <opencv2/core.hpp>

#include <cstdint>
#include <functional>
#include <vector>

namespace synth {

struct PairConfig {
  strata::OmniStereoRig rig;  ///< 720 x 100, 60 deg, b = 0.30 m, lower camera at 1 m
  /// Wall distance from the rig axis as a function of azimuth (rad).
  std::function<double(double)> radius = [](double) { return 2.5; };
  double noiseSigma = 2.0;  ///< grey levels
  std::uint64_t seed = 1;
  bool textured = true;       ///< false: a uniform grey wall (nothing to match)
  bool uncorrelated = false;  ///< true: the lower image shows another texture
};

struct Pair {
  strata::OmniStereoRig rig;
  cv::Mat upper, lower;              ///< 8-bit grey H x W
  std::vector<float> trueRange;      ///< upper pixel (v * W + u): range from the upper centre (m)
  std::vector<float> trueDisparity;  ///< rows, v_upper - v_lower
};

Pair makePair(const PairConfig& config);

/// The pair as the observation sim_omnistereo writes (RGB images when `colour`).
mrpt::obs::CObservationStereoImages::Ptr toObservation(const Pair& pair, bool colour,
                                                       double timestamp = 1.7e9);

}  // namespace synth
