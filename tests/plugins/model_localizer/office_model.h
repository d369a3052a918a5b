/// @file office_model.h
/// Test support: the indoor model files a perfect modelling run would write for a simulated
/// world (the world's true walls and furniture as vertical quads per layer, textures rendered by
/// the simulator, candidates = the acquisition route's positions), and omnistereo points from
/// the simulator's true per-pixel ranges with a stereo-like range noise. Used by the tests and
/// the benchmark of model_localizer; needs strata_sim_world_core.
#pragma once

#include "model_localizer/model_files.h"

#include "sim_world/omnistereo.h"
#include "sim_world/scene.h"

#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/poses/CPose3D.h>

#include <string>
#include <vector>

namespace strata::model_localizer::testing {

struct TrueModelOptions {
  double maxPieceLength = 0.75;  ///< m; quads are split like the paper's ~75 cm segments
  double lrfHeight = 0.35;       ///< m; layer 0 holds what the LRF plane crosses
  double layerBounds[4] = {0.60, 0.85, 1.20, 1.60};
  int textureRenderSize = 64;      ///< texels rendered per side, scaled up to 256
  double textureFootprint = 0.02;  ///< m; texture filtering like a panorama pixel at ~2 m
  bool textures = true;
};

/// Vertical quads of every upright box (and octagons of upright cylinders of radius >= 4 cm) of
/// the world's walls, doors and furniture, per layer: layer 0 for solids crossing the LRF
/// height (z from the solid's bottom to min(top, 0.60)), layers 1..3 for the parts inside each
/// band. a -> b runs counter-clockwise around the solid (the outward side is on the right).
std::vector<ModelSegment> trueSegments(const sim_world::Scene& scene,
                                       const TrueModelOptions& options = {});

/// The positions of a route as candidate points (every `every`-th).
std::vector<Candidate> routeCandidates(const sim_world::World& world, const std::string& route);

/// An omnistereo point cloud as omnistereo_points writes it (CObservation3DRangeScan labelled
/// `label`, points3D in the upper camera frame, sensorPose = upper camera), from the true
/// ranges of the upper panorama rendered at `truePose`, every `stride`-th pixel, with Gaussian
/// noise on the horizontal distance of sigma = rho^2 / (f * baseline) * disparitySigma.
mrpt::obs::CObservation3DRangeScan::Ptr truthStereoPoints(const sim_world::Scene& scene,
                                                          const mrpt::poses::CPose3D& truePose,
                                                          const OmniStereoRig& rig,
                                                          double disparitySigma, std::uint64_t seed,
                                                          int stride = 2,
                                                          const std::string& label = "OMNI_POINTS");

}  // namespace strata::model_localizer::testing
