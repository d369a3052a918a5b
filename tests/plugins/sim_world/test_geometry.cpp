// Ray-primitive intersections against analytic answers, the BVH against brute force, signed
// distances, box overlaps and the true occupancy of a box against its analytic volume.
#include "sim_world/bvh.h"
#include "sim_world/occupancy.h"
#include "sim_world/primitives.h"
#include "sim_world/random.h"
#include "sim_world/scene.h"
#include "sim_world/world_builders.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace strata::sim_world;

namespace {

constexpr double kTol = 1e-9;

Ray ray(Vec3 o, Vec3 d) { return {o, normalized(d)}; }

void expectVec(const Vec3& a, const Vec3& b, double tol = kTol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

}  // namespace

TEST(Intersect, SphereFromOutsideAndInside) {
  const Primitive s = makeSphere({5, 0, 0}, 2);
  double t;
  Vec3 n;
  ASSERT_TRUE(intersect(s, ray({0, 0, 0}, {1, 0, 0}), 1e-9, 100, t, n));
  EXPECT_NEAR(t, 3.0, kTol);
  expectVec(n, {-1, 0, 0});
  // Off-centre: chord at height h hits at x = 5 - sqrt(r^2 - h^2).
  ASSERT_TRUE(intersect(s, ray({0, 1.2, 0}, {1, 0, 0}), 1e-9, 100, t, n));
  EXPECT_NEAR(t, 5 - std::sqrt(4 - 1.44), kTol);
  // From inside: the exit point, outward normal.
  ASSERT_TRUE(intersect(s, ray({5, 0, 0}, {0, 0, 1}), 1e-9, 100, t, n));
  EXPECT_NEAR(t, 2.0, kTol);
  expectVec(n, {0, 0, 1});
  // Missed, behind, and beyond tMax.
  EXPECT_FALSE(intersect(s, ray({0, 2.01, 0}, {1, 0, 0}), 1e-9, 100, t, n));
  EXPECT_FALSE(intersect(s, ray({0, 0, 0}, {-1, 0, 0}), 1e-9, 100, t, n));
  EXPECT_FALSE(intersect(s, ray({0, 0, 0}, {1, 0, 0}), 1e-9, 2.99, t, n));
}

TEST(Intersect, OrientedBoxSlabs) {
  // A 2 x 1 x 1 box rotated by 30 deg about z, centred at (4, 0, 0).
  const double yaw = deg2rad(30);
  const Primitive b = makeBox({4, 0, 0}, {2, 1, 1}, Mat3::fromYawPitchRoll(yaw, 0, 0));
  double t;
  Vec3 n;
  // Along the box's local x axis from far away: hits the face at local x = -1.
  const Vec3 ax{std::cos(yaw), std::sin(yaw), 0};
  ASSERT_TRUE(intersect(b, {Vec3{4, 0, 0} - ax * 10, ax}, 1e-9, 100, t, n));
  EXPECT_NEAR(t, 9.0, kTol);
  expectVec(n, -ax);
  // Straight down from above onto the top face (z = 0.5).
  ASSERT_TRUE(intersect(b, ray({4.2, 0.1, 3}, {0, 0, -1}), 1e-9, 100, t, n));
  EXPECT_NEAR(t, 2.5, kTol);
  expectVec(n, {0, 0, 1});
  // Axis-aligned ray along x through the rotated box: it enters through the face at local
  // x = -1 (normal -ex) where dot(o + t x - c, ex) = -1.
  const Vec3 o{0, -0.3, 0};
  const double expected = (-1.0 - dot(o - Vec3{4, 0, 0}, ax)) / ax.x;
  ASSERT_TRUE(intersect(b, ray(o, {1, 0, 0}), 1e-9, 100, t, n));
  EXPECT_NEAR(t, expected, 1e-9);
  expectVec(n, -ax);
  const Vec3 ey{-std::sin(yaw), std::cos(yaw), 0};
  EXPECT_LT(std::abs(dot(o + Vec3{t, 0, 0} - Vec3{4, 0, 0}, ey)), 0.5);  // within the face
  // Inside: exit face.
  ASSERT_TRUE(intersect(b, ray({4, 0, 0}, {0, 0, 1}), 1e-9, 100, t, n));
  EXPECT_NEAR(t, 0.5, kTol);
  // Parallel to a slab and outside it.
  EXPECT_FALSE(intersect(b, ray({0, 0, 0.6}, {1, 0, 0}), 1e-9, 100, t, n));
}

TEST(Intersect, FiniteCylinderSideAndCaps) {
  const Primitive c = makeCylinder({0, 0, 0}, {0, 0, 2}, 0.5);
  double t;
  Vec3 n;
  ASSERT_TRUE(intersect(c, ray({-3, 0, 1}, {1, 0, 0}), 1e-9, 100, t, n));  // side
  EXPECT_NEAR(t, 2.5, kTol);
  expectVec(n, {-1, 0, 0});
  ASSERT_TRUE(intersect(c, ray({0.2, 0.1, 5}, {0, 0, -1}), 1e-9, 100, t, n));  // top cap
  EXPECT_NEAR(t, 3.0, kTol);
  expectVec(n, {0, 0, 1});
  ASSERT_TRUE(intersect(c, ray({0.1, 0, -1}, {0, 0, 1}), 1e-9, 100, t, n));  // bottom cap
  EXPECT_NEAR(t, 1.0, kTol);
  expectVec(n, {0, 0, -1});
  // Above the top: the side is missed, the ray passes over.
  EXPECT_FALSE(intersect(c, ray({-3, 0, 2.01}, {1, 0, 0}), 1e-9, 100, t, n));
  // Oblique through the rim region: enters the side where z is within [0, 2].
  const Vec3 d = normalized({1, 0, 1});
  ASSERT_TRUE(intersect(c, {{-1.5, 0, 0}, d}, 1e-9, 100, t, n));
  EXPECT_NEAR(t, std::sqrt(2.0), 1e-9);  // reaches x = -0.5 at z = 1
  // A tilted cylinder (a bar from (0,0,0) to (2,2,0)), ray along z onto its axis.
  const Primitive bar = makeCylinder({0, 0, 0}, {2, 2, 0}, 0.1);
  ASSERT_TRUE(intersect(bar, ray({1, 1, 3}, {0, 0, -1}), 1e-9, 100, t, n));
  EXPECT_NEAR(t, 2.9, kTol);
}

TEST(Intersect, SlopedGroundPlane) {
  GroundPlane g;
  g.z0 = 0.5;
  g.slopeX = 0.1;
  double t;
  Vec3 n;
  ASSERT_TRUE(intersect(g, ray({2, 0, 3}, {0, 0, -1}), 1e-9, 100, t, n));
  EXPECT_NEAR(t, 3 - 0.7, kTol);
  expectVec(n, normalized({-0.1, 0, 1}));
  // Horizontal ray uphill: z = 1 reached where 0.5 + 0.1 x = 1 -> x = 5.
  ASSERT_TRUE(intersect(g, ray({0, 0, 1}, {1, 0, 0}), 1e-9, 100, t, n));
  EXPECT_NEAR(t, 5.0, kTol);
  EXPECT_FALSE(intersect(g, ray({0, 0, 1}, {-1, 0, 0}), 1e-9, 100, t, n));  // downhill
  EXPECT_FALSE(intersect(g, ray({0, 0, 0}, {0, 0, -1}), 1e-9, 100, t, n));  // from below
}

TEST(Geometry, BoundsAndSignedDistance) {
  const Primitive c = makeCylinder({1, 1, 0}, {1, 1, 3}, 0.5);
  const Aabb b = bounds(c);
  expectVec(b.min, {0.5, 0.5, 0});
  expectVec(b.max, {1.5, 1.5, 3});
  EXPECT_NEAR(signedDistance(c, {1, 1, 1}), -0.5, kTol);
  EXPECT_NEAR(signedDistance(c, {3, 1, 1}), 1.5, kTol);
  EXPECT_NEAR(signedDistance(c, {1, 1, 4}), 1.0, kTol);
  EXPECT_NEAR(signedDistance(c, {2.5, 1, 4}), std::sqrt(2.0), kTol);  // off the rim
  const Primitive box = makeBox({0, 0, 0}, {2, 2, 2}, Mat3::fromYawPitchRoll(deg2rad(45), 0, 0));
  EXPECT_NEAR(signedDistance(box, {3, 0, 0}), 3 - std::sqrt(2.0), kTol);  // corner along x
  EXPECT_NEAR(signedDistance(box, {0, 0, 0}), -1.0, kTol);
  const Primitive s = makeSphere({0, 0, 0}, 1);
  EXPECT_NEAR(signedDistance(s, {0, 3, 0}), 2.0, kTol);
}

TEST(Geometry, OverlapsMatchDenseSampling) {
  // For random solids and boxes, overlaps() must agree with a dense point sampling of the box
  // (exact for spheres and boxes; cylinders may differ only when the surface grazes the box).
  Rng rng(7);
  int checked = 0, disagreements = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Primitive p;
    const int kind = trial % 3;
    const Vec3 c{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    if (kind == 0) p = makeSphere(c, rng.uniform(0.1, 0.8));
    if (kind == 1)
      p = makeBox(
          c, {rng.uniform(0.1, 1), rng.uniform(0.1, 1), rng.uniform(0.1, 1)},
          Mat3::fromYawPitchRoll(rng.uniform(0, 3), rng.uniform(-1, 1), rng.uniform(-1, 1)));
    if (kind == 2)
      p = makeCylinder(c, c + Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)},
                       rng.uniform(0.05, 0.4));
    Aabb box;
    box.min = {rng.uniform(-1.5, 1), rng.uniform(-1.5, 1), rng.uniform(-1.5, 1)};
    box.max = box.min + Vec3{0.3, 0.3, 0.3};
    bool sampled = false;
    double minD = 1e9;
    constexpr int n = 12;
    for (int i = 0; i <= n && !sampled; ++i)
      for (int j = 0; j <= n && !sampled; ++j)
        for (int k = 0; k <= n && !sampled; ++k) {
          const Vec3 q = box.min + Vec3{0.3 * i / n, 0.3 * j / n, 0.3 * k / n};
          const double d = signedDistance(p, q);
          minD = std::min(minD, d);
          sampled = d <= 0;
        }
    const bool exact = overlaps(p, box);
    ++checked;
    if (sampled && !exact) ADD_FAILURE() << "kind " << kind << ": sampled inside but no overlap";
    // The sampling misses thin slivers: only a clear separation (> sampling step) is a failure.
    if (exact && !sampled && minD > 0.03 * (kind == 2 ? 2 : 1)) ++disagreements;
  }
  EXPECT_EQ(checked, 300);
  EXPECT_EQ(disagreements, 0);
}

