/// @file rotating_laser.h
/// The urban paper's 3D sensor (Sec. II-A, IV): a vertically aligned 2D scanner turned 360 deg
/// about the vertical axis ("yawing scan"), 1.0 deg horizontal and 0.5 deg vertical resolution
/// over a 90 deg vertical opening: 360 x 181 = 65,160 ranges per scan ("65000 range
/// measurements"), given as an organised range image in a CObservation3DRangeScan.
///
/// Layout (the paper's D_ij): column i = vertical raw scan i at azimuth az_i = az_0 + i daz
/// (counter-clockwise about the sensor's z, az_0 = -180 deg so column 180 looks forward); row j
/// = index within the raw scan counting bottom-up, elevation el_j = el_min + j del. In the
/// observation: rangeImage(j, i) = round(D_ij / rangeUnits), 0 = no return; points3D_* hold the
/// valid returns in the sensor frame (x forward, y left, z up) with points3D_idxs_x = i and
/// points3D_idxs_y = j; range_is_depth = false. The layout is also encoded in `cameraParams`
/// (strata/camera_models.h: cameraName "strata_spherical_range_image", fx = 1/daz, cx = -az_0/daz,
/// fy = 1/del, cy = -el_min/del, in radians) so that rangeImageLayout() recovers it from a rawlog.
#pragma once

#include "classes.h"
#include "scene.h"

#include <strata/camera_models.h>

#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/system/datetime.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace strata::sim_world {

struct RotatingLaserConfig {
  double azimuthStepDeg = 1.0;     ///< urban paper: 1.0 deg horizontal resolution
  double elevationStepDeg = 0.5;   ///< urban paper: 0.5 deg vertical resolution
  double elevationMinDeg = -45.0;  ///< 90 deg vertical opening: -45 .. +45 deg
  double elevationMaxDeg = 45.0;
  double maxRange = 60.0;     ///< m (SICK LMS 291: up to 80 m; the paper detects poles to 25 m)
  double minRange = 0.1;      ///< m
  double rangeSigma = 0.01;   ///< Gaussian range noise (m); LMS 291: 10 mm (1 sigma)
  double rangeUnits = 0.001;  ///< metres per range-image unit
  mrpt::poses::CPose3D sensorPose{0.0, 0.0, 1.10, 0.0, 0.0, 0.0};
  std::string label = "ROTATING_LASER";
  bool storePoints = true;  ///< fill points3D_* (the range image alone is enough to rebuild them)
};

/// The geometry of an organised range image (radians).
using RangeImageLayout = strata::SphericalRangeImageLayout;  // strata/camera_models.h

/// Layout of a configuration (throws std::invalid_argument on a degenerate one).
RangeImageLayout layoutOf(const RotatingLaserConfig& config);
/// Layout stored in an observation made by simulateRotatingScan(), if it is one.
std::optional<RangeImageLayout> rangeImageLayout(const mrpt::obs::CObservation3DRangeScan& obs);

struct RotatingScan {
  mrpt::obs::CObservation3DRangeScan::Ptr obs;
  RangeImageLayout layout;
  std::vector<ClassId> labels;  ///< rows x cols, row-major, row 0 = lowest beam (kNone: no return)
};

RotatingScan simulateRotatingScan(const Scene& scene, const mrpt::poses::CPose3D& robotPose,
                                  const RotatingLaserConfig& config, std::uint64_t noiseSeed,
                                  mrpt::Clock::time_point stamp);

}  // namespace strata::sim_world
