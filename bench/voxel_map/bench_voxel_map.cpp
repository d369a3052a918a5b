// voxel_map benchmark (single thread, the same points for everyone): the stereo points of N
// observations of the simulated office (default 100, the paper's count; true ranges plus
// stereo-like noise, within 3 m of the robot) integrated at 5 cm by
//   ours    VoxelMapper, own backend, OctoMap's point model (end voxel occupied, ray free)
//   anchor  octomap::OcTree::insertPointCloud (same prob_hit / prob_miss / clamping)
//   MRPT    mrpt::maps::COccupancyGridMap3D::insertPointCloud (its own int8 log-odds update)
// and ours with the paper's model (uncertainty volume, plugin defaults) for reference.
// Prints time, ratio, classification agreement (unknown / free / undecided / obstacle over the
// voxels known to either map) and memory per mapped voxel. The three integrations are timed in
// rounds (default 3), each round ours, ours with back walks, OctoMap and MRPT in turn on fresh
// maps, so that every round is a side-by-side run of its own: the table is the first round's
// (ours cold, the first maps of the process), the ratios are listed for every round.
//   bench_voxel_map [observations] [full|ours|back] [rounds]   (for profiling: "ours" only our
//   integrations, the first run and five more; "back" only the back walks, ten times)
#include "office_observations.h"
#include "voxel_map/voxel_mapper.h"

#include <strata/cell_key.h>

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
#include <memory>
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

std::uint64_t pack(const VoxelKey& k) { return strata::packCell3(k.x, k.y, k.z); }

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

/// One round's times (s): each integration on a fresh map.
struct Round {
  double ours = 0, back = 0, octo = 0, mrpt = 0, mrptAlloc = 0;
  long oursFaults = 0, backFaults = 0;  ///< minor page faults of our two integrations
};

long minorFaults() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_minflt;
}

double timeOurs(const std::vector<Cloud>& clouds, const SensorModel& model, VoxelMapper& map,
                long* faults = nullptr) {
  const long f0 = minorFaults();
  const double t0 = now();
  for (const auto& c : clouds) map.insertRays(c.rays, model);
  const double t = now() - t0;
  if (faults) *faults = minorFaults() - f0;
  return t;
}

/// OctoMap's own insertPointCloud with the sensor model's hit / miss probabilities.
double timeOctomap(const std::vector<octomap::Pointcloud>& pcs,
                   const std::vector<octomap::point3d>& origins, const MapperOptions& mo,
                   const SensorModel& model, octomap::OcTree& tree) {
  tree.setProbHit(model.octomapProbHit());
  tree.setProbMiss(model.octomapProbMiss());
  tree.setClampingThresMin(mo.clampMin);
  tree.setClampingThresMax(mo.clampMax);
  const double t0 = now();
  for (std::size_t i = 0; i < pcs.size(); ++i) tree.insertPointCloud(pcs[i], origins[i], -1);
  return now() - t0;
}