TEST(Bvh, MatchesBruteForceOnARandomScene) {
  World w;
  w.ground = GroundPlane{};
  w.beginObject("test", "", kWall, 0);
  Rng rng(3);
  for (int i = 0; i < 3000; ++i) {
    const Vec3 c{rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(0, 6)};
    switch (i % 3) {
      case 0:
        w.addPrimitive(makeSphere(c, rng.uniform(0.02, 0.5)), kVegetation, 0);
        break;
      case 1:
        w.addPrimitive(
            makeBox(c, {rng.uniform(0.05, 3), rng.uniform(0.05, 3), rng.uniform(0.05, 3)},
                    Mat3::fromYawPitchRoll(rng.uniform(0, 6), rng.uniform(-1, 1), 0)),
            kWall, 0);
        break;
      default:
        w.addPrimitive(
            makeCylinder(c, c + Vec3{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)},
                         rng.uniform(0.01, 0.3)),
            kBike, 0);
    }
  }
  w.materials.push_back(Material{});
  const Scene scene(w);
  const BvhStats st = scene.bvh().stats();
  EXPECT_LE(st.maxLeafSize, 7u);
  EXPECT_LT(st.maxDepth, 64u);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 o{rng.uniform(-25, 25), rng.uniform(-25, 25), rng.uniform(0.1, 8)};
    const Vec3 d = normalized({rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
    Hit a, b;
    const bool ha = scene.cast({o, d}, 60, a);
    const bool hb = scene.castBruteForce({o, d}, 60, b);
    ASSERT_EQ(ha, hb) << "ray " << i;
    if (!ha) continue;
    ++hits;
    ASSERT_NEAR(a.range, b.range, 1e-9) << "ray " << i;
    ASSERT_EQ(a.cls, b.cls);
    // A hint never changes the answer.
    Hit c;
    ASSERT_TRUE(
        scene.cast({o, d}, 60, c, 1e-6, static_cast<std::int32_t>(i % scene.primitives().size())));
    ASSERT_NEAR(c.range, a.range, 1e-9);
  }
  EXPECT_GT(hits, 10000);
  // Packets of rays from one origin give the same hits as single rays, coherent or not, with
  // any subset active.
  for (int k = 0; k < 3000; ++k) {
    const Vec3 o{rng.uniform(-25, 25), rng.uniform(-25, 25), rng.uniform(0.1, 8)};
    const Vec3 base = normalized({rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
    const double spread = k % 2 ? 0.02 : 1.0;
    Vec3 dirs[Scene::kPacket];
    for (auto& d : dirs)
      d = normalized(base +
                     Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)} * spread);
    const int active = k % 5 == 0 ? 0x5A : (1 << Scene::kPacket) - 1;
    Hit packet[Scene::kPacket];
    scene.castPacket(o, dirs, active, 60, packet);
    for (int r = 0; r < Scene::kPacket; ++r) {
      if (!((active >> r) & 1)) continue;
      Hit single;
      const bool h = scene.cast({o, dirs[r]}, 60, single);
      ASSERT_EQ(h, packet[r].hit()) << "packet " << k << " ray " << r;
      if (h) {
        ASSERT_NEAR(packet[r].range, single.range, 1e-12);
        ASSERT_EQ(packet[r].primitive, single.primitive);
      }
    }
  }
}

