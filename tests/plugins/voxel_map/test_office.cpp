// The obstacle map of the simulated office against the world's true occupancy at 5 cm
// (sim_world occupancy.h): the 100 positions of the acquisition route (the paper's 100
// observations), each with a stereo range observation (true ranges plus stereo-like noise,
// false and missing matches; office_observations.h) and the LRF.
//
// Observed region: voxels crossed by a true ray (sensor to the true surface point of a matched
// pixel or an LRF beam with a return, within 3 m of the robot), from the ground truth alone.
// Precision: obstacle voxels in the observed region that are truly occupied / obstacle voxels in
// the observed region (voxels hidden behind surfaces cannot be judged; the figure over every
// obstacle voxel is printed too). Recall: of the true surface points seen (each the truly
// occupied voxels holding it: a point on a voxel face lies on two), the fraction found as
// obstacle voxels.
#include "office_observations.h"
#include "voxel_map/voxel_mapper.h"

#include "sim_world/occupancy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <map>
#include <set>
#include <tuple>
#include <vector>

using namespace strata::voxel_map;

namespace {

struct Scores {
  double precision = 0, recall = 0;
  double precisionAll = 0;  ///< over every obstacle voxel, hidden ones included
  std::size_t obstacles = 0, judged = 0, observedSurface = 0;
};

/// The truth grid in map keys: the key of its first voxel (the grid is aligned to the voxels).
struct TruthKeys {
  const strata::sim_world::VoxelGrid& grid;
  std::int32_t k0[3];
  TruthKeys(const strata::sim_world::VoxelGrid& g, double voxel)
      : grid(g),
        k0{static_cast<std::int32_t>(std::lround(g.origin.x / voxel)),
           static_cast<std::int32_t>(std::lround(g.origin.y / voxel)),
           static_cast<std::int32_t>(std::lround(g.origin.z / voxel))} {}
  bool occupied(const VoxelKey& k) const {
    const int x = k.x - k0[0], y = k.y - k0[1], z = k.z - k0[2];
    if (x < 0 || y < 0 || z < 0 || x >= grid.nx || y >= grid.ny || z >= grid.nz) return false;
    return grid.at(x, y, z) != strata::sim_world::kNone;
  }
};

/// Voxel keys as a flag per voxel of the truth grid.
struct KeySet {
  const strata::sim_world::VoxelGrid* grid = nullptr;
  std::int32_t k0[3] = {0, 0, 0};
  std::vector<std::uint8_t> flag;
  std::size_t n = 0;
  long index(int x, int y, int z) const {
    x -= k0[0], y -= k0[1], z -= k0[2];
    if (x < 0 || y < 0 || z < 0 || x >= grid->nx || y >= grid->ny || z >= grid->nz) return -1;
    return static_cast<long>(grid->index(x, y, z));
  }
  void insert(int x, int y, int z) {
    const long i = index(x, y, z);
    if (i >= 0 && !flag[i]) flag[i] = 1, ++n;
  }
  bool count(int x, int y, int z) const {
    const long i = index(x, y, z);
    return i >= 0 && flag[i];
  }
  std::size_t size() const { return n; }
};

/// Voxels on a true ray (sensor to the true surface point, that voxel included) within the
/// range limit: what the sensors could have seen, from the ground truth alone.
KeySet observedRegion(const testdata::OfficeData& d, double voxel, double maxRange,
                      const strata::sim_world::VoxelGrid& truth) {
  KeySet out;
  out.grid = &truth;
  const TruthKeys keys(truth, voxel);
  std::copy(std::begin(keys.k0), std::end(keys.k0), out.k0);
  out.flag.assign(truth.cls.size(), 0);
  ObservationLabels labels;
  LabelingOptions lo;
  lo.voxel = voxel;
  lo.occupiedSigmas = 0;
  const auto& cam = d.rig.camera;
  for (const auto& f : d.frames) {
    std::vector<MeasuredRay> rays;
    const auto up = f.robot + f.stereo->sensorPose;
    const Vec3f o{float(up.x()), float(up.y()), float(up.z())};
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * cam.width + u;
        if (!f.matched[i]) continue;
        const auto dir = cam.pixelToRay(u, v);
        const double t = f.trueRange[i];
        double x, y, z;
        up.composePoint(t * dir.x, t * dir.y, t * dir.z, x, y, z);
        if (std::hypot(x - f.robot.x(), y - f.robot.y()) > maxRange) continue;
        rays.push_back({o, {float(x), float(y), float(z)}, 0, 0, true});
      }
    const auto lrf = f.robot + f.lrf->sensorPose;
    const Vec3f ol{float(lrf.x()), float(lrf.y()), float(lrf.z())};
    for (std::size_t b = 0; b < f.lrfTrueRange.size(); ++b) {
      const double t = f.lrfTrueRange[b];
      if (!(t > 0)) continue;
      const double a = f.lrf->getScanAngle(b);
      double x, y, z;
      lrf.composePoint(t * std::cos(a), t * std::sin(a), 0, x, y, z);
      if (std::hypot(x - f.robot.x(), y - f.robot.y()) > maxRange) continue;
      rays.push_back({ol, {float(x), float(y), float(z)}, 0, 0, true});
    }
    labels.label(rays, lo);
    labels.forEach([&](const VoxelKey& k, Label) { out.insert(k.x, k.y, k.z); });
  }
  return out;
}

