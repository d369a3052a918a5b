#include "observations.h"

#include <strata/camera_models.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace strata::voxel_map {

namespace {

/// Sensor pose in the world as a rotation and translation, for many points.
struct Transform {
  double r[9];
  double t[3];
  explicit Transform(const mrpt::poses::CPose3D& p) {
    const auto& R = p.getRotationMatrix();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r[3 * i + j] = R(i, j);
    t[0] = p.x();
    t[1] = p.y();
    t[2] = p.z();
  }
  Vec3f apply(double x, double y, double z) const {
    return {static_cast<float>(r[0] * x + r[1] * y + r[2] * z + t[0]),
            static_cast<float>(r[3] * x + r[4] * y + r[5] * z + t[1]),
            static_cast<float>(r[6] * x + r[7] * y + r[8] * z + t[2])};
  }
  Vec3f origin() const {
    return {static_cast<float>(t[0]), static_cast<float>(t[1]), static_cast<float>(t[2])};
  }
};

/// The ray from `o` towards `p` cut where it leaves the vertical cylinder of radius R about
/// (cx, cy); nullopt when it never gets inside it going forward.
std::optional<Vec3f> cutAtRadius(const Vec3f& o, const Vec3f& p, double cx, double cy, double R) {
  const double dx = p.x - o.x, dy = p.y - o.y, dz = p.z - o.z;
  const double qx = o.x - cx, qy = o.y - cy;
  const double a = dx * dx + dy * dy;
  if (a < 1e-18) return std::nullopt;
  const double b = 2 * (qx * dx + qy * dy), c = qx * qx + qy * qy - R * R;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return std::nullopt;
  const double t = (-b + std::sqrt(disc)) / (2 * a);  // fraction of o -> p
  if (!(t > 0)) return std::nullopt;
  const double s = std::min(t, 1.0);
  return Vec3f{static_cast<float>(o.x + s * dx), static_cast<float>(o.y + s * dy),
               static_cast<float>(o.z + s * dz)};
}

double horizontalDistance(const Vec3f& p, double cx, double cy) {
  return std::hypot(p.x - cx, p.y - cy);
}

void checkFinitePose(const mrpt::poses::CPose3D& p, const char* what) {
  for (double v : {p.x(), p.y(), p.z(), p.yaw(), p.pitch(), p.roll()})
    if (!std::isfinite(v)) throw ObservationError(std::string(what) + " is not finite");
}

const mrpt::math::CMatrix_u16* layer(const mrpt::obs::CObservation3DRangeScan& obs,
                                     const char* name) {
  auto it = obs.rangeImageOtherLayers.find(name);
  return it == obs.rangeImageOtherLayers.end() ? nullptr : &it->second;
}

/// Adds one measured point (world) as a hit, a truncated free ray or nothing.
void addPoint(std::vector<MeasuredRay>& out, const Vec3f& o, const Vec3f& p, float sigmaRange,
              float sigmaDirection, double cx, double cy, const RayOptions& opt,
              RayCounts& counts) {
  if (horizontalDistance(p, cx, cy) <= opt.maxRange) {
    out.push_back(MeasuredRay{o, p, sigmaRange, sigmaDirection, true});
    ++counts.used;
    return;
  }
  ++counts.beyondRange;
  if (!opt.farPointsFree) return;
  if (auto e = cutAtRadius(o, p, cx, cy, opt.maxRange)) {
    out.push_back(MeasuredRay{o, *e, 0, 0, false});
    ++counts.used;
  }
}

}  // namespace

