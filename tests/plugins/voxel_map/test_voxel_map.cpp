// Unit tests of the voxel_map core and plugin glue: eqs. 1-2 with hand-computed numbers, the
// voxel attributes of Fig. 3 on single rays, the ray traversal against OctoMap's own
// computeRayKeys, the two backends against each other, the observation readers (including
// bad input) and the plugin through the harness.
#include "voxel_map/bayes.h"
#include "voxel_map/labeling.h"
#include "voxel_map/map_io.h"
#include "voxel_map/observations.h"
#include "voxel_map/plugin.h"
#include "voxel_map/voxel_mapper.h"

#include <strata/camera_models.h>
#include <strata/errors.h>
#include <strata/frame.h>
#include <strata/testing.h>

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/opengl/COpenGLScene.h>
#include <mrpt/opengl/CPointCloudColoured.h>
#include <mrpt/serialization/CArchive.h>
#include <octomap/OcTree.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <tuple>

using namespace strata::voxel_map;
using mrpt::poses::CPose3D;

namespace {

using Values = std::map<std::string, std::string>;

std::tuple<int, int, int> tup(const VoxelKey& k) { return {k.x, k.y, k.z}; }

std::map<std::tuple<int, int, int>, Label> labelsOf(const ObservationLabels& l) {
  std::map<std::tuple<int, int, int>, Label> out;
  l.forEach([&](const VoxelKey& k, Label v) { out[tup(k)] = v; });
  return out;
}

MeasuredRay ray(Vec3f o, Vec3f e, float sigma = 0, bool hit = true) {
  return MeasuredRay{o, e, sigma, 0, hit};
}

}  // namespace

// ---- eqs. 1-2 --------------------------------------------------------------------------

TEST(Bayes, Eq1AndEq2WithHandComputedNumbers) {
  const SensorModel m{0.6, 0.2};
  // eq. 1 from P(E) = 0.5: 0.6*0.5 / (0.5*0.6 + 0.5*0.2) = 0.3 / 0.4
  EXPECT_NEAR(posteriorOccupied(0.5, m), 0.75, 1e-12);
  // twice: 0.6*0.75 / (0.75*0.6 + 0.25*0.2) = 0.45 / 0.5
  EXPECT_NEAR(posteriorOccupied(0.75, m), 0.9, 1e-12);
  // eq. 2 from 0.5: 0.4*0.5 / (0.5*0.4 + 0.5*0.8) = 0.2 / 0.6
  EXPECT_NEAR(posteriorFree(0.5, m), 1.0 / 3.0, 1e-12);
  // eq. 1 from a prior of 0.3: 0.18 / (0.18 + 0.7*0.2 = 0.14) = 0.5625
  EXPECT_NEAR(posteriorOccupied(0.3, m), 0.5625, 1e-12);
  // the log-odds increments reproduce both equations
  for (double p : {0.05, 0.3, 0.5, 0.8, 0.97}) {
    const double l = std::log(p / (1 - p));
    EXPECT_NEAR(probability(static_cast<float>(l + m.occupiedLogOdds())), posteriorOccupied(p, m),
                1e-6);
    EXPECT_NEAR(probability(static_cast<float>(l + m.freeLogOdds())), posteriorFree(p, m), 1e-6);
  }
  // OctoMap's prob_hit / prob_miss with the same increments
  EXPECT_NEAR(logOdds(m.octomapProbHit()), m.occupiedLogOdds(), 1e-6);
  EXPECT_NEAR(logOdds(m.octomapProbMiss()), m.freeLogOdds(), 1e-6);
  EXPECT_THROW((SensorModel{0.2, 0.6}.validate("x")), std::invalid_argument);
}