const testdata::OfficeData& office() {
  static const testdata::OfficeData d =
      testdata::makeOffice(STRATA_WORLDS_DIR "/office.world", 1, 100, testdata::StereoNoise{}, 11);
  return d;
}

Scores score(const VoxelMapper& map, const testdata::OfficeData& d,
             const strata::sim_world::VoxelGrid& truth, const KeySet& observed) {
  const double r = map.options().labeling.voxel;
  const TruthKeys keys(truth, r);
  Scores s;
  const auto obstacles = map.obstacles();
  std::size_t good = 0, judged = 0, goodAll = 0;
  for (const auto& k : obstacles) {
    const bool occ = keys.occupied(k);
    goodAll += occ;
    if (!observed.count(k.x, k.y, k.z)) continue;
    ++judged;
    good += occ;
  }
  s.obstacles = obstacles.size();
  s.judged = judged;
  s.precision = judged ? static_cast<double>(good) / judged : 0;
  s.precisionAll = obstacles.empty() ? 0 : static_cast<double>(goodAll) / obstacles.size();
  // A true surface point on a voxel face lies on both voxels (the office's floor, walls and
  // ceiling are on voxel boundaries): it is one surface element, found when any truly occupied
  // voxel holding it is an obstacle voxel.
  std::set<std::vector<std::tuple<int, int, int>>> surface;
  const double inv = 1.0 / r;
  auto addTrue = [&](double x, double y, double z, const mrpt::poses::CPose3D& robot) {
    if (std::hypot(x - robot.x(), y - robot.y()) > map.options().rays.maxRange) return;
    const double c[3] = {x, y, z};
    int lo[3], hi[3];
    for (int i = 0; i < 3; ++i) {
      lo[i] = keyOf(c[i] - 1e-6, inv);
      hi[i] = keyOf(c[i] + 1e-6, inv);
    }
    std::vector<std::tuple<int, int, int>> element;
    for (int a = lo[0]; a <= hi[0]; ++a)
      for (int b = lo[1]; b <= hi[1]; ++b)
        for (int e = lo[2]; e <= hi[2]; ++e)
          if (keys.occupied({a, b, e})) element.push_back({a, b, e});
    if (!element.empty()) surface.insert(element);
  };
  const auto& cam = d.rig.camera;
  for (const auto& f : d.frames) {
    const auto up = f.robot + f.stereo->sensorPose;
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * cam.width + u;
        if (!f.matched[i]) continue;
        const auto dir = cam.pixelToRay(u, v);
        const double t = f.trueRange[i];
        double x, y, z;
        up.composePoint(t * dir.x, t * dir.y, t * dir.z, x, y, z);
        addTrue(x, y, z, f.robot);
      }
    const auto lrf = f.robot + f.lrf->sensorPose;
    for (std::size_t b = 0; b < f.lrfTrueRange.size(); ++b) {
      const double t = f.lrfTrueRange[b];
      if (!(t > 0)) continue;
      const double a = f.lrf->getScanAngle(b);
      double x, y, z;
      lrf.composePoint(t * std::cos(a), t * std::sin(a), 0, x, y, z);
      addTrue(x, y, z, f.robot);
    }
  }
  std::size_t found = 0;
  for (const auto& element : surface) {
    bool any = false;
    for (const auto& [x, y, z] : element) any |= map.classify({x, y, z}) == VoxelClass::Obstacle;
    found += any;
  }
  s.observedSurface = surface.size();
  s.recall = surface.empty() ? 0 : static_cast<double>(found) / surface.size();
  return s;
}

