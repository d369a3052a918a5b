/// @file camera_models.h
/// The two non-pinhole image layouts that travel in MRPT observations between Strata plugins,
/// stored in `mrpt::img::TCamera` fields so rawlogs keep them:
///
/// 1. Spherical range image (urban paper's D_ij, CObservation3DRangeScan from a rotating 2D
///    laser or an organised uos scan): column i looks at azimuth az_0 + i * daz
///    (counter-clockwise about the sensor's z), row j (bottom up) at elevation el_0 + j * del.
///    TCamera: cameraName kSphericalRangeImageName, fx = 1/daz, cx = -az_0/daz, fy = 1/del,
///    cy = -el_0/del (radians), ncols/nrows = image size. A negative step (fx or fy < 0) says
///    that azimuth decreases with the column or the rows count top down.
///
/// 2. Cylindrical panorama (indoor paper Sec. II-A): the unwrapped image of an omnidirectional
///    camera, W x H, pixel centres at integer (u, v), u = column, v = row top down; in the
///    camera frame (x forward, y left, z up):
///      azimuth(u) = pi - 2 pi u / W   (u = 0 looks backward, u = W/2 forward)
///      v(p)       = cy - f z / rho,  rho = sqrt(x^2 + y^2),  cy = (H - 1)/2,
///      f          = (H/2) / tan(vfov/2)   (rows per unit of tan(elevation))
///    TCamera: cameraName kCylindricalPanoramaName, fx = W/(2 pi), fy = f, cx = W/2, cy, no
///    distortion. Two such cameras on one vertical axis make the omnidirectional stereo rig: a
///    point at horizontal distance rho has disparity v_upper - v_lower = f * baseline / rho.
///    CObservationStereoImages: leftCamera = upper, rightCamera = lower, cameraPose = upper
///    camera on the robot (0, 0, height + baseline), rightCameraPose = (0, 0, -baseline).
///    A range image in the same layout (CObservation3DRangeScan from omnistereo matching) uses
///    cameraName kCylindricalRangeImageName, ranges measured from the camera centre.
#pragma once

#include <mrpt/img/TCamera.h>
#include <mrpt/math/TPoint3D.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/obs/CObservationStereoImages.h>

#include <cstddef>
#include <optional>
#include <string>
#include <utility>

namespace strata {

inline constexpr const char* kSphericalRangeImageName = "strata_spherical_range_image";
inline constexpr const char* kCylindricalPanoramaName = "strata_cylindrical_panorama";
inline constexpr const char* kCylindricalRangeImageName = "strata_cylindrical_range_image";

/// Layout 1 above (angles in radians).
struct SphericalRangeImageLayout {
  std::size_t rows = 0, cols = 0;
  double azimuth0 = 0, azimuthStep = 0, elevation0 = 0, elevationStep = 0;

  double azimuth(double col) const { return azimuth0 + azimuthStep * col; }
  double elevation(double row) const { return elevation0 + elevationStep * row; }
  /// Unit ray of pixel (row, col) in the sensor frame.
  mrpt::math::TPoint3D direction(double row, double col) const;
};

void encodeLayout(const SphericalRangeImageLayout& layout, mrpt::img::TCamera& camera);
/// The layout stored by encodeLayout(), or nullopt when `camera` holds another one.
std::optional<SphericalRangeImageLayout> decodeSphericalLayout(const mrpt::img::TCamera& camera);

/// Layout 2 above: one cylindrical panorama.
struct CylindricalPanorama {
  int width = 720;        ///< columns (indoor paper: 720)
  int height = 100;       ///< rows (indoor paper: 100)
  double vfovDeg = 60.0;  ///< vertical field of view, symmetric about the horizon

  double focal() const;  ///< f in rows per unit tan(elevation)
  double cy() const { return 0.5 * (height - 1); }
  double azimuth(double u) const;
  /// Column of an azimuth, in [-0.5, W - 0.5).
  double column(double azimuth) const;
  /// Unit ray through pixel (u, v) in the camera frame.
  mrpt::math::TPoint3D pixelToRay(double u, double v) const;
  /// Pixel (u, v) of a point in the camera frame; nullopt on the camera axis (rho ~ 0).
  std::optional<std::pair<double, double>> pointToPixel(const mrpt::math::TPoint3D& p) const;
  /// Whether (u, v) lies inside the image (pixel centre coordinates, half-pixel border).
  bool inside(double u, double v) const {
    return u >= -0.5 && u < width - 0.5 && v >= -0.5 && v < height - 0.5;
  }
};

/// Two identical panoramas on the robot's vertical axis: the lower camera centre at `height`
/// above the robot origin (the floor), the upper one `baseline` above it.
struct OmniStereoRig {
  CylindricalPanorama camera;
  double baseline = 0.30;  ///< m
  double height = 1.00;    ///< m, lower camera centre above the floor

  mrpt::math::TPoint3D lowerCenter() const { return {0, 0, height}; }
  mrpt::math::TPoint3D upperCenter() const { return {0, 0, height + baseline}; }
  /// Disparity (rows, upper minus lower) of a point at horizontal distance rho.
  double disparity(double rho) const { return camera.focal() * baseline / rho; }
  double rhoFromDisparity(double d) const { return camera.focal() * baseline / d; }
  /// Triangulated point (robot frame) of pixel (u, vUpper) of the upper image, disparity d.
  mrpt::math::TPoint3D triangulate(double u, double vUpper, double d) const;
};

void encodePanorama(const CylindricalPanorama& camera, mrpt::img::TCamera& out,
                    const char* name = kCylindricalPanoramaName);
/// The panorama stored by encodePanorama() with `name`, or nullopt.
std::optional<CylindricalPanorama> decodePanorama(const mrpt::img::TCamera& camera,
                                                  const char* name = kCylindricalPanoramaName);

/// Store / recover the rig in a stereo observation (see the file comment).
void encodeRig(const OmniStereoRig& rig, mrpt::obs::CObservationStereoImages& obs);
std::optional<OmniStereoRig> decodeRig(const mrpt::obs::CObservationStereoImages& obs);
/// The rig as a small JSON document (the side file `<label>_camera.json`).
std::string rigJson(const OmniStereoRig& rig, const std::string& sensorLabel);

}  // namespace strata
