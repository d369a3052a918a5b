// voxel_map benchmark (single thread, the same points for everyone): the stereo points of N
// observations of the simulated office (default 100, the paper's count; true ranges plus
// stereo-like noise, within 3 m of the robot) integrated at 5 cm by
//   ours    VoxelMapper, own backend, OctoMap's point model (end voxel occupied, ray free)
//   anchor  octomap::OcTree::insertPointCloud (same prob_hit / prob_miss / clamping)
//   MRPT    mrpt::maps::COccupancyGridMap3D::insertPointCloud (its own int8 log-odds update)
// and ours with the paper's model (uncertainty volume, plugin defaults) for reference.
// Prints time, ratio, classification agreement (unknown / free / undecided / obstacle over the
// voxels known to either map) and memory per mapped voxel.
//   bench_voxel_map [observations] [ours|back]   (for profiling: "ours" only our integrations,
//   the first run and five more; "back" only the back walks, ten times)
#include "office_observations.h"
#include "voxel_mapper.h"

#include <mrpt/maps/COccupancyGridMap3D.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <string>
#include <unordered_map>

#include <sys/resource.h>

using namespace strata::voxel_map;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Cloud {
  std::vector<MeasuredRay> rays;  // origin + world end point (sigma kept for the paper model)
};

std::uint64_t pack(const VoxelKey& k) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.x) & 0x1fffff) << 42) |
         (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.y) & 0x1fffff) << 21) |
         (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.z) & 0x1fffff));
}

using ClassMap = std::unordered_map<std::uint64_t, std::uint8_t>;  // key -> VoxelClass

std::uint8_t classOf(double p, double freeThr, double obstacleThr) {
  if (p > obstacleThr) return 3;
  if (p < freeThr) return 1;
  return 2;
}

double agreement(const ClassMap& a, const ClassMap& b, std::size_t* unionSize) {
  std::size_t same = 0, total = 0;
  for (const auto& [k, c] : a) {
    ++total;
    auto it = b.find(k);
    same += (it == b.end() ? 0 : it->second) == c;
  }
  for (const auto& [k, c] : b)
    if (!a.count(k)) ++total;  // known only to b: disagrees (a says unknown)
  if (unionSize) *unionSize = total;
  return total ? static_cast<double>(same) / total : 1.0;
}

constexpr int kBackWalkStop = 4;