TEST(Bayes, MapAppliesTheEquationsOncePerObservationInBothBackends) {
  for (Backend b : {Backend::Own, Backend::Octomap}) {
    MapperOptions o;
    o.backend = b;
    o.labeling.occupiedSigmas = 0;  // point model: the end voxel only
    VoxelMapper map(o);
    // three rays ending in voxel (20, 0, 0) (x in [1.00, 1.05)): one update per observation
    const std::vector<MeasuredRay> rays = {ray({0.01f, 0.02f, 0.02f}, {1.02f, 0.02f, 0.02f}),
                                           ray({0.01f, 0.02f, 0.02f}, {1.03f, 0.02f, 0.03f}),
                                           ray({0.01f, 0.02f, 0.02f}, {1.04f, 0.01f, 0.02f})};
    map.insertRays(rays, o.stereo);
    EXPECT_NEAR(map.probability({20, 0, 0}), 0.75, 1e-6) << map.store().name();
    EXPECT_NEAR(map.probability({10, 0, 0}), 1.0 / 3.0, 1e-6);
    EXPECT_EQ(map.classify({20, 0, 0}), VoxelClass::Undecided);
    map.insertRays(rays, o.stereo);
    EXPECT_NEAR(map.probability({20, 0, 0}), 0.9, 1e-6);  // > 0.8: an obstacle voxel
    EXPECT_EQ(map.classify({20, 0, 0}), VoxelClass::Obstacle);
    EXPECT_EQ(map.classify({10, 0, 0}), VoxelClass::Free);
    EXPECT_EQ(map.classify({21, 0, 0}), VoxelClass::Unknown);  // behind the point
    EXPECT_EQ(map.classify({0, 3, 0}), VoxelClass::Unknown);
    // the LRF's own model: one hit from the prior gives 0.9 / (0.9 + 0.05)
    map.insertRays({ray({0.01f, 1.02f, 0.02f}, {1.02f, 1.02f, 0.02f})}, o.lrf);
    EXPECT_NEAR(map.probability({20, 20, 0}), 0.9 / 0.95, 1e-6);
    const auto obstacles = map.obstacles();
    ASSERT_EQ(obstacles.size(), 2u);
    EXPECT_EQ(tup(obstacles[0]), std::make_tuple(20, 0, 0));
  }
}

TEST(Bayes, ClampingKeepsProbabilitiesInsideTheBounds) {
  MapperOptions o;
  o.labeling.occupiedSigmas = 0;
  o.clampMax = 0.95;
  VoxelMapper map(o);
  for (int i = 0; i < 20; ++i)
    map.insertRays({ray({0.01f, 0.02f, 0.02f}, {1.02f, 0.02f, 0.02f})}, o.lrf);
  EXPECT_NEAR(map.probability({20, 0, 0}), 0.95, 1e-5);
  // a free pass from the ceiling: eq. 2 from 0.95
  map.insertRays({ray({0.01f, 0.02f, 0.02f}, {2.02f, 0.02f, 0.02f})}, o.lrf);
  EXPECT_NEAR(map.probability({20, 0, 0}), posteriorFree(0.95, o.lrf), 1e-5);
}

// ---- Fig. 3: free / occupied / unknown along one ray -------------------------------------

TEST(Labeling, FreeBeforeOccupiedVolumeUnknownBehind) {
  ObservationLabels l;
  LabelingOptions opt;  // 5 cm voxels
  opt.occupiedSigmas = 1;
  // along +x from x = 0.025 to a point at x = 2.025 with sigma 0.1: occupied 1.925 .. 2.125
  l.label({ray({0.025f, 0.025f, 0.025f}, {2.025f, 0.025f, 0.025f}, 0.1f)}, opt);
  const auto m = labelsOf(l);
  for (int x = 0; x <= 37; ++x) EXPECT_EQ(m.at({x, 0, 0}), kFree) << x;
  for (int x = 38; x <= 42; ++x) EXPECT_EQ(m.at({x, 0, 0}), kOccupied) << x;
  EXPECT_EQ(m.count({43, 0, 0}), 0u);  // behind the volume: unknown
  EXPECT_EQ(m.size(), 43u);
  EXPECT_EQ(l.counts().occupiedVoxels, 5u);
  EXPECT_EQ(l.counts().freeVoxels, 38u);
}

TEST(Labeling, NoReturnIsFreeOnlyAndTheOccupiedFractionDecidesSharedVoxels) {
  ObservationLabels l;
  LabelingOptions opt;
  opt.occupiedSigmas = 0;
  opt.occupiedFraction = 0;  // any occupied ray wins (OctoMap's rule)
  // a no-return ray crossing the voxel another ray ends in: that voxel stays occupied
  l.label({ray({0.025f, 0.025f, 0.025f}, {1.025f, 0.025f, 0.025f}, 0, false),
           ray({0.025f, 1.025f, 0.025f}, {0.525f, 0.025f, 0.025f})},
          opt);
  const auto m = labelsOf(l);
  EXPECT_EQ(m.at({10, 0, 0}), kOccupied);
  EXPECT_EQ(m.at({19, 0, 0}), kFree);
  EXPECT_EQ(m.count({20, 0, 0}), 0u);  // no-return end voxel: not labelled
  // one of two rays says occupied: below a fraction of 0.6 the voxel is free
  opt.occupiedFraction = 0.6;
  l.label({ray({0.025f, 0.025f, 0.025f}, {1.025f, 0.025f, 0.025f}, 0, false),
           ray({0.025f, 1.025f, 0.025f}, {0.525f, 0.025f, 0.025f})},
          opt);
  EXPECT_EQ(labelsOf(l).at({10, 0, 0}), kFree);
  opt.occupiedFraction = 0.5;
  l.label({ray({0.025f, 0.025f, 0.025f}, {1.025f, 0.025f, 0.025f}, 0, false),
           ray({0.025f, 1.025f, 0.025f}, {0.525f, 0.025f, 0.025f})},
          opt);
  EXPECT_EQ(labelsOf(l).at({10, 0, 0}), kOccupied);
}