/// The system test's exact score (tests/system/test_indoor_system.cpp): every voxel the map
/// knows is judged; recall over the truly occupied voxels it knows. A surface on a voxel face
/// makes both voxels beside it truly occupied, and a point falls in one of them.
struct StrictScores {
  double precision = 0, recall = 0;
};
StrictScores strictScore(const VoxelMapper& map, const strata::sim_world::VoxelGrid& truth) {
  const TruthKeys keys(truth, map.options().labeling.voxel);
  std::size_t obstacles = 0, good = 0, trueKnown = 0;
  map.store().forEachKnown([&](const VoxelKey& k, float l) {
    const bool occ = keys.occupied(k);
    const bool obstacle = map.classOf(l) == VoxelClass::Obstacle;
    obstacles += obstacle;
    good += obstacle && occ;
    trueKnown += occ;
  });
  StrictScores s;
  s.precision = obstacles ? static_cast<double>(good) / obstacles : 0;
  s.recall = trueKnown ? static_cast<double>(good) / trueKnown : 0;
  return s;
}

strata::sim_world::VoxelGrid truthAround(const testdata::OfficeData& d, double voxel,
                                         double reach) {
  strata::sim_world::Aabb region;
  for (const auto& f : d.frames) {
    region.grow(strata::sim_world::Vec3{f.robot.x() - reach, f.robot.y() - reach, -0.3});
    region.grow(strata::sim_world::Vec3{f.robot.x() + reach, f.robot.y() + reach, 3.0});
  }
  // align the truth grid with the map's voxels (multiples of the voxel size)
  region.min.x = std::floor(region.min.x / voxel) * voxel;
  region.min.y = std::floor(region.min.y / voxel) * voxel;
  region.min.z = std::floor(region.min.z / voxel) * voxel;
  return strata::sim_world::trueOccupancy3D(d.scene->world(), region, voxel);
}

VoxelMapper build(const MapperOptions& o, const testdata::OfficeData& d, double* seconds) {
  VoxelMapper map(o);
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& f : d.frames) {
    map.insertStereo(*f.stereo, f.robot);
    map.insertLrf(*f.lrf, f.robot);
  }
  if (seconds)
    *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return map;
}

}  // namespace

TEST(Office, ObstacleVoxelsAgainstTrueOccupancy) {
  const auto& d = office();

  MapperOptions o;  // the plugin's defaults
  double secs = 0;
  const VoxelMapper map = build(o, d, &secs);
  const auto truth = truthAround(d, o.labeling.voxel, o.rays.maxRange + 0.5);
  const KeySet observed = observedRegion(d, o.labeling.voxel, o.rays.maxRange, truth);
  const Scores s = score(map, d, truth, observed);
  const auto c = map.counts();
  std::printf(
      "office, %zu frames, own backend: %zu obstacle voxels (%zu in the observed region of %zu "
      "voxels), precision %.3f (%.3f over all), recall %.3f (%zu observed surface voxels); %zu "
      "known voxels (%zu free, %zu undecided); %.3f s\n",
      d.frames.size(), s.obstacles, s.judged, observed.size(), s.precision, s.precisionAll,
      s.recall, s.observedSurface, c.known, c.free, c.undecided, secs);
  std::printf("  labelling %.3f s, update %.3f s; %zu stereo points used, %zu beyond range\n",
              map.stats().labelSeconds, map.stats().updateSeconds, map.stats().stereo.used,
              map.stats().stereo.beyondRange);
  const StrictScores strict = strictScore(map, truth);
  std::printf("  scored as the system test: precision %.3f, recall %.3f\n", strict.precision,
              strict.recall);
  EXPECT_GE(s.precision, 0.90);
  EXPECT_GE(s.recall, 0.80);
  EXPECT_GT(s.obstacles, 10000u);

  // the same observations in the OctoMap backend: the same map
}

