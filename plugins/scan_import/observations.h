/// @file observations.h
/// MRPT observations of one scan: CObservationPointCloud (the valid points) and
/// CObservation3DRangeScan (the organised range image plus the exact points).
///
/// CObservation3DRangeScan as written here:
///  - `rangeImage(row, col)`: ranges (true 3D distances from the sensor origin:
///    `range_is_depth = false`) in units of `rangeUnits` metres, 0 = no return; rows count
///    bottom up and columns run left to right as seen from the sensor (range_image.h).
///    NOTE: this is the urban paper's D_ij layout, not the top-down row order of MRPT's depth
///    cameras, and the image is not a pinhole projection, so `unprojectInto()` must not be
///    used; the points are in `points3D_*`. `cameraParams` carries the image size and, for
///    the angular grid, the regular spherical layout in the convention sim_world and
///    virtual_scans share: cameraName "strata_spherical_range_image", fx = 1 / azimuth step,
///    cx = -azimuth0 / step, fy = 1 / elevation step, cy = -elevation0 / step (radians; column
///    c looks at azimuth -cx/fx + c/fx, row r at elevation -cy/fy + r/fy). Other layouts are
///    named "scan_import_not_a_pinhole".
///  - `points3D_x/y/z`: every valid point (sensor frame, metres) in file order, with
///    `points3D_idxs_x/y` = column/row of its pixel (65535 when it has none).
///  - `intensityImage` (8-bit, scaled from the scan's min..max intensity) when the file has an
///    intensity, `maxRange` = the farthest representable range, `sensorPose`, label, time.
#pragma once

#include "range_image.h"
#include "scan_data.h"

#include <strata/camera_models.h>

#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/obs/CObservationPointCloud.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/system/datetime.h>

#include <string>
#include <vector>

namespace strata::scan_import {

/// cameraParams.cameraName of range images with a regular spherical layout.
inline constexpr const char* kSphericalLayoutCameraName = strata::kSphericalRangeImageName;

struct ObservationOptions {
  std::string label = "scan3d";
  mrpt::poses::CPose3D sensorPose;  ///< the points' frame on the robot
  mrpt::Clock::time_point timestamp{};
  /// Metres per unit of the 16-bit range image; 0: the finest of 1, 2, 5, 10, 20, 50, 100 mm
  /// that holds the farthest valid range of the scan.
  double rangeResolution = 0;
  float stdError = 0.01f;  ///< range noise, m (CObservation3DRangeScan::stdError)
};

/// The valid points as a CSimplePointsMap, or a CPointsMapXYZI (intensity as in the file)
/// when the scan has intensities.
mrpt::obs::CObservationPointCloud::Ptr makePointCloud(const ScanData& scan,
                                                      const std::vector<ReturnKind>& kinds,
                                                      const ObservationOptions& options);

struct RangeScanFigures {
  double rangeUnits = 0;            ///< m per unit used
  std::size_t unrepresentable = 0;  ///< valid ranges beyond 65535 units (left as 0)
};

mrpt::obs::CObservation3DRangeScan::Ptr makeRangeScan(const ScanData& scan,
                                                      const std::vector<ReturnKind>& kinds,
                                                      const RangeImage& image,
                                                      const ObservationOptions& options,
                                                      RangeScanFigures* figures = nullptr);

/// The resolution makeRangeScan uses for a farthest range `maxRange` (m) when `requested` is 0.
double chooseRangeResolution(double maxRange, double requested);

}  // namespace strata::scan_import