TEST(Labeling, LateralUncertaintyWidensTheOccupiedVolume) {
  ObservationLabels l;
  LabelingOptions opt;
  opt.occupiedSigmas = 1;
  MeasuredRay r = ray({0.025f, 0.025f, 0.025f}, {2.025f, 0.025f, 0.025f}, 0.01f);
  r.sigmaDirection = 0.025f;  // 5 cm lateral at 2 m (> half a voxel)
  l.label({r}, opt);
  const auto m = labelsOf(l);
  EXPECT_EQ(m.at({40, 1, 0}), kOccupied);
  EXPECT_EQ(m.at({40, -1, 0}), kOccupied);
  EXPECT_EQ(m.at({40, 0, 1}), kOccupied);
  EXPECT_EQ(m.count({40, 2, 0}), 0u);
}

TEST(Labeling, RayKeysAreOctomapsComputeRayKeys) {
  // random rays: free voxels = OcTree::computeRayKeys, occupied = the end point's key
  octomap::OcTree tree(0.05);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  LabelingOptions opt;
  opt.occupiedSigmas = 0;
  ObservationLabels l;
  std::size_t compared = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec3f o{u(rng) * 0.1f, u(rng) * 0.1f, 1.3f + u(rng) * 0.1f}, e{u(rng), u(rng), u(rng)};
    l.label({ray(o, e)}, opt);
    std::set<std::tuple<int, int, int>> ours, theirs;
    l.forEach([&](const VoxelKey& k, Label v) {
      if (v == kFree) ours.insert(tup(k));
    });
    octomap::KeyRay keys;
    ASSERT_TRUE(tree.computeRayKeys(octomap::point3d(o.x, o.y, o.z),
                                    octomap::point3d(e.x, e.y, e.z), keys));
    const auto end = tree.coordToKey(octomap::point3d(e.x, e.y, e.z));
    for (const auto& k : keys)
      if (k != end) theirs.insert({int(k[0]) - 32768, int(k[1]) - 32768, int(k[2]) - 32768});
    ASSERT_EQ(ours, theirs) << "ray " << i;
    compared += ours.size();
  }
  EXPECT_GT(compared, 10000u);
}

