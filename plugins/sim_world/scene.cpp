#include "scene.h"

#include "intersect.h"

#include <algorithm>
#include <cmath>

namespace strata::sim_world {

Scene::Scene(World world) : world_(std::move(world)) {
  std::vector<Aabb> boxes;
  boxes.reserve(world_.primitives.size());
  for (const auto& p : world_.primitives) boxes.push_back(bounds(p));
  bvh_.build(boxes, 4);
  // Store primitives in leaf order so a leaf's primitives are contiguous in memory.
  prims_.reserve(world_.primitives.size());
  for (std::uint32_t id : bvh_.order()) prims_.push_back(world_.primitives[id]);
}

bool Scene::cast(const Ray& ray, double maxRange, Hit& hit, double minRange,
                 std::int32_t hint) const {
  double tMax = maxRange;
  std::int32_t best = -1;
  Vec3 normal;
  double t;
  if (world_.ground && detail::intersectGround(*world_.ground, ray, minRange, tMax, t, normal)) {
    tMax = t;
    best = kGroundPrimitive;
  }
  if (hint >= 0 && static_cast<std::size_t>(hint) < prims_.size()) {
    Vec3 n;
    if (detail::intersectPrimitive(prims_[static_cast<std::size_t>(hint)], ray, minRange, tMax, t,
                                   n))
      tMax = t, normal = n, best = hint;
  }
  bvh_.traverse(ray, tMax, [&](std::uint32_t first, std::uint32_t count, double& limit) {
    for (std::uint32_t i = first; i < first + count; ++i) {
      Vec3 n;
      if (static_cast<std::int32_t>(i) == best) continue;  // the hint, already tested
      if (detail::intersectPrimitive(prims_[i], ray, minRange, limit, t, n)) {
        limit = t;
        normal = n;
        best = static_cast<std::int32_t>(i);
      }
    }
  });
  return fillHit(ray.origin, ray.dir, tMax, normal, best, hit);
}

bool Scene::fillHit(const Vec3& origin, const Vec3& dir, double t, const Vec3& normal,
                    std::int32_t best, Hit& hit) const {
  if (best == -1) {
    hit = Hit();
    return false;
  }
  hit.range = t;
  hit.point = origin + dir * t;
  hit.normal = normal;
  hit.primitive = best;
  hit.cls = best == kGroundPrimitive ? world_.groundClass : prims_[best].cls;
  hit.object = best == kGroundPrimitive ? 0 : prims_[best].object;
  return true;
}

void Scene::castPacket(const Vec3& origin, const Vec3 (&dirs)[kPacket], int active, double maxRange,
                       Hit (&hits)[kPacket], double minRange) const {
  double tMax[kPacket];
  std::int32_t best[kPacket];
  Vec3 normal[kPacket];
  for (int r = 0; r < kPacket; ++r) {
    tMax[r] = maxRange;
    best[r] = -1;
    double t;
    if ((active >> r) & 1 && world_.ground &&
        detail::intersectGround(*world_.ground, {origin, dirs[r]}, minRange, tMax[r], t, normal[r]))
      tMax[r] = t, best[r] = kGroundPrimitive;
  }
  bvh_.traversePacket(
      origin, dirs, active, tMax,
      [&](std::uint32_t first, std::uint32_t count, int mask, double(&limit)[kPacket]) {
        for (int r = 0; r < kPacket; ++r) {
          if (!((mask >> r) & 1)) continue;
          const Ray ray{origin, dirs[r]};
          for (std::uint32_t i = first; i < first + count; ++i) {
            double t;
            Vec3 n;
            if (detail::intersectPrimitive(prims_[i], ray, minRange, limit[r], t, n))
              limit[r] = t, normal[r] = n, best[r] = static_cast<std::int32_t>(i);
          }
        }
      });
  for (int r = 0; r < kPacket; ++r)
    fillHit(origin, dirs[r], tMax[r], normal[r], (active >> r) & 1 ? best[r] : -1, hits[r]);
}

bool Scene::castIgnoring(const Ray& ray, double maxRange, Hit& hit,
                         const std::array<bool, 256>& ignore, double minRange) const {
  double tMax = maxRange, t;
  std::int32_t best = -1;
  Vec3 normal, n;
  if (world_.ground && !ignore[world_.groundClass] &&
      detail::intersectGround(*world_.ground, ray, minRange, tMax, t, n))
    tMax = t, normal = n, best = kGroundPrimitive;
  bvh_.traverse(ray, tMax, [&](std::uint32_t first, std::uint32_t count, double& limit) {
    for (std::uint32_t i = first; i < first + count; ++i)
      if (!ignore[prims_[i].cls] &&
          detail::intersectPrimitive(prims_[i], ray, minRange, limit, t, n))
        limit = t, normal = n, best = static_cast<std::int32_t>(i);
  });
  return fillHit(ray.origin, ray.dir, tMax, normal, best, hit);
}

bool Scene::castBruteForce(const Ray& ray, double maxRange, Hit& hit, double minRange) const {
  double tMax = maxRange, t;
  std::int32_t best = -1;
  Vec3 normal, n;
  if (world_.ground && detail::intersectGround(*world_.ground, ray, minRange, tMax, t, n))
    tMax = t, normal = n, best = kGroundPrimitive;
  for (std::size_t i = 0; i < prims_.size(); ++i)
    if (detail::intersectPrimitive(prims_[i], ray, minRange, tMax, t, n))
      tMax = t, normal = n, best = static_cast<std::int32_t>(i);
  return fillHit(ray.origin, ray.dir, tMax, normal, best, hit);
}

Color Scene::shade(const Hit& hit, double footprint) const {
  if (!hit.hit()) return {0.55f, 0.6f, 0.7f};
  SurfaceCoords sc;
  const Material* m;
  if (hit.primitive == kGroundPrimitive) {
    sc = surfaceCoords(*world_.ground, hit.point);
    m = &world_.materials.at(world_.groundMaterial);
  } else {
    const Primitive& p = prims_[static_cast<std::size_t>(hit.primitive)];
    sc = surfaceCoords(p, hit.point);
    m = &world_.materials.at(p.material);
  }
  const Color c = evaluate(*m, sc.u, sc.v, sc.face, hit.object, footprint);
  // Sky-and-side light: brighter on top faces, faces of different azimuth differ a little.
  const Vec3& n = hit.normal;
  const float light =
      static_cast<float>(std::clamp(0.72 + 0.18 * n.z + 0.10 * (0.6 * n.x + 0.8 * n.y), 0.35, 1.1));
  return {std::min(1.0f, c.r * light), std::min(1.0f, c.g * light), std::min(1.0f, c.b * light)};
}

}  // namespace strata::sim_world
