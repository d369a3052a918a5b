#include "colored_map.h"

#include <mrpt/poses/CPose3D.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace strata::colored_2d_map {

namespace {

bool finite(const mrpt::poses::CPose3D& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()) &&
         std::isfinite(p.yaw()) && std::isfinite(p.pitch()) && std::isfinite(p.roll());
}

void checkGeometry(const mrpt::obs::CObservation2DRangeScan& scan) {
  if (!finite(scan.sensorPose)) throw std::invalid_argument("the scan's sensor pose is not finite");
  if (!std::isfinite(scan.aperture) || scan.aperture < 0 || scan.aperture > 2 * M_PI + 1e-6)
    throw std::invalid_argument("the scan's aperture (" + std::to_string(scan.aperture) +
                                " rad) is not within [0, 2 pi]");
}

// Angle of ray k in the scan frame (the documented geometry of CObservation2DRangeScan).
double rayAngle(const mrpt::obs::CObservation2DRangeScan& scan, std::size_t k) {
  const std::size_t n = scan.getScanSize();
  const double a =
      n > 1 ? -0.5 * scan.aperture + scan.aperture * static_cast<double>(k) / (n - 1) : 0.0;
  return scan.rightToLeft ? a : -a;
}

}  // namespace

std::size_t NodeScans::obstacleHits() const {
  return static_cast<std::size_t>(std::count_if(obstacleRays.begin(), obstacleRays.end(),
                                                [](const ObstacleRay& r) { return r.hit(); }));
}

std::vector<Point> scanPointsInRobotFrame(const mrpt::obs::CObservation2DRangeScan& scan,
                                          ScanConversion* stats) {
  checkGeometry(scan);
  ScanConversion st;
  std::vector<Point> out;
  const std::size_t n = scan.getScanSize();
  st.rays = n;
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (!scan.getScanRangeValidity(k)) continue;
    const double r = scan.getScanRange(k);
    if (!std::isfinite(r) || r < 0) {
      ++st.nonFinite;
      continue;
    }
    const double a = rayAngle(scan, k);
    double gx, gy, gz;
    scan.sensorPose.composePoint(r * std::cos(a), r * std::sin(a), 0.0, gx, gy, gz);
    out.emplace_back(gx, gy);
    ++st.valid;
  }
  if (stats) *stats = st;
  return out;
}

void obstacleRaysInRobotFrame(const mrpt::obs::CObservation2DRangeScan& scan, Point& origin,
                              std::vector<ObstacleRay>& rays, ScanConversion* stats) {
  checkGeometry(scan);
  ScanConversion st;
  const std::size_t n = scan.getScanSize();
  st.rays = n;
  origin = Point(scan.sensorPose.x(), scan.sensorPose.y());
  rays.clear();
  rays.reserve(n);
  const double yaw = scan.sensorPose.yaw();
  for (std::size_t k = 0; k < n; ++k) {
    ObstacleRay ray;
    ray.angle = static_cast<float>(yaw + rayAngle(scan, k));
    if (scan.getScanRangeValidity(k)) {
      const float r = scan.getScanRange(k);
      if (std::isfinite(r) && r >= 0) {
        ray.range = r;
        ++st.valid;
      } else {
        ++st.nonFinite;
      }
    }
    rays.push_back(ray);
  }
  if (stats) *stats = st;
}

void ColoredMap::add(NodeScans node) {
  if (!nodes_.empty() && node.frame <= nodes_.back().frame)
    throw std::invalid_argument("nodes must be added in increasing frame order");
  nodes_.push_back(std::move(node));
}

bool ColoredMap::setPose(std::size_t frame, const Pose& pose) {
  auto it = std::lower_bound(nodes_.begin(), nodes_.end(), frame,
                             [](const NodeScans& n, std::size_t f) { return n.frame < f; });
  if (it == nodes_.end() || it->frame != frame) return false;
  const bool changed =
      !it->hasPose || it->pose.x != pose.x || it->pose.y != pose.y || it->pose.phi != pose.phi;
  it->pose = pose;
  it->hasPose = true;
  return changed;
}

std::size_t ColoredMap::nodesWithPose() const {
  return static_cast<std::size_t>(
      std::count_if(nodes_.begin(), nodes_.end(), [](const NodeScans& n) { return n.hasPose; }));
}

std::vector<Point> ColoredMap::landmarkPoints() const {
  std::vector<Point> out;
  for (const auto& n : nodes_) {
    if (!n.hasPose) continue;
    for (const auto& p : n.landmarks) out.push_back(toMap(n.pose, p));
  }
  return out;
}

std::vector<Point> ColoredMap::obstaclePoints() const {
  std::vector<Point> out;
  for (const auto& n : nodes_) {
    if (!n.hasPose) continue;
    for (const auto& r : n.obstacleRays) {
      if (!r.hit()) continue;
      const Point local(n.obstacleOrigin.x + r.range * std::cos(r.angle),
                        n.obstacleOrigin.y + r.range * std::sin(r.angle));
      out.push_back(toMap(n.pose, local));
    }
  }
  return out;
}

std::vector<Point> ColoredMap::nodePositions() const {
  std::vector<Point> out;
  for (const auto& n : nodes_)
    if (n.hasPose) out.emplace_back(n.pose.x, n.pose.y);
  return out;
}

}  // namespace strata::colored_2d_map
