#include "synthetic_scene.h"

#include <strata/camera_models.h>

#include "virtual_scans/scan_adapter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace strata::virtual_scans::synth {

namespace {

constexpr double kTwoPi = 6.283185307179586;

double hitBox(const Scene::Box& b, const V3& o, const V3& d) {
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  const double lo[3] = {b.lo.x, b.lo.y, b.lo.z}, hi[3] = {b.hi.x, b.hi.y, b.hi.z};
  const double oo[3] = {o.x, o.y, o.z}, dd[3] = {d.x, d.y, d.z};
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(dd[a]) < 1e-12) {
      if (oo[a] < lo[a] || oo[a] > hi[a]) return -1;
      continue;
    }
    double ta = (lo[a] - oo[a]) / dd[a], tb = (hi[a] - oo[a]) / dd[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return -1;
  }
  return t0 > 1e-9 ? t0 : -1;
}

double hitCylinder(const Scene::Cylinder& c, const V3& o, const V3& d) {
  const double ox = o.x - c.x, oy = o.y - c.y;
  const double a = d.x * d.x + d.y * d.y;
  if (a < 1e-12) return -1;
  const double b = 2 * (ox * d.x + oy * d.y), cc = ox * ox + oy * oy - c.radius * c.radius;
  const double disc = b * b - 4 * a * cc;
  if (disc < 0) return -1;
  const double t = (-b - std::sqrt(disc)) / (2 * a);
  if (t <= 1e-9) return -1;
  const double z = o.z + t * d.z;
  return (z >= c.z0 && z <= c.z1) ? t : -1;
}

double hitSphere(const V3& c, double r, const V3& o, const V3& d) {
  const double ox = o.x - c.x, oy = o.y - c.y, oz = o.z - c.z;
  const double b = ox * d.x + oy * d.y + oz * d.z;
  const double cc = ox * ox + oy * oy + oz * oz - r * r;
  const double disc = b * b - cc;
  if (disc < 0) return -1;
  const double t = -b - std::sqrt(disc);
  return t > 1e-9 ? t : -1;
}

V3 sensorDirection(const SensorConfig& cfg, std::size_t i, std::size_t j) {
  const double az = cfg.az0 + cfg.azStep * static_cast<double>(i) + cfg.yaw;
  const double el = cfg.el0 + cfg.elStep * static_cast<double>(j);
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

}  // namespace

void Scene::addScatter(V3 centre, V3 radii, int count, double rMin, double rMax, Class cls,
                       std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), ur(rMin, rMax);
  Cluster c;
  c.centre = centre;
  c.boundRadius = std::max({radii.x, radii.y, radii.z}) + rMax;
  while (static_cast<int>(c.spheres.size()) < count) {
    const double a = u(rng), b = u(rng), e = u(rng);
    if (a * a + b * b + e * e > 1) continue;
    c.spheres.push_back(
        {{centre.x + a * radii.x, centre.y + b * radii.y, centre.z + e * radii.z}, ur(rng), cls});
  }
  clusters.push_back(std::move(c));
}

void Scene::addBike(double x, double y, double yaw, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ur(0.015, 0.03);
  Cluster c;
  c.centre = {x, y, 0.55};
  c.boundRadius = 1.1;
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  auto put = [&](double along, double up) {
    c.spheres.push_back({{x + along * cy, y + along * sy, up}, ur(rng), kBike});
  };
  auto tube = [&](double a0, double u0, double a1, double u1) {
    const double len = std::hypot(a1 - a0, u1 - u0);
    const int n = std::max(2, static_cast<int>(len / 0.05));
    for (int k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      put(a0 + t * (a1 - a0), u0 + t * (u1 - u0));
    }
  };
  for (double hub : {-0.55, 0.55})
    for (int k = 0; k < 44; ++k) {
      const double a = kTwoPi * k / 44.0;
      put(hub + 0.34 * std::cos(a), 0.35 + 0.34 * std::sin(a));
    }
  tube(-0.55, 0.35, -0.1, 0.9);  // seat stay
  tube(-0.55, 0.35, 0.0, 0.4);   // chain stay
  tube(0.0, 0.4, -0.1, 0.9);     // seat tube
  tube(-0.1, 0.9, 0.45, 0.9);    // top tube
  tube(0.0, 0.4, 0.45, 0.85);    // down tube
  tube(0.55, 0.35, 0.45, 1.0);   // fork and head tube
  clusters.push_back(std::move(c));
}

