#include "observations.h"

#include <mrpt/poses/CPoint3D.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace strata::model_localizer {

std::vector<LocalPoint> lrfPoints(const mrpt::obs::CObservation2DRangeScan& scan) {
  std::vector<LocalPoint> out;
  const auto& sp = scan.sensorPose;
  out.reserve(scan.getScanSize());
  for (std::size_t i = 0; i < scan.getScanSize(); ++i) {
    if (!scan.getScanRangeValidity(i)) continue;
    const double r = scan.getScanRange(i);
    if (!std::isfinite(r) || r <= 0) continue;
    const double a = scan.getScanAngle(i);
    double gx = 0, gy = 0, gz = 0;
    sp.composePoint(r * std::cos(a), r * std::sin(a), 0.0, gx, gy, gz);
    out.push_back({static_cast<float>(gx), static_cast<float>(gy), 0});
  }
  return out;
}

std::vector<LocalPoint> stereoPoints(const mrpt::obs::CObservation3DRangeScan& scan,
                                     const GeometryOptions& o, int stride) {
  if (!scan.hasPoints3D)
    throw std::invalid_argument("the 3D range scan '" + scan.sensorLabel + "' has no points3D");
  std::vector<LocalPoint> out;
  const auto& sp = scan.sensorPose;
  const std::size_t n = scan.points3D_x.size();
  if (scan.points3D_y.size() != n || scan.points3D_z.size() != n)
    throw std::invalid_argument("the 3D range scan '" + scan.sensorLabel +
                                "' has points3D_x/y/z of different sizes");
  const std::size_t step = static_cast<std::size_t>(std::max(1, stride));
  for (std::size_t i = 0; i < n; i += step) {
    const double x = scan.points3D_x[i], y = scan.points3D_y[i], z = scan.points3D_z[i];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) continue;
    double gx = 0, gy = 0, gz = 0;
    sp.composePoint(x, y, z, gx, gy, gz);
    const int layer = o.stereoLayer(gz);
    if (layer < 1) continue;
    out.push_back(
        {static_cast<float>(gx), static_cast<float>(gy), static_cast<std::uint8_t>(layer)});
  }
  return out;
}

RgbImage toRgb(const mrpt::img::CImage& image) {
  if (image.isExternallyStored()) image.forceLoad();
  cv::Mat m;
  image.asCvMat(m, mrpt::img::SHALLOW_COPY);
  if (m.empty()) throw std::runtime_error("the image is empty");
  if (m.depth() != CV_8U || (m.channels() != 1 && m.channels() != 3))
    throw std::runtime_error("the image is not 8-bit grey or colour (" +
                             std::to_string(m.channels()) + " channels)");
  const bool bgr = image.getChannelsOrder() != "RGB";
  RgbImage out;
  out.width = m.cols;
  out.height = m.rows;
  out.rgb.resize(3 * static_cast<std::size_t>(m.cols) * static_cast<std::size_t>(m.rows));
  for (int r = 0; r < m.rows; ++r) {
    const std::uint8_t* src = m.ptr<std::uint8_t>(r);
    std::uint8_t* dst = out.at(0, r);
    for (int c = 0; c < m.cols; ++c, dst += 3) {
      if (m.channels() == 1) {
        dst[0] = dst[1] = dst[2] = src[c];
      } else {
        const std::uint8_t* p = src + 3 * c;
        dst[0] = bgr ? p[2] : p[0];
        dst[1] = p[1];
        dst[2] = bgr ? p[0] : p[2];
      }
    }
  }
  return out;
}

}  // namespace strata::model_localizer