TEST(Bvh, GrazingAndAxisParallelRaysDoNotMiss) {
  // Rays exactly along box faces and axis-parallel rays (zero direction components).
  World w;
  w.beginObject("box", "", kWall, 0);
  w.addPrimitive(makeBox({0, 0, 1}, {2, 2, 2}), kWall, 0);
  w.addPrimitive(makeBox({10, 0, 1}, {2, 2, 2}), kWall, 0);
  w.materials.push_back(Material{});
  const Scene scene(w);
  Hit h;
  ASSERT_TRUE(scene.cast({{-5, 0, 1}, {1, 0, 0}}, 100, h));
  EXPECT_NEAR(h.range, 4.0, 1e-12);
  ASSERT_TRUE(scene.cast({{5, 0.999999, 1.999999}, {1, 0, 0}}, 100, h));
  EXPECT_NEAR(h.range, 4.0, 1e-9);
  ASSERT_TRUE(scene.cast({{0, 0, 10}, {0, 0, -1}}, 100, h));
  EXPECT_NEAR(h.range, 8.0, 1e-12);
}

TEST(Occupancy, BoxVolumeMatchesAnalytic) {
  // An axis-aligned 1.0 x 0.6 x 0.4 box from (0.05, 0.05, 0.05) on a 0.05 grid: exactly
  // 20 x 12 x 8 voxels; an unaligned one adds at most the boundary layer.
  World w;
  w.beginObject("box", "", kFurniture, 0);
  w.addPrimitive(makeBox({0.55, 0.35, 0.25}, {1.0, 0.6, 0.4}), kFurniture, 0);
  Aabb region;
  region.min = {0, 0, 0};
  region.max = {2, 2, 1};
  // Voxel boundaries coincide with the faces: closed boxes touch the neighbours' faces too, so
  // shrink the solid by a hair to count the interior voxels exactly.
  World inner = w;
  inner.primitives[0].half = inner.primitives[0].half - Vec3{1e-9, 1e-9, 1e-9};
  const VoxelGrid g = trueOccupancy3D(inner, region, 0.05);
  EXPECT_EQ(g.occupiedCount(), 20u * 12u * 8u);
  int ix, iy, iz;
  ASSERT_TRUE(g.voxelOf({0.5, 0.3, 0.2}, ix, iy, iz));
  EXPECT_EQ(g.at(ix, iy, iz), kFurniture);
  ASSERT_TRUE(g.voxelOf({1.2, 0.3, 0.2}, ix, iy, iz));
  EXPECT_EQ(g.at(ix, iy, iz), kNone);

  // Rotated by 30 deg about z: the count lies between the voxels fully inside and those
  // touching it; it approaches volume / voxel^3 plus the surface layer.
  World rot;
  rot.beginObject("box", "", kFurniture, 0);
  rot.addPrimitive(makeBox({1, 1, 0.5}, {1.0, 0.6, 0.4}, Mat3::fromYawPitchRoll(deg2rad(30), 0, 0)),
                   kFurniture, 0);
  const double v = 0.05;
  const VoxelGrid gr = trueOccupancy3D(rot, region, v);
  const double volume = 1.0 * 0.6 * 0.4 / (v * v * v);
  const double surface = 2 * (1.0 * 0.6 + 0.6 * 0.4 + 1.0 * 0.4) / (v * v);
  EXPECT_GT(static_cast<double>(gr.occupiedCount()), volume);
  EXPECT_LT(static_cast<double>(gr.occupiedCount()), volume + 1.8 * surface);
  // Every occupied voxel really touches the box, every voxel whose centre is inside is occupied.
  for (int z = 0; z < gr.nz; ++z)
    for (int y = 0; y < gr.ny; ++y)
      for (int x = 0; x < gr.nx; ++x) {
        const Aabb b = gr.voxelBox(x, y, z);
        const double d = signedDistance(rot.primitives[0], b.center());
        if (d < 0) {
          ASSERT_EQ(gr.at(x, y, z), kFurniture);
        }
        if (d > 0.5 * std::sqrt(3.0) * v + 1e-9) {
          ASSERT_EQ(gr.at(x, y, z), kNone);
        }
      }
}

