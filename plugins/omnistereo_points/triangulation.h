/// @file triangulation.h
/// Points and their uncertainty from the disparity of an omnidirectional stereo pair, with the
/// cylindrical camera model of strata/camera_models.h (OmniStereoRig::triangulate).
///
/// The indoor paper gives no formula for the stereo uncertainty (Sec. III-A only says that "the
/// volume around an observed point indicates the uncertainty in the range and direction
/// measurement", Fig. 3); these are the first-order propagations of the rig's geometry:
///
///  (U1) horizontal distance  rho = f b / d            sigma_rho = rho^2 / (f b) * sigma_d
///  (U2) range from the upper camera centre r = rho * sqrt(1 + t^2), t = (cy - v) / f
///                                                      sigma_r   = r / d * sigma_d
///  (U3) direction (fixed by the upper pixel (u, v) alone, not by d):
///        azimuth   sigma_az = cos(elevation) * 2 pi / W * sigma_px   (angle on the sphere)
///        elevation sigma_el = sigma_px / (f (1 + t^2))
///        sigma_direction = max(sigma_az, sigma_el)  (the larger axis of the 1-sigma ellipse)
///
/// f: focal length in rows, b: baseline (m), d: disparity (rows), W: panorama width,
/// sigma_d: disparity sigma (rows), sigma_px: pixel localisation sigma (pixels).
#pragma once

#include <strata/camera_models.h>

#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace strata::omnistereo_points {

struct TriangulationParams {
  double sigmaDisparity = 0.5;  ///< rows, 1-sigma error of a matched disparity (U1, U2)
  double sigmaPixel = 0.5;      ///< pixels, 1-sigma localisation of the pixel (U3)
  double minRange = 0.0;        ///< m; nearer points are dropped
  double maxRange = 0.0;        ///< m; farther points are dropped (0: no limit)
};

/// The triangulated panorama, organised like the upper image (index v * width + u).
struct TriangulatedImage {
  int width = 0, height = 0;
  std::vector<float> range;           ///< m from the upper camera centre; 0: no point
  std::vector<float> sigmaRange;      ///< m (U2); 0 where no point
  std::vector<float> sigmaDirection;  ///< rad (U3); 0 where no point
  /// The points, one per pixel with a range, in the upper camera frame (x forward, y left,
  /// z up; m), with their pixel.
  std::vector<float> x, y, z;
  std::vector<std::uint16_t> u, v;
  std::size_t droppedByRange = 0;  ///< matched pixels outside [minRange, maxRange]

  std::size_t points() const { return x.size(); }
  std::size_t index(int col, int row) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(col);
  }
};

/// Horizontal distance sigma (U1) and range sigma (U2) of a point of disparity d (rows).
double sigmaRho(const OmniStereoRig& rig, double d, double sigmaDisparity);
double sigmaRange(double range, double d, double sigmaDisparity);
/// Direction sigma (U3) of pixel row v (rad).
double sigmaDirection(const CylindricalPanorama& camera, double v, double sigmaPixel);

/// Triangulate every pixel with a finite disparity (CV_32F, H x W as from DisparityMatcher;
/// NaN or <= 0: no match). Throws std::invalid_argument when the size differs from the rig.
TriangulatedImage triangulate(const OmniStereoRig& rig, const cv::Mat& disparity,
                              const TriangulationParams& params);

}  // namespace strata::omnistereo_points
