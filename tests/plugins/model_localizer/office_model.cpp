#include "office_model.h"

#include "sim_world/route.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace strata::model_localizer::testing {

namespace sw = strata::sim_world;

namespace {

bool wanted(sw::ClassId c) {
  switch (c) {
    case sw::kWall:
    case sw::kDoor:
    case sw::kFurniture:
    case sw::kDesk:
    case sw::kChair:
    case sw::kShelf:
    case sw::kPc:
    case sw::kMonitor:
    case sw::kContainer:
      return true;
    default:
      return false;
  }
}

/// The texture of quad a -> b, zMin..zMax, seen from its outward side (right of a -> b).
RgbImage renderTexture(const sw::Scene& scene, double ax, double ay, double bx, double by,
                       double zMin, double zMax, double standoff, const TrueModelOptions& o) {
  const int n = std::max(2, o.textureRenderSize);
  const double ex = bx - ax, ey = by - ay, len = std::hypot(ex, ey);
  const sw::Vec3 normal{ey / len, -ex / len, 0};
  RgbImage small;
  small.width = small.height = n;
  small.rgb.assign(3 * static_cast<std::size_t>(n * n), 128);
  std::int32_t hint = -1;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double s = (c + 0.5) / n, z = zMax - (zMax - zMin) * (r + 0.5) / n;
      const sw::Vec3 p{ax + s * ex, ay + s * ey, z};
      sw::Ray ray{p + normal * standoff, -normal};
      sw::Hit hit;
      if (!scene.cast(ray, 2 * standoff + 0.05, hit, 1e-6, hint)) continue;
      hint = hit.primitive;
      const sw::Color col = scene.shade(hit, std::max(o.textureFootprint, len / n));
      std::uint8_t* px = small.at(c, r);
      const float rgb[3] = {col.r, col.g, col.b};
      for (int k = 0; k < 3; ++k)
        px[k] = static_cast<std::uint8_t>(std::clamp(255.0 * rgb[k] + 0.5, 0.0, 255.0));
    }
  RgbImage big;
  big.width = big.height = kTextureSize;
  big.rgb.resize(3 * static_cast<std::size_t>(kTextureSize * kTextureSize));
  for (int r = 0; r < kTextureSize; ++r)
    for (int c = 0; c < kTextureSize; ++c)
      std::copy_n(small.at(c * n / kTextureSize, r * n / kTextureSize), 3, big.at(c, r));
  return big;
}

struct Outline {
  std::vector<std::pair<double, double>> corners;  ///< counter-clockwise
  double z0 = 0, z1 = 0, standoff = 0.02;
};

void addQuads(const sw::Scene& scene, const Outline& ol, const TrueModelOptions& o,
              std::vector<ModelSegment>& out) {
  struct Band {
    int layer;
    double lo, hi;
  };
  std::vector<Band> bands;
  if (ol.z0 <= o.lrfHeight && ol.z1 >= o.lrfHeight)
    bands.push_back({0, ol.z0, std::min(ol.z1, o.layerBounds[0])});
  for (int l = 1; l <= 3; ++l) {
    const double lo = std::max(ol.z0, o.layerBounds[l - 1]), hi = std::min(ol.z1, o.layerBounds[l]);
    if (hi - lo > 0.01) bands.push_back({l, lo, hi});
  }
  const std::size_t n = ol.corners.size();
  for (const Band& b : bands)
    for (std::size_t i = 0; i < n; ++i) {
      const auto [x0, y0] = ol.corners[i];
      const auto [x1, y1] = ol.corners[(i + 1) % n];
      const double len = std::hypot(x1 - x0, y1 - y0);
      if (len < 0.01) continue;
      const int pieces = std::max(1, static_cast<int>(std::ceil(len / o.maxPieceLength)));
      for (int k = 0; k < pieces; ++k) {
        ModelSegment s;
        s.index = static_cast<int>(out.size());
        s.layer = b.layer;
        s.ax = x0 + (x1 - x0) * k / pieces;
        s.ay = y0 + (y1 - y0) * k / pieces;
        s.bx = x0 + (x1 - x0) * (k + 1) / pieces;
        s.by = y0 + (y1 - y0) * (k + 1) / pieces;
        s.zMin = b.lo;
        s.zMax = b.hi;
        if (o.textures) {
          s.texture = renderTexture(scene, s.ax, s.ay, s.bx, s.by, s.zMin, s.zMax, ol.standoff, o);
          s.texturePath = "textures/seg_" + std::to_string(s.index) + ".png";
          s.sourceFrame = 0;
          s.mappedAreaPx = 1;
        }
        out.push_back(std::move(s));
      }
    }
}

}  // namespace

