/// Ground truth for the textured_model tests and benchmark: plane segments on the true walls of
/// datasets/worlds/office.world (split into the four layer bands of Sec. IV), panoramas the
/// simulator renders on the acquisition route, and the world's own colour at any texel.
#pragma once

#include "textured_model/extraction.h"
#include "textured_model/model.h"

#include "sim_world/omnistereo.h"
#include "sim_world/route.h"
#include "sim_world/scene.h"
#include "sim_world/world_parser.h"

#include <mrpt/math/TPolygon3D.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace strata::textured_model::testing {

namespace sim = strata::sim_world;

/// Vertical wall stretches (floor-plan line, the side facing the route) with nothing in front.
struct WallStretch {
  double ax, ay, bx, by;
};

/// Corridor walls of office.world clear of furniture and doors (see the world file): the south
/// wall's inner face (y = 0) west of door_s1 and between the cabinet and door_s2, the north
/// wall's inner face (y = 2.4) east of the bin, and the west end wall (x = 0).
inline std::vector<WallStretch> officeCorridorWalls() {
  return {{0.0, 0.0, 1.8, 0.0}, {4.5, 0.0, 6.5, 0.0}, {6.5, 0.0, 8.9, 0.0},
          {4.9, 2.4, 2.9, 2.4}, {2.9, 2.4, 0.7, 2.4}, {0.0, 2.4, 0.0, 0.0}};
}

/// The stretches split into the layer bands 0-0.60, 0.60-0.85, 0.85-1.20, 1.20-1.60 m (the
/// layered_contours product's shape: contract order a@zMin, b@zMin, b@zMax, a@zMax).
inline std::vector<mrpt::math::TPolygon3D> wallQuads(const std::vector<WallStretch>& walls) {
  const double bands[5] = {0.0, 0.60, 0.85, 1.20, 1.60};
  std::vector<mrpt::math::TPolygon3D> out;
  for (int l = 0; l < 4; ++l)
    for (const auto& w : walls) {
      Segment s{l, w.ax, w.ay, w.bx, w.by, bands[l], bands[l + 1]};
      out.push_back(toPolygon(s));
    }
  return out;
}

inline std::shared_ptr<const sim::Scene> officeScene() {
  return std::make_shared<const sim::Scene>(
      sim::loadWorld(std::string(STRATA_SOURCE_DIR) + "/datasets/worlds/office.world"));
}

/// Robot poses of the acquisition route, positions [first, last].
inline std::vector<mrpt::poses::CPose3D> routePoses(const sim::Scene& scene, std::size_t first,
                                                    std::size_t last) {
  const auto samples = sim::samplePositions(*scene.world().route("acquisition"));
  std::vector<mrpt::poses::CPose3D> out;
  for (std::size_t k = first; k <= last && k < samples.size(); ++k)
    out.emplace_back(samples[k].x, samples[k].y, 0.0, samples[k].yaw, 0.0, 0.0);
  return out;
}

/// The simulated stereo observation at `pose` (noise sigma as the sim's default, 2 grey levels).
inline mrpt::obs::CObservationStereoImages::Ptr stereoAt(const sim::Scene& scene,
                                                         const mrpt::poses::CPose3D& pose,
                                                         std::uint64_t seed) {
  sim::OmniStereoConfig c;
  return sim::simulateOmniStereo(scene, pose, c, seed, mrpt::Clock::time_point{}, false).obs;
}

/// A View of the upper panorama of `obs` at robot pose `pose`.
inline View viewOf(const mrpt::obs::CObservationStereoImages& obs, const mrpt::poses::CPose3D& pose,
                   std::size_t frame) {
  const auto rig = decodeRig(obs);
  View v;
  v.frame = frame;
  v.camera = rig->camera;
  v.cameraPose = pose + mrpt::poses::CPose3D(0, 0, rig->upperCenter().z, 0, 0, 0);
  v.image = obs.imageLeft.asCvMat<cv::Mat>(mrpt::img::DEEP_COPY);
  return v;
}

/// The world's own colour (BGR) at world point p seen from camera centre c through panorama
/// `cam`: the simulator's shading at the true surface hit, filtered for that panorama's pixel
/// footprint (as sim_world/omnistereo.cpp filters it). False when the first surface from c towards
/// p is not at p (the wall is hidden there by something the model does not have).
inline bool trueColour(const sim::Scene& scene, const mrpt::math::TPoint3D& c,
                       const mrpt::math::TPoint3D& p, const CylindricalPanorama& cam,
                       cv::Vec3b& bgr) {
  const sim::Vec3 o{c.x, c.y, c.z};
  const sim::Vec3 d{p.x - c.x, p.y - c.y, p.z - c.z};
  const double dist = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  const sim::Ray ray{o, d / dist};
  sim::Hit hit;
  if (!scene.cast(ray, dist + 1.0, hit) || std::abs(hit.range - dist) > 0.01) return false;
  const double cosInc = std::max(
      0.25,
      std::abs(hit.normal.x * ray.dir.x + hit.normal.y * ray.dir.y + hit.normal.z * ray.dir.z));
  const double pixelAngle = std::max(2 * M_PI / cam.width, 1.0 / cam.focal());
  const auto col = scene.shade(hit, hit.range * pixelAngle / cosInc);
  auto q = [](float x) {
    return static_cast<unsigned char>(std::clamp(255.0f * x + 0.5f, 0.0f, 255.0f));
  };
  bgr = cv::Vec3b(q(col.b), q(col.g), q(col.r));
  return true;
}

}  // namespace strata::textured_model::testing
