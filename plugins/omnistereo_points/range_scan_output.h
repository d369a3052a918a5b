/// @file range_scan_output.h
/// The triangulated panorama as the CObservation3DRangeScan other plugins consume (the contract
/// is documented in this plugin's README.md).
#pragma once

#include "triangulation.h"

#include <strata/camera_models.h>

#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/system/datetime.h>

#include <string>

namespace strata::omnistereo_points {

/// Names of the extra layers in rangeImageOtherLayers.
inline constexpr const char* kSigmaRangeLayer = "sigma_range";
inline constexpr const char* kSigmaDirectionLayer = "sigma_direction_urad";

struct RangeScanOptions {
  std::string label = "OMNI_POINTS";
  mrpt::Clock::time_point timestamp{};
  mrpt::poses::CPose3D sensorPose;  ///< the upper camera centre on the robot
  CylindricalPanorama camera;       ///< the upper panorama
  float rangeUnits = 0.001f;        ///< m per range-image unit
};

/// Largest range the uint16 range image can hold with `rangeUnits`.
inline double maxEncodableRange(float rangeUnits) { return 65535.0 * rangeUnits; }

/// Ranges beyond maxEncodableRange() must have been dropped by triangulate() (its maxRange);
/// std::invalid_argument otherwise, or when the image does not fit the camera.
mrpt::obs::CObservation3DRangeScan::Ptr toRangeScan(const TriangulatedImage& image,
                                                    const RangeScanOptions& options);

/// Median of the range sigmas of the points (m), 0 without points.
double medianSigmaRange(const TriangulatedImage& image);

}  // namespace strata::omnistereo_points