TEST(Labeling, BackWalksStopOnVoxelsEarlierRaysMadeFree) {
  // Rays from the centre of voxel (0, 0, 0) in ray order: A along x to voxel (40, 0, 0); B to
  // (40, 1, 0), crossing to y = 1 inside voxel x = 20; C to (40, 2, 0), crossing to y = 1 at
  // x = 10 and to y = 2 at x = 30; D to C's end voxel again; E straight down to (0, 0, -40).
  // With back_walk_stop 3, B walks back to (20, 1, 0) and stops on A's voxels, C stops on B's
  // at (30..28, 1, 0) and so misses (10..19, 1, 0), D (which would cross to y = 2 at x = 29)
  // is not walked, E is walked whole.
  LabelingOptions opt;
  opt.occupiedSigmas = 0;
  opt.occupiedFraction = 0;
  const Vec3f o{0.025f, 0.025f, 0.025f};
  const std::vector<MeasuredRay> rays = {{o, {2.025f, 0.025f, 0.025f}, 0, 0, true},
                                         {o, {2.025f, 0.075f, 0.025f}, 0, 0, true},
                                         {o, {2.025f, 0.125f, 0.025f}, 0, 0, true},
                                         {o, {2.03f, 0.13f, 0.03f}, 0, 0, true},
                                         {o, {0.025f, 0.025f, -1.975f}, 0, 0, true}};
  using Key = std::tuple<int, int, int>;
  std::map<Key, int> expected;
  for (int x = 0; x < 40; ++x) expected[{x, 0, 0}] = kFree;
  for (int x = 20; x < 40; ++x) expected[{x, 1, 0}] = kFree;
  for (int x = 30; x < 40; ++x) expected[{x, 2, 0}] = kFree;
  for (int z = -39; z < 0; ++z) expected[{0, 0, z}] = kFree;
  for (const Key& k : {Key{40, 0, 0}, Key{40, 1, 0}, Key{40, 2, 0}, Key{0, 0, -40}})
    expected[k] = kOccupied;
  auto labels = [&](ObservationLabels& l) {
    l.label(rays, opt);
    std::map<Key, int> got;
    l.forEach([&](const VoxelKey& k, Label v) { got[{k.x, k.y, k.z}] = v; });
    return got;
  };
  for (const bool reference : {false, true}) {
    ObservationLabels l;
    l.setReference(reference);
    opt.backWalkStop = 3;
    EXPECT_EQ(labels(l), expected) << (reference ? "reference" : "vector");
    EXPECT_EQ(l.counts().backWalks, 4u);
    // the exact walks also label C's part at y = 1 that B did not cross, and D's (29, 2, 0)
    opt.backWalkStop = 0;
    std::map<Key, int> exact = expected;
    for (int x = 10; x < 20; ++x) exact[{x, 1, 0}] = kFree;
    exact[{29, 2, 0}] = kFree;
    EXPECT_EQ(labels(l), exact);
    EXPECT_EQ(l.counts().backWalks, 0u);
  }
  // the paper model's occupied_fraction rule needs every ray's free count
  opt.backWalkStop = 3;
  opt.occupiedFraction = 0.6;
  ObservationLabels l;
  EXPECT_THROW(l.label(rays, opt), std::invalid_argument);
}

TEST(Labeling, VectorWalksGiveTheReferenceLabelsBitForBit) {
  // observations of many rays from one origin, as the stereo gives them: random ends, ends on
  // voxel faces and axis-parallel rays (ties in the DDA), no-return rays, range and direction
  // sigmas; the AVX2 walks against the scalar reference walk, every label and count
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f), s(0.0f, 0.12f), a(0.0f, 0.01f);
  std::uniform_int_distribution<int> grid(-60, 60), kind(0, 9);
  ObservationLabels fast, avx2, reference;  // AVX-512 where the CPU has it, AVX2, scalar
  avx2.allowAvx512(false);
  reference.setReference(true);
  EXPECT_FALSE(reference.vectorized());
  std::printf("vectorized walks on this CPU: %s\n", fast.vectorized() ? "yes" : "no");
  std::size_t labelled = 0, compared = 0;
  const double sigmas[3] = {0, 0.5, 1}, fractions[3] = {0, 0.6, 1};
  for (int obs = 0; obs < 9; ++obs) {
    LabelingOptions opt;
    opt.occupiedSigmas = sigmas[obs % 3];
    opt.occupiedFraction = fractions[obs / 3];
    const Vec3f o{0.05f * grid(rng) / 10 + u(rng) * 0.01f, u(rng) * 0.1f, 1.3f};
    std::vector<MeasuredRay> rays;
    for (int i = 0; i < 6000; ++i) {
      Vec3f e{u(rng), u(rng), u(rng) * 0.5f + 1.2f};
      const int k = kind(rng);
      if (k == 0) e = {0.05f * grid(rng), 0.05f * grid(rng), 0.05f * (grid(rng) / 3 + 26)};
      if (k == 1) e = {o.x, o.y, e.z};          // vertical
      if (k == 2) e = {e.x, o.y, o.z};          // along x
      if (k == 3) e = {o.x + 1e-4f, e.y, o.z};  // nearly along y
      MeasuredRay r{o, e, s(rng), a(rng), kind(rng) != 0};
      rays.push_back(r);
    }
    fast.label(rays, opt);
    avx2.label(rays, opt);
    reference.label(rays, opt);
    std::vector<std::tuple<int, int, int, int>> lf, l2, lr;
    fast.forEach([&](const VoxelKey& k, Label v) { lf.emplace_back(k.x, k.y, k.z, int(v)); });
    avx2.forEach([&](const VoxelKey& k, Label v) { l2.emplace_back(k.x, k.y, k.z, int(v)); });
    reference.forEach([&](const VoxelKey& k, Label v) { lr.emplace_back(k.x, k.y, k.z, int(v)); });
    ASSERT_EQ(lf, lr) << "observation " << obs;
    ASSERT_EQ(l2, lr) << "observation " << obs;
    EXPECT_EQ(fast.counts().freeVoxels, reference.counts().freeVoxels);
    EXPECT_EQ(fast.counts().occupiedVoxels, reference.counts().occupiedVoxels);
    EXPECT_EQ(fast.counts().freeVoxels + fast.counts().occupiedVoxels, lf.size());
    // forEachBlock visits the same labels
    std::size_t viaBlocks = 0;
    fast.forEachBlock(
        [&](const VoxelKey& b, const std::uint8_t* l, std::size_t row, std::size_t slice) {
          EXPECT_EQ(b.x % 8, 0);
          for (int z = 0; z < 8; ++z)
            for (int y = 0; y < 8; ++y)
              for (int x = 0; x < 8; ++x) viaBlocks += l[x + y * row + z * slice] != 0;
        });
    EXPECT_EQ(viaBlocks, lf.size());
    labelled += lf.size();
    compared += rays.size();
  }
  EXPECT_GT(labelled, 500000u);
  EXPECT_EQ(compared, 54000u);
}

