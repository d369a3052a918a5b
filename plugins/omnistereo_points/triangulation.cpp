#include "triangulation.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace strata::omnistereo_points {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

double sigmaRho(const OmniStereoRig& rig, double d, double sigmaDisparity) {
  const double rho = rig.rhoFromDisparity(d);
  return rho * rho / (rig.camera.focal() * rig.baseline) * sigmaDisparity;  // (U1)
}

double sigmaRange(double range, double d, double sigmaDisparity) {
  return range / d * sigmaDisparity;  // (U2): |dr/dd| = r / d since r is proportional to 1/d
}

double sigmaDirection(const CylindricalPanorama& camera, double v, double sigmaPixel) {
  const double t = (camera.cy() - v) / camera.focal();
  const double cosEl = 1.0 / std::sqrt(1.0 + t * t);
  const double az = cosEl * 2.0 * kPi / camera.width * sigmaPixel;  // (U3)
  const double el = sigmaPixel / (camera.focal() * (1.0 + t * t));  // (U3): d atan(t)/dv
  return std::max(az, el);
}

TriangulatedImage triangulate(const OmniStereoRig& rig, const cv::Mat& disparity,
                              const TriangulationParams& p) {
  const int W = rig.camera.width, H = rig.camera.height;
  if (disparity.type() != CV_32F || disparity.rows != H || disparity.cols != W)
    throw std::invalid_argument("disparity image " + std::to_string(disparity.cols) + " x " +
                                std::to_string(disparity.rows) + " does not fit the " +
                                std::to_string(W) + " x " + std::to_string(H) + " panorama");
  TriangulatedImage out;
  out.width = W;
  out.height = H;
  const std::size_t n = static_cast<std::size_t>(W) * H;
  out.range.assign(n, 0.f);
  out.sigmaRange.assign(n, 0.f);
  out.sigmaDirection.assign(n, 0.f);
  const mrpt::math::TPoint3D c = rig.upperCenter();
  for (int v = 0; v < H; ++v) {
    const float* row = disparity.ptr<float>(v);
    const double sDir = sigmaDirection(rig.camera, v, p.sigmaPixel);
    for (int u = 0; u < W; ++u) {
      const double d = row[u];
      if (!(d > 0)) continue;  // NaN: no match
      const mrpt::math::TPoint3D q = rig.triangulate(u, v, d);
      const double x = q.x - c.x, y = q.y - c.y, z = q.z - c.z;
      const double r = std::sqrt(x * x + y * y + z * z);
      if (r < p.minRange || (p.maxRange > 0 && r > p.maxRange)) {
        ++out.droppedByRange;
        continue;
      }
      const std::size_t i = out.index(u, v);
      out.range[i] = static_cast<float>(r);
      out.sigmaRange[i] = static_cast<float>(sigmaRange(r, d, p.sigmaDisparity));
      out.sigmaDirection[i] = static_cast<float>(sDir);
      out.x.push_back(static_cast<float>(x));
      out.y.push_back(static_cast<float>(y));
      out.z.push_back(static_cast<float>(z));
      out.u.push_back(static_cast<std::uint16_t>(u));
      out.v.push_back(static_cast<std::uint16_t>(v));
    }
  }
  return out;
}

}  // namespace strata::omnistereo_points