TEST(Occupancy, TwoDimensionalBandAndGround) {
  World w;
  w.ground = GroundPlane{};
  w.beginObject("shelf", "", kShelf, 0);
  w.addPrimitive(makeBox({1, 1, 0.5}, {0.5, 0.5, 1.0}), kShelf, 0);  // 0 .. 1 m high
  w.beginObject("beam", "", kOverhang, 0);
  w.addPrimitive(makeBox({3, 1, 2.0}, {0.5, 0.5, 0.2}), kOverhang, 0);  // 1.9 .. 2.1 m
  const CellGrid2D low = trueOccupancy2D(w, 0, 0, 4, 2, 0.1, 0.05, 1.2, true);
  const CellGrid2D high = trueOccupancy2D(w, 0, 0, 4, 2, 0.1, 1.5, 2.5, true);
  // Interior cells only (the boundary cells touch the closed faces).
  EXPECT_EQ(low.at(10, 10), kShelf);
  EXPECT_EQ(low.at(30, 10), kNone);
  EXPECT_EQ(high.at(10, 10), kNone);
  EXPECT_EQ(high.at(30, 10), kOverhang);
  EXPECT_EQ(low.occupiedCount(), 36u);  // 0.5 m / 0.1 m = 5 cells + touching faces -> 6 x 6
  // A band reaching below the ground marks the ground everywhere else.
  const CellGrid2D floor = trueOccupancy2D(w, 0, 0, 4, 2, 0.1, -0.1, 0.1, true);
  EXPECT_EQ(floor.at(0, 0), kGround);
  EXPECT_EQ(floor.at(10, 10), kShelf);
  const auto map = toOccupancyGridMap(low);
  EXPECT_GT(map.getCell(map.x2idx(1.0), map.y2idx(1.0)), -1.0f);
  EXPECT_LT(map.getCell(map.x2idx(1.0), map.y2idx(1.0)), 0.5f);  // occupied: free prob 0
  EXPECT_GT(map.getCell(map.x2idx(3.0), map.y2idx(1.0)), 0.5f);
}

TEST(Builders, ScatterClusterIsSeededAndInsideItsEllipsoid) {
  World a, b, c;
  for (World* w : {&a, &b, &c}) w->beginObject("canopy", "", kVegetation, 0);
  ScatterParams p;
  p.center = {1, 2, 3};
  p.radii = {2, 1, 0.5};
  p.count = 500;
  p.seed = 42;
  addScatterCluster(a, p);
  addScatterCluster(b, p);
  p.seed = 43;
  addScatterCluster(c, p);
  ASSERT_EQ(a.primitives.size(), 500u);
  bool differ = false;
  for (std::size_t i = 0; i < 500; ++i) {
    const Vec3 q = a.primitives[i].center - p.center;
    EXPECT_LE(q.x * q.x / 4 + q.y * q.y + q.z * q.z / 0.25, 1.0 + 1e-12);
    EXPECT_EQ(a.primitives[i].center.x, b.primitives[i].center.x);
    differ |= a.primitives[i].center.x != c.primitives[i].center.x;
    EXPECT_GE(a.primitives[i].radius, p.leafRadiusMin);
    EXPECT_LE(a.primitives[i].radius, p.leafRadiusMax);
  }
  EXPECT_TRUE(differ);
}
