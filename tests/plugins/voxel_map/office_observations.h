/// @file office_observations.h
/// Test and benchmark input for voxel_map: robot poses along office.world's acquisition route,
/// with at each one a stereo range observation in the omnistereo_points contract built from the
/// simulator's true per-pixel ranges of the upper panorama plus stereo-like noise, and the
/// simulated LRF scan. Ground truth (true ranges) is kept for scoring.
#pragma once

#include "sim_world/scene.h"

#include <strata/camera_models.h>

#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/poses/CPose3D.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace strata::voxel_map::testdata {

/// Stereo-like errors of a range observation.
struct StereoNoise {
  double sigmaDisparity = 0.25;  ///< px: sigma_rho = rho^2 sigma_d / (f b)
  double directionPixels = 0.5;  ///< direction sigma in panorama columns
  double noMatch = 0.10;         ///< fraction of pixels without a match (range 0)
  double falseMatch = 0.02;      ///< fraction with a wrong range, uniform in [0.3, 1.5 r] m
  double maxRange = 15.0;        ///< farther true ranges give no match (m)
  /// Points at their true range and direction (no error drawn); the sigmas are reported as
  /// above: the map's model is unchanged, only its input is perfect.
  bool exactPoints = false;
};

struct OfficeFrame {
  mrpt::poses::CPose3D robot;
  mrpt::obs::CObservation3DRangeScan::Ptr stereo;
  mrpt::obs::CObservation2DRangeScan::Ptr lrf;
  std::vector<float> trueRange;       ///< upper panorama, row-major, 0 = nothing hit
  std::vector<std::uint8_t> matched;  ///< 1 where the stereo observation has a (true) match
  std::vector<double> lrfTrueRange;   ///< per beam, 0 = no return
};

struct OfficeData {
  std::unique_ptr<sim_world::Scene> scene;
  OmniStereoRig rig;
  mrpt::poses::CPose3D lrfPose;
  std::vector<OfficeFrame> frames;
};

/// The frames at every `step`-th of the route's positions (at most `count` of them).
OfficeData makeOffice(const std::string& worldFile, std::size_t step, std::size_t count,
                      const StereoNoise& noise, std::uint64_t seed);

}  // namespace strata::voxel_map::testdata
