#include "rotating_laser.h"

#include "pose_utils.h"
#include "random.h"

#include <cmath>
#include <stdexcept>

namespace strata::sim_world {

RangeImageLayout layoutOf(const RotatingLaserConfig& c) {
  if (!(c.azimuthStepDeg > 0) || !(c.elevationStepDeg > 0) ||
      !(c.elevationMaxDeg > c.elevationMinDeg))
    throw std::invalid_argument("rotating laser: steps must be positive and max > min elevation");
  RangeImageLayout l;
  l.cols = static_cast<std::size_t>(std::llround(360.0 / c.azimuthStepDeg));
  l.rows = static_cast<std::size_t>(
               std::llround((c.elevationMaxDeg - c.elevationMinDeg) / c.elevationStepDeg)) +
           1;
  l.azimuth0 = -kPi;
  l.azimuthStep = deg2rad(c.azimuthStepDeg);
  l.elevation0 = deg2rad(c.elevationMinDeg);
  l.elevationStep = deg2rad(c.elevationStepDeg);
  return l;
}

std::optional<RangeImageLayout> rangeImageLayout(const mrpt::obs::CObservation3DRangeScan& o) {
  return decodeSphericalLayout(o.cameraParams);
}

RotatingScan simulateRotatingScan(const Scene& scene, const mrpt::poses::CPose3D& robotPose,
                                  const RotatingLaserConfig& cfg, std::uint64_t noiseSeed,
                                  mrpt::Clock::time_point stamp) {
  RotatingScan out;
  out.layout = layoutOf(cfg);
  const RangeImageLayout& L = out.layout;
  auto obs = mrpt::obs::CObservation3DRangeScan::Create();
  obs->sensorLabel = cfg.label;
  obs->timestamp = stamp;
  obs->sensorPose = cfg.sensorPose;
  obs->maxRange = static_cast<float>(cfg.maxRange);
  obs->stdError = static_cast<float>(cfg.rangeSigma);
  obs->rangeUnits = static_cast<float>(cfg.rangeUnits);
  obs->range_is_depth = false;
  obs->hasRangeImage = true;
  obs->rangeImage_setSize(static_cast<int>(L.rows), static_cast<int>(L.cols));
  obs->rangeImage.fill(0);
  encodeLayout(L, obs->cameraParams);
  obs->cameraParamsIntensity = obs->cameraParams;

  out.labels.assign(L.rows * L.cols, kNone);
  const Transform sensor = toTransform(robotPose + cfg.sensorPose);
  std::vector<double> cosEl(L.rows), sinEl(L.rows), cosAz(L.cols), sinAz(L.cols);
  for (std::size_t j = 0; j < L.rows; ++j)
    cosEl[j] = std::cos(L.elevation(j)), sinEl[j] = std::sin(L.elevation(j));
  for (std::size_t i = 0; i < L.cols; ++i)
    cosAz[i] = std::cos(L.azimuth(i)), sinAz[i] = std::sin(L.azimuth(i));

  if (cfg.storePoints) {
    obs->hasPoints3D = true;
    obs->points3D_x.reserve(L.rows * L.cols);
    obs->points3D_y.reserve(L.rows * L.cols);
    obs->points3D_z.reserve(L.rows * L.cols);
    obs->points3D_idxs_x.reserve(L.rows * L.cols);
    obs->points3D_idxs_y.reserve(L.rows * L.cols);
  }
  const double maxUnits = 65535.0 * cfg.rangeUnits;
  const double maxRange = std::min(cfg.maxRange, maxUnits);
  Rng rng(noiseSeed);
  // Column-major order: one vertical raw scan after the other, as the scanner measures. The
  // rays of a raw scan share the sensor's centre: cast them in packets.
  constexpr int P = Scene::kPacket;
  for (std::size_t i = 0; i < L.cols; ++i) {
    for (std::size_t j0 = 0; j0 < L.rows; j0 += P) {
      Vec3 local[P], dirs[P];
      int active = 0;
      for (int r = 0; r < P; ++r) {
        const std::size_t j = std::min(j0 + static_cast<std::size_t>(r), L.rows - 1);
        local[r] = {cosEl[j] * cosAz[i], cosEl[j] * sinAz[i], sinEl[j]};
        dirs[r] = sensor.rotate(local[r]);
        if (j0 + static_cast<std::size_t>(r) < L.rows) active |= 1 << r;
      }
      Hit hits[P];
      scene.castPacket(sensor.t, dirs, active, maxRange, hits);
      for (int r = 0; r < P && j0 + static_cast<std::size_t>(r) < L.rows; ++r) {
        const std::size_t j = j0 + static_cast<std::size_t>(r);
        const double noise = rng.normal(cfg.rangeSigma);  // drawn for every ray, hit or not
        const Hit& hit = hits[r];
        if (!hit.hit()) continue;
        out.labels[j * L.cols + i] = hit.cls;
        const double noisy = hit.range + noise;
        if (noisy < cfg.minRange || noisy >= maxRange) continue;
        const auto units = static_cast<std::uint16_t>(
            std::clamp<long long>(std::llround(noisy / cfg.rangeUnits), 1, 65535));
        obs->rangeImage(static_cast<int>(j), static_cast<int>(i)) = units;
        if (cfg.storePoints) {
          const double rr = units * static_cast<double>(obs->rangeUnits);
          obs->points3D_x.push_back(static_cast<float>(rr * local[r].x));
          obs->points3D_y.push_back(static_cast<float>(rr * local[r].y));
          obs->points3D_z.push_back(static_cast<float>(rr * local[r].z));
          obs->points3D_idxs_x.push_back(static_cast<std::uint16_t>(i));
          obs->points3D_idxs_y.push_back(static_cast<std::uint16_t>(j));
        }
      }
    }
  }
  out.obs = obs;
  return out;
}

}  // namespace strata::sim_world
