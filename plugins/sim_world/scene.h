/// @file scene.h
/// The ray caster: a world with its BVH. Casting returns the nearest hit (range, point, normal,
/// class, object, primitive); shading gives the textured, lit colour a camera sees there.
/// A Scene is immutable after construction, so one can serve many threads.
#pragma once

#include "bvh.h"
#include "world.h"

#include <array>
#include <cstdint>

namespace strata::sim_world {

struct Hit {
  double range = 0;             ///< distance along the (unit) ray, metres
  Vec3 point;                   ///< world coordinates of the hit
  Vec3 normal;                  ///< outward unit normal of the surface hit
  ClassId cls = kNone;          ///< kNone when nothing was hit
  std::uint32_t object = 0;     ///< world object id (0: the ground)
  std::int32_t primitive = -1;  ///< index into Scene::primitives(); kGroundPrimitive for the
                                ///< ground; -1 when nothing was hit
  bool hit() const { return cls != kNone; }
};

constexpr std::int32_t kGroundPrimitive = -2;

class Scene {
 public:
  explicit Scene(World world);

  const World& world() const { return world_; }
  /// Primitives in BVH leaf order (Hit::primitive indexes this).
  const std::vector<Primitive>& primitives() const { return prims_; }
  const Bvh& bvh() const { return bvh_; }

  /// Nearest hit with range in (minRange, maxRange). `ray.dir` must be of unit length.
  /// `hint` (a Hit::primitive of a neighbouring ray, or -1) is tested first: for coherent rays
  /// its hit bounds the traversal early. The result does not depend on the hint.
  bool cast(const Ray& ray, double maxRange, Hit& hit, double minRange = 1e-6,
            std::int32_t hint = -1) const;
  /// Up to Bvh::kPacket rays from one origin at once (`hits[r]` valid for the rays in
  /// `active`, bit r = ray r); the same results as cast() ray by ray, faster for coherent rays
  /// such as the rows of a panorama column.
  static constexpr int kPacket = Bvh::kPacket;
  void castPacket(const Vec3& origin, const Vec3 (&dirs)[kPacket], int active, double maxRange,
                  Hit (&hits)[kPacket], double minRange = 1e-6) const;
  /// The same, ignoring every primitive (and the ground) whose class `ignore[cls]` is true.
  bool castIgnoring(const Ray& ray, double maxRange, Hit& hit, const std::array<bool, 256>& ignore,
                    double minRange = 1e-6) const;
  /// The same by testing every primitive (for tests of the BVH).
  bool castBruteForce(const Ray& ray, double maxRange, Hit& hit, double minRange = 1e-6) const;

  /// Colour seen at a hit: the material's texture, filtered for a pixel footprint of
  /// `footprint` metres, under a fixed view-independent light (so both cameras of a stereo pair
  /// see the same colour).
  Color shade(const Hit& hit, double footprint) const;

 private:
  /// The hit at range t along origin + t dir of primitive `best` (kGroundPrimitive: the
  /// ground), or no hit when best is -1; returns whether there is one.
  bool fillHit(const Vec3& origin, const Vec3& dir, double t, const Vec3& normal, std::int32_t best,
               Hit& hit) const;

  World world_;
  std::vector<Primitive> prims_;
  Bvh bvh_;
};

}  // namespace strata::sim_world