/// MRPT's COccupancyGridMap3D over the points' bounding box (computed untimed); the dense
/// grid's allocation and clearing is timed (ours and OctoMap's allocate while integrating).
std::unique_ptr<mrpt::maps::COccupancyGridMap3D> timeMrpt(
    const std::vector<mrpt::maps::CSimplePointsMap>& mpts,
    const std::vector<octomap::point3d>& origins, const double lo[3], const double hi[3],
    double res, const SensorModel& model, double& seconds, double& allocSeconds) {
  const double t0 = now();
  auto grid = std::make_unique<mrpt::maps::COccupancyGridMap3D>(
      mrpt::math::TPoint3D{lo[0], lo[1], lo[2]}, mrpt::math::TPoint3D{hi[0], hi[1], hi[2]},
      static_cast<float>(res));
  allocSeconds = now() - t0;
  // insertRay() reads only these two; maxDistanceInsertion and insertPointCloud's
  // maxValidRange are not used by MRPT 2.5's 3D grid (the points are within 3 m anyway)
  grid->insertionOptions.maxOccupancyUpdateCertainty = static_cast<float>(model.octomapProbHit());
  grid->insertionOptions.maxFreenessUpdateCertainty =
      static_cast<float>(1 - model.octomapProbMiss());
  grid->insertionOptions.decimation = 1;
  for (std::size_t i = 0; i < mpts.size(); ++i)
    grid->insertPointCloud({origins[i].x(), origins[i].y(), origins[i].z()}, mpts[i]);
  seconds = now() - t0;
  return grid;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t count = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 100;
  const std::string mode = argc > 2 ? argv[2] : "full";
  const int rounds = argc > 3 ? std::max(1, std::atoi(argv[3])) : 3;
  if (count == 0 || (mode != "full" && mode != "ours" && mode != "back")) {
    std::fprintf(stderr, "usage: bench_voxel_map [observations > 0] [full|ours|back] [rounds]\n");
    return 2;
  }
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
  MapperOptions mb = mo;  // ours with back walks (approximate: back_walk_stop 4)
  mb.labeling.backWalkStop = kBackWalkStop;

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
  if (mode == "back") {
    for (int rep = 0; rep < 10; ++rep) {
      VoxelMapper back(mb);
      long faults = 0;
      const double t = timeOurs(clouds, model, back, &faults);
      std::printf("back walks %.3f s (labelling %.3f, update %.3f), %ld page faults\n", t,
                  back.stats().labelSeconds, back.stats().updateSeconds, faults);
    }
    return 0;
  }
  if (mode == "ours") {
    VoxelMapper first(mo);
    long faults = 0;
    const double t = timeOurs(clouds, model, first, &faults);
    std::printf(
        "ours %.3f s (labelling %.3f, update %.3f): the first run in the process, %ld page "
        "faults\n",
        t, first.stats().labelSeconds, first.stats().updateSeconds, faults);
    for (int rep = 0; rep < 5; ++rep) {
      VoxelMapper m(mo), back(mb), p(MapperOptions{});
      const double a = timeOurs(clouds, model, m);
      const double b = timeOurs(clouds, model, back);
      const double c = timeOurs(clouds, p.options().stereo, p);
      std::printf(
          "ours %.3f s (labelling %.3f, update %.3f), back walks %.3f s (labelling %.3f), paper "
          "model %.3f s\n",
          a, m.stats().labelSeconds, m.stats().updateSeconds, b, back.stats().labelSeconds, c);
    }
    return 0;
  }

  // the anchors' inputs, made untimed
  std::vector<octomap::Pointcloud> pcs(clouds.size());
  std::vector<octomap::point3d> origins(clouds.size());
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    for (const auto& r : clouds[i].rays) pcs[i].push_back(r.end.x, r.end.y, r.end.z);
    const auto& o = clouds[i].rays.front().origin;
    origins[i] = octomap::point3d(o.x, o.y, o.z);
  }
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

  // ---- the rounds: the first round's maps are kept for the classifications ----
  VoxelMapper ours(mo), oursBack(mb);
  octomap::OcTree tree(res);
  std::unique_ptr<mrpt::maps::COccupancyGridMap3D> mrptGrid;
  std::vector<Round> times(rounds);
  for (int k = 0; k < rounds; ++k) {
    Round& t = times[k];
    if (k == 0) {
      t.ours = timeOurs(clouds, model, ours, &t.oursFaults);
      t.back = timeOurs(clouds, model, oursBack, &t.backFaults);
      t.octo = timeOctomap(pcs, origins, mo, model, tree);
      mrptGrid = timeMrpt(mpts, origins, lo, hi, res, model, t.mrpt, t.mrptAlloc);
    } else {
      VoxelMapper a(mo), b(mb);
      t.ours = timeOurs(clouds, model, a, &t.oursFaults);
      t.back = timeOurs(clouds, model, b, &t.backFaults);
      {
        octomap::OcTree other(res);
        t.octo = timeOctomap(pcs, origins, mo, model, other);
      }
      timeMrpt(mpts, origins, lo, hi, res, model, t.mrpt, t.mrptAlloc);
    }
    std::printf(
        "round %d: ours %.3f s, back walks %.3f s, OctoMap %.2f s, MRPT %.3f s: OctoMap / back "
        "walks %.1fx, OctoMap / ours %.1fx, MRPT / ours %.2fx (page faults: ours %ld, back walks "
        "%ld)\n",
        k + 1, t.ours, t.back, t.octo, t.mrpt, t.octo / t.back, t.octo / t.ours, t.mrpt / t.ours,
        t.oursFaults, t.backFaults);
  }
  std::printf("\n");
  const double tOurs = times[0].ours, tOursBack = times[0].back, tOcto = times[0].octo,
               tMrpt = times[0].mrpt, tMrptAlloc = times[0].mrptAlloc;
  const auto& grid = *mrptGrid;

  // ---- ours with the paper's model (plugin defaults), once ----
  MapperOptions paper;
  VoxelMapper oursPaper(paper);
  const double tPaper = timeOurs(clouds, paper.stereo, oursPaper);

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
  {
    std::vector<double> back, exact, mrpt;
    for (const Round& t : times) {
      back.push_back(t.octo / t.back);
      exact.push_back(t.octo / t.ours);
      mrpt.push_back(t.mrpt / t.ours);
    }
    std::printf(
        "over %d rounds: OctoMap / back walks %.1f-%.1fx (median %.1fx), OctoMap / ours "
        "%.1f-%.1fx (median %.1fx), MRPT / ours %.2f-%.2fx (median %.2fx)\n",
        rounds, *std::min_element(back.begin(), back.end()),
        *std::max_element(back.begin(), back.end()), median(back),
        *std::min_element(exact.begin(), exact.end()),
        *std::max_element(exact.begin(), exact.end()), median(exact),
        *std::min_element(mrpt.begin(), mrpt.end()), *std::max_element(mrpt.begin(), mrpt.end()),
        median(mrpt));
  }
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
