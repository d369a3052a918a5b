#include "office_observations.h"

#include "sim_world/lrf.h"
#include "sim_world/omnistereo.h"
#include "sim_world/route.h"
#include "sim_world/world_parser.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace strata::voxel_map::testdata {

OfficeData makeOffice(const std::string& worldFile, std::size_t step, std::size_t count,
                      const StereoNoise& noise, std::uint64_t seed) {
  using namespace strata::sim_world;
  OfficeData d;
  d.scene = std::make_unique<Scene>(loadWorld(worldFile));
  const World& world = d.scene->world();
  const Route* route = world.route("acquisition");
  if (!route) throw std::runtime_error(worldFile + ": no acquisition route");
  const auto samples = samplePositions(*route);
  LrfConfig lrfCfg;
  d.lrfPose = lrfCfg.sensorPose;
  const CylindricalPanorama& cam = d.rig.camera;
  const double fb = cam.focal() * d.rig.baseline;
  const double dirSigma = noise.directionPixels * 2 * M_PI / cam.width;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  std::uniform_real_distribution<double> uni(0, 1);
  for (std::size_t i = 0; i < samples.size() && d.frames.size() < count; i += step) {
    OfficeFrame f;
    f.robot = robotPoseOnGround(world, samples[i].x, samples[i].y, samples[i].yaw);
    const auto up = d.rig.upperCenter();
    const Panorama pan =
        renderPanorama(*d.scene, f.robot, cam, Vec3{up.x, up.y, up.z}, noise.maxRange, 0, 1);
    f.trueRange = pan.range;
    f.matched.assign(pan.range.size(), 0);
    auto o = mrpt::obs::CObservation3DRangeScan::Create();
    o->sensorLabel = "OMNI_POINTS";
    o->sensorPose = mrpt::poses::CPose3D(up.x, up.y, up.z, 0, 0, 0);
    encodePanorama(cam, o->cameraParams, kCylindricalRangeImageName);
    o->rangeUnits = 0.001f;
    o->hasRangeImage = true;
    o->rangeImage.resize(cam.height, cam.width);
    o->rangeImage.fill(0);
    auto& sr = o->rangeImageOtherLayers["sigma_range"];
    auto& sd = o->rangeImageOtherLayers["sigma_direction_urad"];
    sr.resize(cam.height, cam.width);
    sr.fill(0);
    sd.resize(cam.height, cam.width);
    sd.fill(0);
    o->hasPoints3D = true;
    std::vector<float> sigmas;
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u) {
        const std::size_t idx = static_cast<std::size_t>(v) * cam.width + u;
        const double r = pan.range[idx];
        const double a = uni(rng), b = uni(rng);  // always two draws: same stream per pixel
        if (!(r > 0) || a < noise.noMatch) continue;
        const auto dir = cam.pixelToRay(u, v);
        const double cosEl = std::hypot(dir.x, dir.y);
        const double rho = r * cosEl;
        const double sigma = rho * rho * noise.sigmaDisparity / fb / std::max(cosEl, 0.1);
        double measured = r + (noise.exactPoints ? 0.0 : sigma * gauss(rng));
        const bool falseMatch = b < noise.falseMatch;
        if (falseMatch) measured = 0.3 + uni(rng) * (1.5 * r - 0.3);
        if (!(measured > 0.05)) continue;
        f.matched[idx] = falseMatch ? 0 : 1;
        const double errSigma = noise.exactPoints ? 0.0 : dirSigma;
        const double ex = dir.x + errSigma * gauss(rng) * -dir.y / std::max(cosEl, 1e-9);
        const double ey = dir.y + errSigma * gauss(rng) * dir.x / std::max(cosEl, 1e-9);
        const double ez = dir.z + errSigma * gauss(rng);
        const double n = std::sqrt(ex * ex + ey * ey + ez * ez);
        o->points3D_x.push_back(static_cast<float>(measured * ex / n));
        o->points3D_y.push_back(static_cast<float>(measured * ey / n));
        o->points3D_z.push_back(static_cast<float>(measured * ez / n));
        o->points3D_idxs_x.push_back(static_cast<std::uint16_t>(u));
        o->points3D_idxs_y.push_back(static_cast<std::uint16_t>(v));
        o->rangeImage(v, u) = static_cast<std::uint16_t>(std::min(65535.0, measured * 1000 + 0.5));
        sr(v, u) = static_cast<std::uint16_t>(std::min(65535.0, sigma * 1000 + 0.5));
        sd(v, u) = static_cast<std::uint16_t>(dirSigma * 1e6 + 0.5);
        sigmas.push_back(static_cast<float>(sigma));
      }
    if (!sigmas.empty()) {
      std::nth_element(sigmas.begin(), sigmas.begin() + sigmas.size() / 2, sigmas.end());
      o->stdError = sigmas[sigmas.size() / 2];
    }
    f.stereo = o;
    const LrfScan scan =
        simulateLrf(*d.scene, f.robot, lrfCfg, seed + 7919 * (i + 1), mrpt::Clock::time_point{});
    f.lrf = scan.obs;
    f.lrfTrueRange = scan.trueRanges;
    d.frames.push_back(std::move(f));
  }
  return d;
}

}  // namespace strata::voxel_map::testdata