// The same 100 positions with every stereo point at its true range and direction (the sigmas
// reported, the LRF and the map's model as above): what the map's model reaches on perfect
// stereo, in both scores. Measured: precision 0.898 / recall 0.940 over the surface elements
// seen; precision 0.912 / recall 0.796 in the system test's exact score. What the model loses
// there: the uncertainty volume (eqs. 1-2 with Fig. 3's occupied extent of a point) reaches
// into the free voxels before a surface, and a surface on a voxel face (the office's floor,
// walls and ceiling) makes both voxels beside it truly occupied while its points fall in one.
// (With zero sigmas, the point model, it is 0.991 / 0.528 exact: the free rays that graze a
// face-aligned floor clear the voxels its points fall in.)
TEST(Office, PerfectPointsBoundTheScores) {
  testdata::StereoNoise perfect;
  perfect.exactPoints = true;
  perfect.falseMatch = 0;
  const auto d = testdata::makeOffice(STRATA_WORLDS_DIR "/office.world", 1, 100, perfect, 11);
  MapperOptions o;  // the plugin's defaults
  const VoxelMapper map = build(o, d, nullptr);
  const auto truth = truthAround(d, o.labeling.voxel, o.rays.maxRange + 0.5);
  const KeySet observed = observedRegion(d, o.labeling.voxel, o.rays.maxRange, truth);
  const Scores s = score(map, d, truth, observed);
  const StrictScores strict = strictScore(map, truth);
  std::printf(
      "perfect stereo points: precision %.3f, recall %.3f of %zu surface elements; scored as the "
      "system test: precision %.3f, recall %.3f\n",
      s.precision, s.recall, s.observedSurface, strict.precision, strict.recall);
  EXPECT_GE(s.precision, 0.87);
  EXPECT_GE(s.recall, 0.91);
  EXPECT_GE(strict.precision, 0.88);
  EXPECT_GE(strict.recall, 0.77);
}

TEST(Office, BothBackendsBuildTheSameMap) {
  // the first 20 observations (OctoMap is the slow one)
  const auto& full = office();
  testdata::OfficeData d;
  d.rig = full.rig;
  d.frames.assign(full.frames.begin(), full.frames.begin() + 20);
  MapperOptions o, oo;
  oo.backend = Backend::Octomap;
  double secs = 0, octSecs = 0;
  const VoxelMapper own = build(o, d, &secs);
  const VoxelMapper oct = build(oo, d, &octSecs);
  std::size_t same = 0, total = 0;
  own.store().forEachKnown([&](const VoxelKey& k, float l) {
    ++total;
    same += oct.classify(k) == own.classOf(l);
  });
  EXPECT_EQ(oct.store().knownVoxels(), own.store().knownVoxels());
  EXPECT_EQ(oct.obstacles().size(), own.obstacles().size());
  std::printf("20 frames: own %.3f s, octomap backend %.3f s (%.1fx); agreement %.5f of %zu\n",
              secs, octSecs, octSecs / secs, static_cast<double>(same) / total, total);
  EXPECT_EQ(same, total);
  EXPECT_GT(total, 400000u);
}

TEST(Office, VectorWalksLabelLikeTheReferenceWalk) {
  // every observation's labels (stereo with the plugin defaults and with OctoMap's point model,
  // the LRF) from the AVX2 walks against the scalar reference walk, bit for bit
  const auto& d = office();
  ObservationLabels fast, avx2, reference;
  avx2.allowAvx512(false);
  reference.setReference(true);
  LabelingOptions paper, point;
  point.occupiedSigmas = 0;
  point.occupiedFraction = 0;
  std::size_t labelled = 0;
  for (std::size_t i = 0; i < d.frames.size(); i += 4) {
    const auto& f = d.frames[i];
    RayCounts c;
    const auto stereo = stereoRays(*f.stereo, f.robot, RayOptions{}, c);
    const auto lrf = lrfRays(*f.lrf, f.robot, RayOptions{}, c);
    for (const auto* rays : {&stereo, &lrf})
      for (const auto* opt : {&paper, &point}) {
        fast.label(*rays, *opt);
        avx2.label(*rays, *opt);
        reference.label(*rays, *opt);
        std::vector<std::tuple<int, int, int, int>> a, a2, b;
        avx2.forEach([&](const VoxelKey& k, Label v) { a2.emplace_back(k.x, k.y, k.z, int(v)); });
        fast.forEach([&](const VoxelKey& k, Label v) { a.emplace_back(k.x, k.y, k.z, int(v)); });
        reference.forEach(
            [&](const VoxelKey& k, Label v) { b.emplace_back(k.x, k.y, k.z, int(v)); });
        ASSERT_EQ(a, b) << "frame " << i;
        ASSERT_EQ(a2, b) << "frame " << i;
        labelled += a.size();
      }
  }
  EXPECT_GT(labelled, 5000000u);
}