ClassMap classesOf(const VoxelMapper& map) {
  ClassMap out;
  map.store().forEachKnown([&](const VoxelKey& k, float l) {
    out[pack(k)] = static_cast<std::uint8_t>(map.classOf(l));
  });
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t count = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 100;
  // `ours`: only our two integrations, repeated, for profiling (no anchors, no ratios)
  const bool oursOnly = argc > 2 && std::string(argv[2]) == "ours";
  const bool backOnly = argc > 2 && std::string(argv[2]) == "back";
  std::printf("voxel_map benchmark: %zu office observations, 5 cm voxels, single thread\n", count);
  const double tGen = now();
  const auto office =
      testdata::makeOffice(STRATA_VM_OFFICE_WORLD, 1, count, testdata::StereoNoise{}, 11);
  // the same world-frame points for everyone: stereo hits within 3 m of the robot
  std::vector<Cloud> clouds;
  std::size_t points = 0;
  RayOptions ro;
  for (const auto& f : office.frames) {
    RayCounts c;
    Cloud cl;
    cl.rays = stereoRays(*f.stereo, f.robot, ro, c);
    points += cl.rays.size();
    clouds.push_back(std::move(cl));
  }
  std::printf("data: %zu observations, %zu points within 3 m (%.1f s to simulate)\n\n",
              clouds.size(), points, now() - tGen);

  MapperOptions mo;
  mo.labeling.occupiedSigmas = 0;    // OctoMap's point model
  mo.labeling.occupiedFraction = 0;  // any occupied ray wins, as insertPointCloud
  const SensorModel model = mo.stereo;

  // ---- ours ----
  VoxelMapper ours(mo);
  rusage ru0{}, ru1{};
  getrusage(RUSAGE_SELF, &ru0);
  double t0 = now();
  for (const auto& c : clouds) ours.insertRays(c.rays, model);
  const double tOurs = now() - t0;
  getrusage(RUSAGE_SELF, &ru1);

  // ---- ours with back walks (approximate: back_walk_stop 4) ----
  MapperOptions mb = mo;
  mb.labeling.backWalkStop = kBackWalkStop;
  VoxelMapper oursBack(mb);
  t0 = now();
  for (const auto& c : clouds) oursBack.insertRays(c.rays, model);
  const double tOursBack = now() - t0;

  // DDA steps of the free parts (point model): the L1 key distance origin -> end, per ray
  double steps = 0;
  {
    const double inv = 1 / mo.labeling.voxel;
    for (const auto& c : clouds)
      for (const auto& r : c.rays)
        steps += std::abs(keyOf(r.end.x, inv) - keyOf(r.origin.x, inv)) +
                 std::abs(keyOf(r.end.y, inv) - keyOf(r.origin.y, inv)) +
                 std::abs(keyOf(r.end.z, inv) - keyOf(r.origin.z, inv));
  }
  std::printf("ray walks: %.0f M DDA steps (%.1f per point)\n", steps / 1e6, steps / points);
  if (backOnly) {
    for (int rep = 0; rep < 10; ++rep) {
      VoxelMapper back(mb);
      rusage before{}, after{};
      getrusage(RUSAGE_SELF, &before);
      const double a = now();
      for (const auto& c : clouds) back.insertRays(c.rays, model);
      const double b = now();
      getrusage(RUSAGE_SELF, &after);
      std::printf("back walks %.3f s (labelling %.3f, update %.3f), %ld page faults\n", b - a,
                  back.stats().labelSeconds, back.stats().updateSeconds,
                  after.ru_minflt - before.ru_minflt);
    }
    return 0;
  }
  if (oursOnly) {
    std::printf(
        "ours %.3f s (labelling %.3f, update %.3f): the first run in the process, %ld page "
        "faults\n",
        tOurs, ours.stats().labelSeconds, ours.stats().updateSeconds,
        ru1.ru_minflt - ru0.ru_minflt);
    for (int rep = 0; rep < 5; ++rep) {
      VoxelMapper m(mo), back(mb), p(MapperOptions{});
      const double a = now();
      for (const auto& c : clouds) m.insertRays(c.rays, model);
      const double b = now();
      for (const auto& c : clouds) back.insertRays(c.rays, model);
      const double d = now();
      for (const auto& c : clouds) p.insertRays(c.rays, p.options().stereo);
      std::printf(
          "ours %.3f s (labelling %.3f, update %.3f), back walks %.3f s (labelling %.3f), paper "
          "model %.3f s\n",
          b - a, m.stats().labelSeconds, m.stats().updateSeconds, d - b, back.stats().labelSeconds,
          now() - d);
    }
    return 0;
  }

  // ---- OctoMap's own insertPointCloud ----
  octomap::OcTree tree(mo.labeling.voxel);
  tree.setProbHit(model.octomapProbHit());
  tree.setProbMiss(model.octomapProbMiss());
  tree.setClampingThresMin(mo.clampMin);
  tree.setClampingThresMax(mo.clampMax);
  std::vector<octomap::Pointcloud> pcs(clouds.size());
  std::vector<octomap::point3d> origins(clouds.size());
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    for (const auto& r : clouds[i].rays) pcs[i].push_back(r.end.x, r.end.y, r.end.z);
    const auto& o = clouds[i].rays.front().origin;
    origins[i] = octomap::point3d(o.x, o.y, o.z);
  }
  t0 = now();
  for (std::size_t i = 0; i < clouds.size(); ++i) tree.insertPointCloud(pcs[i], origins[i], -1);
  const double tOcto = now() - t0;

  // ---- MRPT COccupancyGridMap3D ----
  double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
  for (const auto& c : clouds)
    for (const auto& r : c.rays)
      for (const auto& p : {r.origin, r.end}) {
        const double v[3] = {p.x, p.y, p.z};
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
      }
  const double res = mo.labeling.voxel;
  for (int k = 0; k < 3; ++k) lo[k] = std::floor(lo[k] / res - 1) * res, hi[k] += 2 * res;
  std::vector<mrpt::maps::CSimplePointsMap> mpts(clouds.size());
  for (std::size_t i = 0; i < clouds.size(); ++i)
    for (const auto& r : clouds[i].rays) mpts[i].insertPointFast(r.end.x, r.end.y, r.end.z);
  // The dense grid's allocation and clearing is timed: ours and OctoMap's allocate their map
  // while integrating (only the bounding box, which they do not need, is computed untimed).
  t0 = now();
  mrpt::maps::COccupancyGridMap3D grid({lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]},
                                       static_cast<float>(res));
  const double tMrptAlloc = now() - t0;
  // insertRay() reads only these two; maxDistanceInsertion and insertPointCloud's
  // maxValidRange are not used by MRPT 2.5's 3D grid (the points are within 3 m anyway)
  grid.insertionOptions.maxOccupancyUpdateCertainty = static_cast<float>(model.octomapProbHit());
  grid.insertionOptions.maxFreenessUpdateCertainty =
      static_cast<float>(1 - model.octomapProbMiss());
  grid.insertionOptions.decimation = 1;
  for (std::size_t i = 0; i < clouds.size(); ++i)
    grid.insertPointCloud({origins[i].x(), origins[i].y(), origins[i].z()}, mpts[i]);
  const double tMrpt = now() - t0;

  // ---- ours with the paper's model (plugin defaults) ----
  MapperOptions paper;
  VoxelMapper oursPaper(paper);
  t0 = now();
  for (const auto& c : clouds) oursPaper.insertRays(c.rays, paper.stereo);
  const double tPaper = now() - t0;

  // ---- classifications ----
  const double fthr = mo.freeThreshold, othr = mo.obstacleThreshold;
  ClassMap cOcto, cMrpt;
  const ClassMap cOurs = classesOf(ours), cOursBack = classesOf(oursBack);
  std::size_t octoVoxels = 0;
  const int depth = static_cast<int>(tree.getTreeDepth());
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const int side = 1 << (depth - static_cast<int>(it.getDepth())), half = side / 2;
    const auto key = it.getKey();
    const std::uint8_t c = classOf(it->getOccupancy(), fthr, othr);
    for (int dz = 0; dz < side; ++dz)
      for (int dy = 0; dy < side; ++dy)
        for (int dx = 0; dx < side; ++dx) {
          cOcto[pack({int(key[0]) - 32768 - half + dx, int(key[1]) - 32768 - half + dy,
                      int(key[2]) - 32768 - half + dz})] = c;
          ++octoVoxels;
        }
  }
  const auto& g = grid.m_grid;
  const int kx0 = static_cast<int>(std::lround(g.getXMin() / res)),
            ky0 = static_cast<int>(std::lround(g.getYMin() / res)),
            kz0 = static_cast<int>(std::lround(g.getZMin() / res));
  std::size_t mrptKnown = 0;
  for (unsigned z = 0; z < g.getSizeZ(); ++z)
    for (unsigned y = 0; y < g.getSizeY(); ++y)
      for (unsigned x = 0; x < g.getSizeX(); ++x) {
        const auto* cell = g.cellByIndex(x, y, z);
        if (!cell || *cell == 0) continue;  // log-odds 0: never updated (or back at 0.5)
        ++mrptKnown;
        const double p = 1.0 - grid.getCellFreeness(x, y, z);
        cMrpt[pack({kx0 + int(x), ky0 + int(y), kz0 + int(z)})] = classOf(p, fthr, othr);
      }
  std::size_t uo = 0, um = 0, ub = 0;
  const double agreeOcto = agreement(cOurs, cOcto, &uo);
  const double agreeBack = agreement(cOursBack, cOcto, &ub);
  const double agreeMrpt = agreement(cOurs, cMrpt, &um);
  auto obstacles = [](const ClassMap& m) {
    std::size_t n = 0;
    for (const auto& [k, c] : m) n += c == 3;
    return n;
  };

  const double memOurs = static_cast<double>(ours.store().memoryBytes());
  const double memOcto = static_cast<double>(tree.memoryUsage());
  const double memMrpt = static_cast<double>(g.getSizeX()) * g.getSizeY() * g.getSizeZ() *
                         sizeof(mrpt::maps::COccupancyGridMap3D::voxelType);
  std::printf("%-44s %10s %9s %12s %11s %10s\n", "integration of the same points", "time [s]",
              "ms/obs", "known voxels", "obstacles", "B/voxel");
  auto row = [&](const char* name, double t, std::size_t known, std::size_t obst, double mem) {
    std::printf("%-44s %10.3f %9.2f %12zu %11zu %10.1f\n", name, t, 1e3 * t / clouds.size(), known,
                obst, mem / std::max<std::size_t>(known, 1));
  };
  row("ours (own backend, OctoMap's point model)", tOurs, ours.store().knownVoxels(),
      obstacles(cOurs), memOurs);
  char backName[64];
  std::snprintf(backName, sizeof backName, "ours, back walks (back_walk_stop %d)", kBackWalkStop);
  row(backName, tOursBack, oursBack.store().knownVoxels(), obstacles(cOursBack),
      static_cast<double>(oursBack.store().memoryBytes()));
  row("OctoMap OcTree::insertPointCloud", tOcto, octoVoxels, obstacles(cOcto), memOcto);
  row("MRPT COccupancyGridMap3D::insertPointCloud", tMrpt, mrptKnown, obstacles(cMrpt), memMrpt);
  row("ours, paper model (plugin defaults)", tPaper, oursPaper.store().knownVoxels(),
      oursPaper.counts().obstacle, static_cast<double>(oursPaper.store().memoryBytes()));
  std::printf(
      "\nspeed: OctoMap / ours = %.1fx (target >= 100x), MRPT / ours = %.1fx (target >= 1x)\n",
      tOcto / tOurs, tMrpt / tOurs);
  std::printf(
      "back walks: OctoMap / ours = %.1fx (target >= 100x), MRPT / ours = %.1fx, agreement with "
      "OctoMap %.4f over %zu voxels (target >= 0.99)\n",
      tOcto / tOursBack, tMrpt / tOursBack, agreeBack, ub);
  std::printf(
      "agreement of unknown/free/undecided/obstacle: ours vs OctoMap %.4f over %zu voxels "
      "(target >= 0.99), ours vs MRPT %.4f over %zu voxels (MRPT's own update and int8 "
      "log-odds)\n",
      agreeOcto, uo, agreeMrpt, um);
  std::printf(
      "memory per mapped voxel: ours %.1f B, OctoMap %.1f B (%.1fx), MRPT %.1f B (%.1fx)\n",
      memOurs / ours.store().knownVoxels(), memOcto / octoVoxels,
      (memOcto / octoVoxels) / (memOurs / ours.store().knownVoxels()),
      memMrpt / std::max<std::size_t>(mrptKnown, 1),
      (memMrpt / std::max<std::size_t>(mrptKnown, 1)) / (memOurs / ours.store().knownVoxels()));
  std::printf(
      "ours: labelling %.3f s, update %.3f s, %.0f labelled voxels per observation; MRPT: grid "
      "allocation %.3f s of its %.3f s\n",
      ours.stats().labelSeconds, ours.stats().updateSeconds,
      static_cast<double>(ours.stats().labelledFree + ours.stats().labelledOccupied) /
          clouds.size(),
      tMrptAlloc, tMrpt);
  return 0;
}