std::vector<ModelSegment> trueSegments(const sw::Scene& scene, const TrueModelOptions& o) {
  std::vector<ModelSegment> out;
  for (const sw::Primitive& p : scene.world().primitives) {
    if (!wanted(p.cls)) continue;
    Outline ol;
    if (p.type == sw::ShapeType::Box) {
      const sw::Vec3 c0 = p.rotation.column(0), c1 = p.rotation.column(1),
                     c2 = p.rotation.column(2);
      if (std::abs(c2.z) < 0.999) continue;  // tilted bars (chair legs)
      const double hz = p.half.z;
      ol.z0 = p.center.z - hz;
      ol.z1 = p.center.z + hz;
      const double sx[4] = {1, 1, -1, -1}, sy[4] = {-1, 1, 1, -1};
      // Counter-clockwise in the world when c0 x c1 points up.
      const bool ccw = c0.x * c1.y - c0.y * c1.x > 0;
      for (int k = 0; k < 4; ++k) {
        const int j = ccw ? k : 3 - k;
        ol.corners.push_back({p.center.x + sx[j] * p.half.x * c0.x + sy[j] * p.half.y * c1.x,
                              p.center.y + sx[j] * p.half.x * c0.y + sy[j] * p.half.y * c1.y});
      }
    } else if (p.type == sw::ShapeType::Cylinder) {
      if (std::abs(p.axis.z) < 0.999 || p.radius < 0.04) continue;
      ol.z0 = std::min(p.center.z, p.center.z + p.axis.z * p.length);
      ol.z1 = std::max(p.center.z, p.center.z + p.axis.z * p.length);
      ol.standoff = 0.1 * p.radius + 0.02;
      for (int k = 0; k < 8; ++k) {
        const double a = k * M_PI / 4;
        ol.corners.push_back(
            {p.center.x + p.radius * std::cos(a), p.center.y + p.radius * std::sin(a)});
      }
    } else {
      continue;
    }
    addQuads(scene, ol, o, out);
  }
  return out;
}

std::vector<Candidate> routeCandidates(const sw::World& world, const std::string& route) {
  std::vector<Candidate> out;
  const sw::Route* r = world.route(route);
  if (!r) return out;
  double t = 0;
  for (const sw::RouteSample& s : sw::samplePositions(*r)) out.push_back({t++, s.x, s.y, s.yaw});
  return out;
}

mrpt::obs::CObservation3DRangeScan::Ptr truthStereoPoints(const sw::Scene& scene,
                                                          const mrpt::poses::CPose3D& truePose,
                                                          const OmniStereoRig& rig,
                                                          double disparitySigma, std::uint64_t seed,
                                                          int stride, const std::string& label) {
  const auto up = rig.upperCenter();
  const sw::Panorama pano =
      sw::renderPanorama(scene, truePose, rig.camera, sw::Vec3{up.x, up.y, up.z}, 50.0, 0.0, seed);
  auto obs = mrpt::obs::CObservation3DRangeScan::Create();
  obs->sensorLabel = label;
  obs->sensorPose = mrpt::poses::CPose3D(up.x, up.y, up.z, 0, 0, 0);
  obs->hasPoints3D = true;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double fb = rig.camera.focal() * rig.baseline;
  for (int v = 0; v < pano.height; v += stride)
    for (int u = 0; u < pano.width; u += stride) {
      const float r = pano.range[static_cast<std::size_t>(v) * pano.width + u];
      if (!(r > 0)) continue;
      const auto d = rig.camera.pixelToRay(u, v);
      double x = d.x * r, y = d.y * r, z = d.z * r;
      const double rho = std::hypot(x, y);
      if (rho < 1e-3) continue;
      const double noisy = rho + normal(rng) * rho * rho / fb * disparitySigma;
      if (noisy <= 0.05) continue;
      const double k = noisy / rho;
      x *= k;
      y *= k;
      z *= k;
      obs->points3D_x.push_back(static_cast<float>(x));
      obs->points3D_y.push_back(static_cast<float>(y));
      obs->points3D_z.push_back(static_cast<float>(z));
    }
  return obs;
}

}  // namespace strata::model_localizer::testing