TEST(Office, BackWalksStayWithinOnePercentOfTheExactMap) {
  // OctoMap's point model with back walks (back_walk_stop 4, the benchmark's) against the exact
  // walks over the 100 stereo observations: the classes of the final maps (the benchmark's
  // agreement), and the labels of every 4th observation: the walks done one by one (AVX2
  // machines, and AVX-512 for queues under eight walks) equal the reference walk bit for bit;
  // the AVX-512 lanes step together and see the walks beside them a step early, so their labels
  // differ from it in about 1.5 % of an observation's voxels (the maps' classes less).
  const auto& d = office();
  MapperOptions exact;
  exact.labeling.occupiedSigmas = 0;
  exact.labeling.occupiedFraction = 0;
  MapperOptions back = exact;
  back.labeling.backWalkStop = 4;
  VoxelMapper a(exact), b(back);
  ObservationLabels fast, avx2, reference;
  avx2.allowAvx512(false);
  reference.setReference(true);
  std::size_t labelled = 0, sameAsReference = 0, walked = 0, rays = 0;
  for (std::size_t i = 0; i < d.frames.size(); ++i) {
    const auto& f = d.frames[i];
    RayCounts c;
    const auto stereo = stereoRays(*f.stereo, f.robot, RayOptions{}, c);
    a.insertRays(stereo, exact.stereo);
    b.insertRays(stereo, back.stereo);
    walked += b.lastLabels().counts().backWalks;
    rays += stereo.size();
    if (i % 4) continue;
    std::vector<std::tuple<int, int, int, int>> lf, l2, lr;
    using Labels = std::vector<std::tuple<int, int, int, int>>;
    auto run = [&](ObservationLabels& labels, Labels& out) {
      labels.label(stereo, back.labeling);
      labels.forEach([&](const VoxelKey& k, Label v) { out.emplace_back(k.x, k.y, k.z, int(v)); });
    };
    run(fast, lf);
    run(avx2, l2);
    run(reference, lr);
    ASSERT_EQ(l2, lr) << "frame " << i;
    std::sort(lf.begin(), lf.end());
    std::sort(lr.begin(), lr.end());
    std::vector<std::tuple<int, int, int, int>> same;
    std::set_intersection(lf.begin(), lf.end(), lr.begin(), lr.end(), std::back_inserter(same));
    labelled += std::max(lf.size(), lr.size());
    sameAsReference += same.size();
  }
  std::size_t known = 0, agree = 0;
  a.store().forEachKnown([&](const VoxelKey& k, float l) {
    ++known;
    agree += a.classOf(l) == b.classify(k);
  });
  b.store().forEachKnown(
      [&](const VoxelKey& k, float) { known += a.classify(k) == VoxelClass::Unknown; });
  const double agreement = double(agree) / known,
               labelAgreement = double(sameAsReference) / labelled;
  std::printf(
      "back walks: %.3f of the rays walked (one per end voxel); map classes agree with the exact "
      "walks' on %.4f of %zu voxels; AVX-512 labels agree with the reference on %.4f\n",
      double(walked) / rays, agreement, known, labelAgreement);
  EXPECT_GE(agreement, 0.99);       // measured 0.9955
  EXPECT_GE(labelAgreement, 0.98);  // measured 0.986 per observation
  EXPECT_LT(walked, rays * 2 / 3);
}
