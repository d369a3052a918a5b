#include "range_scan_output.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace strata::omnistereo_points {

namespace {
/// Encoded value of a positive quantity: at least 1 (0 means "no point"), at most 65535.
std::uint16_t encodePositive(double value, double unit) {
  return static_cast<std::uint16_t>(std::clamp(std::lround(value / unit), 1L, 65535L));
}
}  // namespace

double medianSigmaRange(const TriangulatedImage& image) {
  std::vector<float> s;
  s.reserve(image.points());
  for (float v : image.sigmaRange)
    if (v > 0) s.push_back(v);
  if (s.empty()) return 0;
  auto mid = s.begin() + static_cast<std::ptrdiff_t>(s.size() / 2);
  std::nth_element(s.begin(), mid, s.end());
  return *mid;
}

mrpt::obs::CObservation3DRangeScan::Ptr toRangeScan(const TriangulatedImage& img,
                                                    const RangeScanOptions& o) {
  if (img.width != o.camera.width || img.height != o.camera.height)
    throw std::invalid_argument("triangulated image does not fit the panorama");
  if (!(o.rangeUnits > 0)) throw std::invalid_argument("rangeUnits must be positive");
  auto obs = mrpt::obs::CObservation3DRangeScan::Create();
  obs->sensorLabel = o.label;
  obs->timestamp = o.timestamp;
  obs->sensorPose = o.sensorPose;
  obs->range_is_depth = false;
  obs->rangeUnits = o.rangeUnits;
  encodePanorama(o.camera, obs->cameraParams, kCylindricalRangeImageName);
  obs->cameraParamsIntensity = obs->cameraParams;
  obs->hasIntensityImage = false;

  const int W = img.width, H = img.height;
  obs->hasRangeImage = true;
  obs->rangeImage_setSize(H, W);
  obs->rangeImage.setZero();
  mrpt::math::CMatrix_u16 sRange(H, W), sDir(H, W);
  sRange.setZero();
  sDir.setZero();
  const double maxR = maxEncodableRange(o.rangeUnits);
  float farthest = 0;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const std::size_t i = img.index(u, v);
      const float r = img.range[i];
      if (!(r > 0)) continue;
      if (r > maxR) throw std::invalid_argument("a range exceeds what the range image holds");
      obs->rangeImage(v, u) = encodePositive(r, o.rangeUnits);
      sRange(v, u) = encodePositive(img.sigmaRange[i], o.rangeUnits);
      sDir(v, u) = encodePositive(img.sigmaDirection[i], 1e-6);
      farthest = std::max(farthest, r);
    }
  obs->rangeImageOtherLayers[kSigmaRangeLayer] = std::move(sRange);
  obs->rangeImageOtherLayers[kSigmaDirectionLayer] = std::move(sDir);

  obs->hasPoints3D = true;
  obs->resizePoints3DVectors(img.points());
  obs->points3D_idxs_x.resize(img.points());
  obs->points3D_idxs_y.resize(img.points());
  std::copy(img.x.begin(), img.x.end(), obs->points3D_x.begin());
  std::copy(img.y.begin(), img.y.end(), obs->points3D_y.begin());
  std::copy(img.z.begin(), img.z.end(), obs->points3D_z.begin());
  std::copy(img.u.begin(), img.u.end(), obs->points3D_idxs_x.begin());
  std::copy(img.v.begin(), img.v.end(), obs->points3D_idxs_y.begin());

  obs->maxRange = static_cast<float>(std::max<double>(farthest, 0.0));
  obs->stdError = static_cast<float>(medianSigmaRange(img));
  return obs;
}

}  // namespace strata::omnistereo_points