TEST(Backends, OwnAndOctomapHoldTheSameLogOdds) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-2.5f, 2.5f), s(0.0f, 0.1f);
  MapperOptions a, b;
  b.backend = Backend::Octomap;
  VoxelMapper own(a), oct(b);
  for (int obs = 0; obs < 10; ++obs) {
    std::vector<MeasuredRay> rays;
    const Vec3f o{u(rng) * 0.2f, u(rng) * 0.2f, 1.3f};
    for (int i = 0; i < 500; ++i)
      rays.push_back(ray(o, {u(rng), u(rng), u(rng) * 0.5f + 1}, s(rng)));
    own.insertRays(rays, a.stereo);
    oct.insertRays(rays, b.stereo);
  }
  std::size_t n = 0;
  own.store().forEachKnown([&](const VoxelKey& k, float l) {
    const auto other = oct.store().logOdds(k);
    ASSERT_TRUE(other.has_value());
    EXPECT_EQ(l, *other);
    ++n;
  });
  EXPECT_EQ(n, own.store().knownVoxels());
  EXPECT_EQ(n, oct.store().knownVoxels());
  std::size_t m = 0;
  oct.store().forEachKnown([&](const VoxelKey&, float) { ++m; });
  EXPECT_EQ(m, n);
  EXPECT_GT(n, 5000u);
  EXPECT_EQ(own.obstacles().size(), oct.obstacles().size());
}

// ---- observation readers ---------------------------------------------------------------

namespace {

/// A stereo observation in the omnistereo_points contract: 8 x 4 panorama, points in the
/// sensor frame at 2 m, sigma layers.
mrpt::obs::CObservation3DRangeScan stereoObs(bool layers = true) {
  mrpt::obs::CObservation3DRangeScan o;
  o.sensorLabel = "OMNI_POINTS";
  o.sensorPose = CPose3D(0, 0, 1.3, 0, 0, 0);
  strata::CylindricalPanorama cam;
  cam.width = 8;
  cam.height = 4;
  strata::encodePanorama(cam, o.cameraParams, strata::kCylindricalRangeImageName);
  o.rangeUnits = 0.001f;
  o.hasRangeImage = true;
  o.rangeImage.resize(4, 8);
  o.rangeImage.fill(0);
  if (layers) {
    o.rangeImageOtherLayers["sigma_range"].resize(4, 8);
    o.rangeImageOtherLayers["sigma_range"].fill(30);  // 3 cm
    o.rangeImageOtherLayers["sigma_direction_urad"].resize(4, 8);
    o.rangeImageOtherLayers["sigma_direction_urad"].fill(2000);
  }
  o.hasPoints3D = true;
  for (int u = 0; u < 8; ++u)
    for (int v = 0; v < 4; ++v) {
      if (u == 3 && v == 2) continue;  // no match: no point
      const auto d = cam.pixelToRay(u, v);
      o.points3D_x.push_back(static_cast<float>(2 * d.x));
      o.points3D_y.push_back(static_cast<float>(2 * d.y));
      o.points3D_z.push_back(static_cast<float>(2 * d.z));
      o.points3D_idxs_x.push_back(static_cast<uint16_t>(u));
      o.points3D_idxs_y.push_back(static_cast<uint16_t>(v));
      o.rangeImage(v, u) = 2000;
    }
  return o;
}

}  // namespace

