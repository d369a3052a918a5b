/// @file observations.h
/// The two inputs of the obstacle map (indoor paper Sec. III) as measured rays in the world
/// frame: omnidirectional stereo points (CObservation3DRangeScan in the cylindrical range image
/// layout of strata/camera_models.h) and the LRF (CObservation2DRangeScan at 35 cm), each
/// with its own uncertainty. Only data within `maxRange` of the robot is used (Sec. III:
/// 3 m), measured horizontally from the robot's position.
#pragma once

#include "labeling.h"

#include <mrpt/core/bits_math.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/poses/CPose3D.h>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace strata::voxel_map {

/// Bad observation content; the message says what and where (pixel, beam, layer).
class ObservationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RayOptions {
  double maxRange = 3.0;  ///< m, horizontal distance from the robot (Sec. III)
  /// Points beyond maxRange still clear the voxels before it (else they are dropped).
  bool farPointsFree = false;
  /// Stereo range sigma when the observation has no "sigma_range" layer and stdError <= 0 (m).
  double stereoSigmaRange = 0.05;
  /// Stereo direction sigma when there is no "sigma_direction_urad" layer (rad).
  double stereoSigmaDirection = mrpt::DEG2RAD(0.25);
  double lrfSigmaRange = 0.01;                      ///< m
  double lrfSigmaDirection = mrpt::DEG2RAD(0.125);  ///< rad: a quarter of 0.5 deg beams
  /// LRF beams without a return clear their ray up to maxRange (the paper's "unknown for no
  /// match" is stated for stereo only).
  bool lrfNoReturnFree = true;
};

struct RayCounts {
  std::size_t measured = 0;  ///< pixels / beams with a measurement
  std::size_t noReturn = 0;  ///< no match (stereo: unknown) / no echo (LRF)
  std::size_t beyondRange = 0;
  std::size_t used = 0;  ///< rays handed to the labelling
  RayCounts& operator+=(const RayCounts& o) {
    measured += o.measured;
    noReturn += o.noReturn;
    beyondRange += o.beyondRange;
    used += o.used;
    return *this;
  }
};

/// Rays of a stereo range observation at robot pose `robot`. Uses points3D (with
/// points3D_idxs_x/y = u/v to find each point's sigma layers) when present, else the range
/// image through its cylindrical layout. Throws ObservationError on inconsistent content.
std::vector<MeasuredRay> stereoRays(const mrpt::obs::CObservation3DRangeScan& obs,
                                    const mrpt::poses::CPose3D& robot, const RayOptions& options,
                                    RayCounts& counts);
/// The same into `out` (cleared first; its memory is reused between observations).
void stereoRays(const mrpt::obs::CObservation3DRangeScan& obs, const mrpt::poses::CPose3D& robot,
                const RayOptions& options, RayCounts& counts, std::vector<MeasuredRay>& out);

/// Rays of a 2D laser scan at robot pose `robot`. Throws ObservationError on bad content.
std::vector<MeasuredRay> lrfRays(const mrpt::obs::CObservation2DRangeScan& obs,
                                 const mrpt::poses::CPose3D& robot, const RayOptions& options,
                                 RayCounts& counts);

}  // namespace strata::voxel_map