double castRay(const Scene& scene, const V3& o, const V3& d, double maxRange, Class& cls) {
  double best = maxRange;
  cls = kNothing;
  if (scene.hasGround) {
    const double den = d.z - scene.groundSlopeX * d.x;
    if (std::fabs(den) > 1e-12) {
      const double t = (scene.groundZ0 + scene.groundSlopeX * o.x - o.z) / den;
      if (t > 1e-9 && t < best) {
        best = t;
        cls = kGround;
      }
    }
  }
  for (const auto& b : scene.boxes) {
    const double t = hitBox(b, o, d);
    if (t > 0 && t < best) {
      best = t;
      cls = b.cls;
    }
  }
  for (const auto& c : scene.cylinders) {
    const double t = hitCylinder(c, o, d);
    if (t > 0 && t < best) {
      best = t;
      cls = c.cls;
    }
  }
  for (const auto& cl : scene.clusters) {
    // Skip the cluster when its bounding sphere is missed or farther than the best hit.
    const double bx = cl.centre.x - o.x, by = cl.centre.y - o.y, bz = cl.centre.z - o.z;
    const double along = bx * d.x + by * d.y + bz * d.z;
    const double dist2 = bx * bx + by * by + bz * bz - along * along;
    if (dist2 > cl.boundRadius * cl.boundRadius || along - cl.boundRadius > best) continue;
    for (const auto& s : cl.spheres) {
      const double t = hitSphere(s.c, s.radius, o, d);
      if (t > 0 && t < best) {
        best = t;
        cls = s.cls;
      }
    }
  }
  return cls == kNothing ? -1 : best;
}

RangeImage renderImage(const Scene& scene, const SensorConfig& cfg,
                       std::vector<std::uint8_t>* labels) {
  RangeImage img;
  img.resize(cfg.rows, cfg.cols);
  if (labels) labels->assign(img.size(), kNothing);
  std::mt19937_64 rng(cfg.seed);
  std::normal_distribution<double> noise(0.0, cfg.noiseSigma > 0 ? cfg.noiseSigma : 1.0);
  const V3 o{cfg.offsetX, cfg.offsetY, cfg.height};
  img.sensorX = o.x;
  img.sensorY = o.y;
  img.sensorZ = o.z;
  img.maxRange = cfg.maxRange;
  for (std::size_t i = 0; i < cfg.cols; ++i)
    for (std::size_t j = 0; j < cfg.rows; ++j) {
      const V3 d = sensorDirection(cfg, i, j);
      Class cls;
      double t = castRay(scene, o, d, cfg.maxRange, cls);
      const double n = cfg.noiseSigma > 0 ? noise(rng) : 0.0;
      if (t < 0) continue;
      t += n;
      if (t <= 0 || t >= cfg.maxRange) continue;
      const std::size_t k = img.index(i, j);
      img.range[k] = static_cast<float>(t);
      img.x[k] = static_cast<float>(o.x + t * d.x);
      img.y[k] = static_cast<float>(o.y + t * d.y);
      img.z[k] = static_cast<float>(o.z + t * d.z);
      if (labels) (*labels)[k] = cls;
    }
  const bool full =
      std::fabs(static_cast<double>(cfg.cols) * cfg.azStep - kTwoPi) < 0.5 * cfg.azStep;
  img.setAzimuths(cfg.az0 + cfg.yaw, cfg.azStep, full);
  std::vector<double> elevation(cfg.rows);
  for (std::size_t j = 0; j < cfg.rows; ++j)
    elevation[j] = cfg.el0 + cfg.elStep * static_cast<double>(j);
  img.setRowSpans(elevation);
  img.computeRadial();
  return img;
}