TEST(Observations, StereoPointsWithSigmaLayers) {
  auto o = stereoObs();
  RayOptions opt;
  RayCounts c;
  const CPose3D robot(1, 2, 0, M_PI / 2, 0, 0);
  const auto rays = stereoRays(o, robot, opt, c);
  ASSERT_EQ(rays.size(), 31u);
  EXPECT_EQ(c.measured, 31u);
  for (const auto& r : rays) {
    EXPECT_NEAR(r.origin.x, 1, 1e-6);
    EXPECT_NEAR(r.origin.y, 2, 1e-6);
    EXPECT_NEAR(r.origin.z, 1.3, 1e-6);
    EXPECT_NEAR(std::hypot(r.end.x - 1, r.end.y - 2, r.end.z - 1.3), 2.0, 1e-5);
    EXPECT_NEAR(r.sigmaRange, 0.03, 1e-6);
    EXPECT_NEAR(r.sigmaDirection, 0.002, 1e-9);
    EXPECT_TRUE(r.hit);
  }
  // the same from the range image alone
  auto img = stereoObs();
  img.points3D_x.clear();
  img.points3D_y.clear();
  img.points3D_z.clear();
  img.points3D_idxs_x.clear();
  img.points3D_idxs_y.clear();
  RayCounts c2;
  const auto rays2 = stereoRays(img, robot, opt, c2);
  ASSERT_EQ(rays2.size(), 31u);
  EXPECT_EQ(c2.noReturn, 1u);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    // ordering differs (points by column, image by row); compare sets of end points roughly
    bool found = false;
    for (const auto& r : rays2)
      found |= std::hypot(r.end.x - rays[i].end.x, r.end.y - rays[i].end.y,
                          r.end.z - rays[i].end.z) < 2e-3;
    EXPECT_TRUE(found) << i;
  }
  // without layers: stdError
  auto plain = stereoObs(false);
  plain.stdError = 0.07f;
  RayCounts c3;
  EXPECT_NEAR(stereoRays(plain, robot, opt, c3).front().sigmaRange, 0.07, 1e-6);
}

TEST(Observations, StereoRangeLimitIsHorizontalFromTheRobot) {
  auto o = stereoObs();
  RayOptions opt;
  opt.maxRange = 1.5;  // the points are 2 m from the camera, ~1.73-2 m horizontally
  RayCounts c;
  EXPECT_TRUE(stereoRays(o, CPose3D(), opt, c).empty());
  EXPECT_EQ(c.beyondRange, 31u);
  opt.farPointsFree = true;
  RayCounts c2;
  const auto rays = stereoRays(o, CPose3D(), opt, c2);
  ASSERT_EQ(rays.size(), 31u);
  for (const auto& r : rays) {
    EXPECT_FALSE(r.hit);
    EXPECT_NEAR(std::hypot(r.end.x, r.end.y), 1.5, 1e-5);
  }
}

TEST(Observations, BadStereoContentIsAnErrorSayingWhat) {
  RayOptions opt;
  RayCounts c;
  auto nan = stereoObs();
  nan.points3D_y[5] = std::nanf("");
  try {
    stereoRays(nan, CPose3D(), opt, c);
    FAIL();
  } catch (const ObservationError& e) {
    EXPECT_NE(std::string(e.what()).find("point 5"), std::string::npos) << e.what();
  }
  auto sizes = stereoObs();
  sizes.points3D_z.pop_back();
  EXPECT_THROW(stereoRays(sizes, CPose3D(), opt, c), ObservationError);
  auto outside = stereoObs();
  outside.points3D_idxs_x[0] = 40;
  try {
    stereoRays(outside, CPose3D(), opt, c);
    FAIL();
  } catch (const ObservationError& e) {
    EXPECT_NE(std::string(e.what()).find("sigma_range"), std::string::npos) << e.what();
  }
  auto nothing = stereoObs();
  nothing.points3D_x.clear();
  nothing.cameraParams = mrpt::img::TCamera();
  EXPECT_THROW(stereoRays(nothing, CPose3D(), opt, c), ObservationError);
}