void stereoRays(const mrpt::obs::CObservation3DRangeScan& obs, const mrpt::poses::CPose3D& robot,
                const RayOptions& opt, RayCounts& counts, std::vector<MeasuredRay>& out) {
  out.clear();
  checkFinitePose(obs.sensorPose, "the sensor pose");
  const Transform tf(robot + obs.sensorPose);
  const Vec3f o = tf.origin();
  const double cx = robot.x(), cy = robot.y();
  if (!(obs.rangeUnits > 0) || !std::isfinite(obs.rangeUnits))
    throw ObservationError("rangeUnits must be a positive number");
  const double units = obs.rangeUnits;
  const float defaultSigma = static_cast<float>(
      obs.stdError > 0 && std::isfinite(obs.stdError) ? obs.stdError : opt.stereoSigmaRange);
  const auto* sigmaR = layer(obs, "sigma_range");
  const auto* sigmaD = layer(obs, "sigma_direction_urad");
  // `point` names the points3D entry in a message (the pixel alone when point < 0); the
  // message is only built on an error (this runs for every point)
  auto sigmasAt = [&](std::size_t v, std::size_t u, long point) {
    float sr = defaultSigma, sd = static_cast<float>(opt.stereoSigmaDirection);
    for (const auto* m : {sigmaR, sigmaD}) {
      if (!m) continue;
      if (v >= static_cast<std::size_t>(m->rows()) || u >= static_cast<std::size_t>(m->cols()))
        throw ObservationError(
            (point < 0 ? std::string("pixel") : "point " + std::to_string(point)) + ": pixel (u " +
            std::to_string(u) + ", v " + std::to_string(v) + ") is outside the " +
            (m == sigmaR ? "sigma_range" : "sigma_direction_urad") + " layer (" +
            std::to_string(m->cols()) + " x " + std::to_string(m->rows()) + ")");
    }
    if (sigmaR) sr = static_cast<float>((*sigmaR)(v, u) * units);
    if (sigmaD) sd = static_cast<float>((*sigmaD)(v, u) * 1e-6);
    return std::pair<float, float>(sr, sd);
  };

  if (!obs.points3D_x.empty()) {
    const std::size_t n = obs.points3D_x.size();
    if (obs.points3D_y.size() != n || obs.points3D_z.size() != n)
      throw ObservationError("points3D_x/y/z have different lengths (" + std::to_string(n) + ", " +
                             std::to_string(obs.points3D_y.size()) + ", " +
                             std::to_string(obs.points3D_z.size()) + ")");
    const bool indexed = !obs.points3D_idxs_x.empty() || !obs.points3D_idxs_y.empty();
    if (indexed && (obs.points3D_idxs_x.size() != n || obs.points3D_idxs_y.size() != n))
      throw ObservationError("points3D_idxs_x/y must be empty or as long as points3D_x (" +
                             std::to_string(n) + ")");
    if (!indexed && (sigmaR || sigmaD))
      throw ObservationError(
          "the observation has sigma layers but no points3D_idxs_x/y to look them up");
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double x = obs.points3D_x[i], y = obs.points3D_y[i], z = obs.points3D_z[i];
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
        throw ObservationError("point " + std::to_string(i) + " of points3D is not finite");
      if (x == 0 && y == 0 && z == 0) {
        ++counts.noReturn;
        continue;
      }
      ++counts.measured;
      std::pair<float, float> s{defaultSigma, static_cast<float>(opt.stereoSigmaDirection)};
      if (indexed)
        s = sigmasAt(obs.points3D_idxs_y[i], obs.points3D_idxs_x[i], static_cast<long>(i));
      if (!std::isfinite(s.first) || !std::isfinite(s.second))
        throw ObservationError("point " + std::to_string(i) + " has a sigma that is not finite");
      addPoint(out, o, tf.apply(x, y, z), s.first, s.second, cx, cy, opt, counts);
    }
    return;
  }
  if (!obs.hasRangeImage || obs.rangeImage.rows() == 0)
    throw ObservationError("the observation has neither points3D nor a range image");
  const auto cam = decodePanorama(obs.cameraParams, kCylindricalRangeImageName);
  if (!cam)
    throw ObservationError(std::string("the range image's cameraParams are not the '") +
                           kCylindricalRangeImageName +
                           "' layout (strata/camera_models.h) and there are no points3D");
  const auto rows = static_cast<std::size_t>(obs.rangeImage.rows());
  const auto cols = static_cast<std::size_t>(obs.rangeImage.cols());
  if (static_cast<int>(rows) != cam->height || static_cast<int>(cols) != cam->width)
    throw ObservationError("the range image is " + std::to_string(cols) + " x " +
                           std::to_string(rows) + " but its camera says " +
                           std::to_string(cam->width) + " x " + std::to_string(cam->height));
  out.reserve(rows * cols);
  for (std::size_t v = 0; v < rows; ++v)
    for (std::size_t u = 0; u < cols; ++u) {
      const double r = obs.rangeImage(v, u) * units;
      if (r <= 0) {
        ++counts.noReturn;
        continue;
      }
      ++counts.measured;
      const auto d = cam->pixelToRay(static_cast<double>(u), static_cast<double>(v));
      const auto s = sigmasAt(v, u, -1);
      addPoint(out, o, tf.apply(r * d.x, r * d.y, r * d.z), s.first, s.second, cx, cy, opt, counts);
    }
}

std::vector<MeasuredRay> stereoRays(const mrpt::obs::CObservation3DRangeScan& obs,
                                    const mrpt::poses::CPose3D& robot, const RayOptions& opt,
                                    RayCounts& counts) {
  std::vector<MeasuredRay> out;
  stereoRays(obs, robot, opt, counts, out);
  return out;
}

std::vector<MeasuredRay> lrfRays(const mrpt::obs::CObservation2DRangeScan& obs,
                                 const mrpt::poses::CPose3D& robot, const RayOptions& opt,
                                 RayCounts& counts) {
  checkFinitePose(obs.sensorPose, "the sensor pose");
  const Transform tf(robot + obs.sensorPose);
  const Vec3f o = tf.origin();
  const double cx = robot.x(), cy = robot.y();
  const std::size_t n = obs.getScanSize();
  std::vector<MeasuredRay> out;
  out.reserve(n);
  const float sr = static_cast<float>(opt.lrfSigmaRange);
  const float sd = static_cast<float>(opt.lrfSigmaDirection);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = n > 1 ? obs.getScanAngle(i) : 0.0;
    const double r = obs.getScanRange(i);
    const bool valid = obs.getScanRangeValidity(i);
    if (valid && (!std::isfinite(r) || r < 0))
      throw ObservationError("beam " + std::to_string(i) + " has a valid range that is " +
                             (std::isfinite(r) ? "negative" : "not finite"));
    if (valid && r > 0) {
      ++counts.measured;
      addPoint(out, o, tf.apply(r * std::cos(a), r * std::sin(a), 0), sr, sd, cx, cy, opt, counts);
      continue;
    }
    ++counts.noReturn;
    if (!opt.lrfNoReturnFree) continue;
    // no echo: free up to maxRange (and not beyond the scanner's own maximum range)
    const double reach =
        obs.maxRange > 0 && std::isfinite(obs.maxRange) ? std::min<double>(obs.maxRange, 1e3) : 1e3;
    const Vec3f far = tf.apply(reach * std::cos(a), reach * std::sin(a), 0);
    if (auto e = cutAtRadius(o, far, cx, cy, opt.maxRange)) {
      out.push_back(MeasuredRay{o, *e, 0, 0, false});
      ++counts.used;
    }
  }
  return out;
}

}  // namespace strata::voxel_map