mrpt::obs::CObservation3DRangeScan::Ptr renderObservation(const Scene& scene,
                                                          const SensorConfig& cfg, bool withPoints,
                                                          bool layout, bool leftToRight,
                                                          bool topDown) {
  auto obs = mrpt::obs::CObservation3DRangeScan::Create();
  obs->sensorLabel = "SCAN3D";
  obs->sensorPose = mrpt::poses::CPose3D(cfg.offsetX, cfg.offsetY, cfg.height, cfg.yaw, 0, 0);
  obs->maxRange = static_cast<float>(cfg.maxRange);
  obs->rangeUnits = 0.001f;
  obs->range_is_depth = false;
  obs->hasRangeImage = true;
  obs->rangeImage_setSize(static_cast<int>(cfg.rows), static_cast<int>(cfg.cols));
  obs->rangeImage.fill(0);
  obs->hasPoints3D = withPoints;
  std::mt19937_64 rng(cfg.seed);
  std::normal_distribution<double> noise(0.0, cfg.noiseSigma > 0 ? cfg.noiseSigma : 1.0);
  SensorConfig local = cfg;
  local.yaw = 0;  // directions in the sensor frame
  const V3 o{cfg.offsetX, cfg.offsetY, cfg.height};
  for (std::size_t i = 0; i < cfg.cols; ++i)
    for (std::size_t j = 0; j < cfg.rows; ++j) {
      const V3 dl = sensorDirection(local, i, j);
      const V3 d = sensorDirection(cfg, i, j);
      Class cls;
      double t = castRay(scene, o, d, cfg.maxRange, cls);
      const double n = cfg.noiseSigma > 0 ? noise(rng) : 0.0;
      if (t < 0) continue;
      t += n;
      if (t <= 0 || t >= cfg.maxRange) continue;
      const auto units = static_cast<std::uint16_t>(std::clamp(std::lround(t / 0.001), 1L, 65535L));
      const std::size_t c = leftToRight ? cfg.cols - 1 - i : i;
      const std::size_t r = topDown ? cfg.rows - 1 - j : j;
      obs->rangeImage(static_cast<int>(r), static_cast<int>(c)) = units;
      if (withPoints) {
        const double q = units * 0.001;
        obs->points3D_x.push_back(static_cast<float>(q * dl.x));
        obs->points3D_y.push_back(static_cast<float>(q * dl.y));
        obs->points3D_z.push_back(static_cast<float>(q * dl.z));
        obs->points3D_idxs_x.push_back(static_cast<std::uint16_t>(c));
        obs->points3D_idxs_y.push_back(static_cast<std::uint16_t>(r));
      }
    }
  if (layout) {
    SphericalRangeImageLayout l;
    l.rows = cfg.rows;
    l.cols = cfg.cols;
    l.azimuth0 = leftToRight ? cfg.az0 + cfg.azStep * static_cast<double>(cfg.cols - 1) : cfg.az0;
    l.azimuthStep = leftToRight ? -cfg.azStep : cfg.azStep;
    l.elevation0 = topDown ? cfg.el0 + cfg.elStep * static_cast<double>(cfg.rows - 1) : cfg.el0;
    l.elevationStep = topDown ? -cfg.elStep : cfg.elStep;
    encodeLayout(l, obs->cameraParams);
  } else {
    // A dummy pinhole, as scan_import writes it: carries only the size.
    obs->cameraParams.ncols = static_cast<std::uint32_t>(cfg.cols);
    obs->cameraParams.nrows = static_cast<std::uint32_t>(cfg.rows);
    obs->cameraParams.fx(1.0);
    obs->cameraParams.fy(1.0);
    obs->cameraParams.cx(static_cast<double>(cfg.cols) / 2.0);
    obs->cameraParams.cy(static_cast<double>(cfg.rows) / 2.0);
  }
  return obs;
}

Scene urbanScene(std::uint64_t seed) {
  Scene s;
  s.addBox({12.0, -15.0, 0.0}, {12.5, 10.0, 8.0}, kWall);  // facade ahead
  s.addBox({-10.0, -9.0, 0.0}, {12.0, -8.5, 6.0}, kWall);  // facade on the right
  s.addBox({-14.0, 7.5, 0.0}, {-4.0, 8.0, 4.0}, kWall);    // facade behind left
  s.addBox({5.0, 2.0, 0.3}, {9.3, 3.8, 1.45}, kBox);       // a car-sized box
  s.addBox({-6.0, -5.0, 0.0}, {-5.7, 5.0, 0.8}, kBox);     // a low wall
  s.cylinders.push_back({4.0, -5.0, 0.2, 0.0, 3.2, kTrunk});
  s.addScatter({4.0, -5.0, 4.3}, {2.2, 2.2, 1.4}, 700, 0.05, 0.10, kCanopy, seed);
  s.cylinders.push_back({-3.0, 5.0, 0.25, 0.0, 3.0, kTrunk});
  s.addScatter({-3.0, 5.0, 4.2}, {2.5, 2.5, 1.5}, 800, 0.05, 0.10, kCanopy, seed + 1);
  s.addBike(8.5, -7.0, 0.3, seed + 2);
  s.addBike(9.5, -6.8, 0.2, seed + 3);
  s.addBike(10.5, -7.1, 0.4, seed + 4);
  s.cylinders.push_back({-2.0, -3.0, 0.1, 0.0, 2.2, kBar});  // crossbar posts
  s.cylinders.push_back({-2.0, 3.0, 0.1, 0.0, 2.2, kBar});
  s.addBox({-2.1, -3.0, 2.0}, {-1.9, 3.0, 2.2}, kBar);  // crossbar above the robot
  return s;
}

}  // namespace strata::virtual_scans::synth