TEST(Observations, LrfBeamsHitsAndNoReturns) {
  mrpt::obs::CObservation2DRangeScan s;
  s.sensorLabel = "LRF";
  s.aperture = static_cast<float>(M_PI);
  s.rightToLeft = true;
  s.maxRange = 30;
  s.sensorPose = CPose3D(0.2, 0, 0.35, 0, 0, 0);
  s.resizeScanAndAssign(181, 2.0f, true);
  s.setScanRangeValidity(90, false);  // straight ahead: no echo
  s.setScanRange(0, 5.0f);            // beyond 3 m
  RayOptions opt;
  RayCounts c;
  const auto rays = lrfRays(s, CPose3D(), opt, c);
  EXPECT_EQ(c.measured, 180u);
  EXPECT_EQ(c.noReturn, 1u);
  EXPECT_EQ(c.beyondRange, 1u);
  ASSERT_EQ(rays.size(), 180u);  // 179 hits + the no-return ray
  std::size_t free = 0;
  for (const auto& r : rays) {
    EXPECT_NEAR(r.origin.z, 0.35, 1e-6);
    if (!r.hit) {
      ++free;
      EXPECT_NEAR(r.end.x, 3.0, 1e-5);  // cut at 3 m from the robot
    }
  }
  EXPECT_EQ(free, 1u);
  s.setScanRange(3, std::nanf(""));
  EXPECT_THROW(lrfRays(s, CPose3D(), opt, c), ObservationError);
}

// ---- the plugin ------------------------------------------------------------------------

namespace {
strata::Frame frameWith(std::size_t index, const CPose3D& pose) {
  strata::Frame f;
  f.index = index;
  f.sourceRecord = "test.rawlog#" + std::to_string(index);
  f.pose = pose;
  auto st = mrpt::obs::CObservation3DRangeScan::Create(stereoObs());
  f.observations.insert(st);
  auto lrf = mrpt::obs::CObservation2DRangeScan::Create();
  lrf->sensorLabel = "LRF";
  lrf->aperture = static_cast<float>(M_PI);
  lrf->sensorPose = CPose3D(0.2, 0, 0.35, 0, 0, 0);
  lrf->resizeScanAndAssign(181, 1.5f, true);
  f.observations.insert(lrf);
  return f;
}
}  // namespace

// The map keeps the poses frames were integrated at: a revised trajectory is counted and logged
// once, however often it is revised.
TEST(Plugin, TrajectoryRevisionsAreLoggedOnce) {
  strata::testing::Harness<VoxelMapPlugin> h;
  strata::Trajectory t;
  for (std::size_t i = 0; i < 4; ++i) {
    h.plugin().process(frameWith(i, CPose3D()), t);
    if (i > 0) t.bumpRevision();
  }
  EXPECT_EQ(h.plugin().report().numbers.at("trajectory_revisions_ignored"), 2);
  ASSERT_EQ(h.log().entries().size(), 1u);
  EXPECT_TRUE(h.logged(strata::LogLevel::Warn, "the trajectory was revised during the run"));
  std::filesystem::remove_all(h.outputDir());
}

TEST(Plugin, PublishesObstaclesAndWritesTheFiles) {
  for (const char* backend : {"own", "octomap"}) {
    strata::testing::Harness<VoxelMapPlugin> h(Values{{"backend", backend}});
    EXPECT_EQ(h.plugin().provides().at(0).name, "under_test.obstacles");
    strata::Trajectory t;
    for (std::size_t i = 0; i < 3; ++i) h.plugin().process(frameWith(i, CPose3D()), t);
    h.finish();
    const auto pts = h.products().get<mrpt::maps::CSimplePointsMap>("under_test.obstacles", "t");
    // three LRF hits of a half circle at 1.5 m (P = 0.9/0.95 -> above 0.8) and the stereo ring
    ASSERT_GT(pts->size(), 100u);
    std::size_t lrf = 0;
    for (std::size_t i = 0; i < pts->size(); ++i) {
      float x, y, z;
      pts->getPoint(i, x, y, z);
      if (z < 0.44f) {
        ++lrf;
        EXPECT_NEAR(std::hypot(x - 0.2, y), 1.5, 0.08);
        EXPECT_NEAR(z, 0.35, 0.026);  // a voxel at the 35 cm scan plane (0.35f may floor below)
      }
    }
    EXPECT_GT(lrf, 50u);
    const auto r = h.plugin().report();
    EXPECT_EQ(r.texts.at("backend"), backend);
    EXPECT_EQ(r.numbers.at("obstacle_voxels"), pts->size());
    EXPECT_EQ(r.numbers.at("stereo_observations"), 3);
    namespace fs = std::filesystem;
    const std::string bt = h.outputDir() + "/obstacle_map.bt";
    ASSERT_TRUE(fs::exists(bt));
    ASSERT_TRUE(fs::exists(h.outputDir() + "/obstacle_map.ot"));
    octomap::OcTree back(0.1);
    ASSERT_TRUE(back.readBinary(bt));
    EXPECT_DOUBLE_EQ(back.getResolution(), 0.05);
    std::size_t occupied = 0;
    for (auto it = back.begin_leafs(); it != back.end_leafs(); ++it)
      if (back.isNodeOccupied(*it))
        occupied += std::size_t(1) << (3 * (back.getTreeDepth() - it.getDepth()));
    EXPECT_EQ(occupied, pts->size());
    mrpt::opengl::COpenGLScene scene;
    mrpt::io::CFileGZInputStream in(h.outputDir() + "/obstacle_map.3Dscene");
    mrpt::serialization::archiveFrom(in) >> scene;
    auto cloud = scene.getByClass<mrpt::opengl::CPointCloudColoured>();
    ASSERT_TRUE(cloud);
    EXPECT_EQ(cloud->size(), pts->size());
    fs::remove_all(h.outputDir());
  }
}

// Debian's liboctomap prints its progress on stderr; map_io keeps it out of the run's log.
TEST(MapFiles, WritesWithoutOctomapsChatterAndAFailedWriteNamesThePath) {
  VoxelMapper map{MapperOptions{}};
  map.insertRays({ray({0, 0, 1}, {1.02f, 0, 1}, 0.01f), ray({0, 0, 1}, {0, 1.02f, 1}, 0.01f)},
                 map.options().stereo);
  const std::string dir = strata::testing::makeTempFolder("strata-vm-files");
  ::testing::internal::CaptureStderr();
  writeBt(map, dir + "/map.bt");
  writeOt(map, dir + "/map.ot");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  octomap::OcTree back(0.1);
  ASSERT_TRUE(back.readBinary(dir + "/map.bt"));
  EXPECT_EQ(back.size(), toOcTree(map)->size());
  const std::string missing = dir + "/no_such_folder/map.bt";
  try {
    writeBt(map, missing);
    ADD_FAILURE() << "no error for " << missing;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  ::testing::internal::CaptureStderr();  // stderr is back where it was
  std::fprintf(stderr, "still here");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "still here");
  std::filesystem::remove_all(dir);
}

TEST(Plugin, BadDataNamesTheRecordAndBadConfigTheKey) {
  strata::testing::Harness<VoxelMapPlugin> h;
  strata::Trajectory t;
  auto f = frameWith(4, CPose3D());
  for (auto& o : f.observations)
    if (auto s = std::dynamic_pointer_cast<mrpt::obs::CObservation3DRangeScan>(o))
      s->points3D_x[2] = std::nanf("");
  try {
    h.plugin().process(f, t);
    FAIL();
  } catch (const strata::DataError& e) {
    EXPECT_EQ(e.source(), "test.rawlog#4");
    EXPECT_EQ(e.record(), 4u);
    EXPECT_NE(std::string(e.what()).find("OMNI_POINTS"), std::string::npos) << e.what();
  }
  auto g = frameWith(5, CPose3D(std::nan(""), 0, 0, 0, 0, 0));
  EXPECT_THROW(h.plugin().process(g, t), strata::DataError);
  try {
    strata::testing::Harness<VoxelMapPlugin> bad(Values{{"stereo_p_o_e", "0.1"}});
    FAIL();
  } catch (const strata::ConfigError& e) {
    EXPECT_EQ(e.key(), "stereo_p_o_e");
  }
  try {  // back walks with the paper's occupied_fraction rule
    strata::testing::Harness<VoxelMapPlugin> bad(Values{{"back_walk_stop", "4"}});
    FAIL();
  } catch (const strata::ConfigError& e) {
    EXPECT_EQ(e.key(), "back_walk_stop");
    EXPECT_NE(std::string(e.what()).find("occupied_fraction"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW((strata::testing::Harness<VoxelMapPlugin>(
      Values{{"back_walk_stop", "4"}, {"occupied_fraction", "0"}})));
  EXPECT_THROW((strata::testing::Harness<VoxelMapPlugin>(Values{{"free_threshold", "0.9"}})),
               strata::ConfigError);
  EXPECT_THROW((strata::testing::Harness<VoxelMapPlugin>(Values{{"lrf_labels", "OMNI_POINTS"}})),
               strata::ConfigError);
  EXPECT_THROW((strata::testing::Harness<VoxelMapPlugin>(Values{{"backend", "voxblox"}})),
               strata::ConfigError);
}
