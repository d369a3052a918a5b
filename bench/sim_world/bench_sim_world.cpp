// Simulator speed and agreement with MRPT, measured in one run, single thread (thread CPU
// time, medians over --repeat runs):
//  1. one rotating-laser scan of the campus (360 x 181 = 65,160 rays; goal < 50 ms),
//  2. one 720 x 100 omnistereo panorama pair of the office (goal < 20 ms),
//  3. 2D laser scans of the office against MRPT's COccupancyGridMap2D::laserScanSimulator on an
//     occupancy grid rasterised from the same world at the scanner's height: agreement of the
//     ranges within the grid resolution, and the time ratio.
//
//   bench_sim_world [--worlds DIR] [--repeat N] [--cell M]
#include "sim_world/lrf.h"
#include "sim_world/occupancy.h"
#include "sim_world/omnistereo.h"
#include "sim_world/rotating_laser.h"
#include "sim_world/route.h"
#include "sim_world/world_parser.h"

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

using namespace strata::sim_world;

namespace {

// Thread CPU time: the machine may be shared, and wall time then measures the neighbours.
struct Clock {
  using time_point = double;
  static double now() {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
  }
};
double ms(double t0) { return Clock::now() - t0; }
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = STRATA_WORLDS_DIR;
  int repeat = 7;
  double cell = 0.05;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--worlds" && i + 1 < argc)
      dir = argv[++i];
    else if (a == "--repeat" && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--cell" && i + 1 < argc)
      cell = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "usage: bench_sim_world [--worlds DIR] [--repeat N] [--cell M]\n");
      return 2;
    }
  }
  try {
    const auto stamp = mrpt::Clock::fromDouble(1.7e9);
    if (FILE* f = std::fopen("/proc/loadavg", "r")) {
      double load = 0;
      if (std::fscanf(f, "%lf", &load) == 1)
        std::printf("machine load %.2f (thread CPU times; they rise when the cores are shared)\n",
                    load);
      std::fclose(f);
    }

    // 1. Rotating laser on the campus.
    {
      auto t0 = Clock::now();
      const Scene campus(loadWorld(dir + "/campus.world"));
      const double build = ms(t0);
      const auto samples = samplePositions(*campus.world().route("acquisition"));
      const RotatingLaserConfig cfg;
      std::vector<double> times;
      std::size_t valid = 0;
      for (int r = 0; r < repeat; ++r) {
        const auto& s = samples[(static_cast<std::size_t>(r) * 7) % samples.size()];
        const auto pose = robotPoseOnGround(campus.world(), s.x, s.y, s.yaw);
        t0 = Clock::now();
        const RotatingScan scan = simulateRotatingScan(campus, pose, cfg, 1, stamp);
        times.push_back(ms(t0));
        valid = scan.obs->points3D_x.size();
      }
      const auto L = layoutOf(cfg);
      std::printf("rotating laser, campus (%zu primitives, BVH %zu nodes, built in %.1f ms)\n",
                  campus.primitives().size(), campus.bvh().nodes().size(), build);
      std::printf(
          "  %zu x %zu = %zu rays, %zu returns: median %.2f ms per scan (goal < 50 ms) -> %s\n",
          L.cols, L.rows, L.cols * L.rows, valid, median(times),
          median(times) < 50 ? "met" : "NOT met");
      std::printf("  %.0f ns per ray\n", 1e6 * median(times) / (L.cols * L.rows));
    }

    // 2. Omnistereo pair in the office.
    const Scene office(loadWorld(dir + "/office.world"));
    const auto officeSamples = samplePositions(*office.world().route("acquisition"));
    {
      const OmniStereoConfig cfg;
      std::vector<double> times;
      for (int r = 0; r < repeat; ++r) {
        const auto& s = officeSamples[(static_cast<std::size_t>(r) * 13) % officeSamples.size()];
        const auto pose = robotPoseOnGround(office.world(), s.x, s.y, s.yaw);
        const auto t0 = Clock::now();
        const StereoPair pair =
            simulateOmniStereo(office, pose, cfg, 1, stamp, /*withTruth=*/false);
        times.push_back(ms(t0));
      }
      std::printf("omnistereo pair, office (%zu primitives)\n", office.primitives().size());
      std::printf("  2 x %d x %d pixels: median %.2f ms per pair (goal < 20 ms) -> %s\n",
                  cfg.rig.camera.width, cfg.rig.camera.height, median(times),
                  median(times) < 20 ? "met" : "NOT met");
    }

    // 3. 2D laser: ours against MRPT's grid simulator on the same layout.
    {
      LrfConfig cfg;
      cfg.rangeSigma = 0;
      const double h = cfg.sensorPose.z();
      const Aabb b = office.world().bounds();
      // Grid corners on multiples of the cell size, as MRPT's setSize() rounds them.
      auto snap = [&](double v) { return std::floor(v / cell) * cell; };
      const CellGrid2D cells = trueOccupancy2D(
          office.world(), snap(b.min.x - 0.5), snap(b.min.y - 0.5), snap(b.max.x + 0.5),
          snap(b.max.y + 0.5), cell, h - 0.5 * cell, h + 0.5 * cell, false);
      const auto grid = toOccupancyGridMap(cells);
      std::size_t both = 0, within = 0, withinNormal = 0, mrptOnSurface = 0, validityAgree = 0,
                  beams = 0, mrptShort = 0, mrptLong = 0, steep = 0, withinSteep = 0;
      double oursMs = 0, mrptMs = 0;
      std::vector<double> errors, normalErrors;
      for (const auto& s : officeSamples) {
        const auto pose = robotPoseOnGround(office.world(), s.x, s.y, s.yaw);
        auto t0 = Clock::now();
        const LrfScan ours = simulateLrf(office, pose, cfg, 0, stamp);
        oursMs += ms(t0);
        mrpt::obs::CObservation2DRangeScan theirs;
        theirs.aperture = ours.obs->aperture;
        theirs.rightToLeft = true;
        theirs.maxRange = ours.obs->maxRange;
        theirs.sensorPose = cfg.sensorPose;
        t0 = Clock::now();
        grid.laserScanSimulator(theirs, mrpt::poses::CPose2D(pose), 0.5f, cfg.beams, 0.0f, 1, 0.0f);
        mrptMs += ms(t0);
        const auto sensor = pose + cfg.sensorPose;
        for (std::size_t i = 0; i < cfg.beams; ++i) {
          ++beams;
          const bool a = ours.obs->getScanRangeValidity(i), c = theirs.getScanRangeValidity(i);
          validityAgree += a == c;
          if (!a || !c) continue;
          ++both;
          const double e = std::abs(ours.obs->getScanRange(i) - theirs.getScanRange(i));
          errors.push_back(e);
          within += e <= cell;
          // The same difference measured along the surface normal: a grid displaces a surface
          // by up to a cell, which a grazing beam sees as a long range difference.
          const double ang = -0.5 * ours.obs->aperture + ours.obs->aperture * i / (cfg.beams - 1);
          mrpt::math::TPoint3D d;
          sensor.composePoint(std::cos(ang), std::sin(ang), 0, d.x, d.y, d.z);
          const Vec3 o{sensor.x(), sensor.y(), sensor.z()};
          Hit hit;
          office.cast({o, normalized(Vec3{d.x, d.y, d.z} - o)}, cfg.maxRange, hit);
          const double cosInc = std::abs(dot(hit.normal, normalized(Vec3{d.x, d.y, d.z} - o)));
          normalErrors.push_back(e * cosInc);
          withinNormal += e * cosInc <= cell;
          if (cosInc >= 0.5) {  // incidence within 60 deg of the normal
            ++steep;
            withinSteep += e <= cell;
          }
          // Where MRPT's return lands: within a cell of a true surface?
          const double rm = theirs.getScanRange(i);
          const Vec3 pm = o + normalized(Vec3{d.x, d.y, d.z} - o) * rm;
          Aabb q;
          q.min = pm - Vec3{2 * cell, 2 * cell, 2 * cell};
          q.max = pm + Vec3{2 * cell, 2 * cell, 2 * cell};
          double nearest = 1e9;
          office.bvh().query(q, [&](std::uint32_t first, std::uint32_t count) {
            for (std::uint32_t k = first; k < first + count; ++k)
              nearest = std::min(nearest, std::abs(signedDistance(office.primitives()[k], pm)));
          });
          mrptOnSurface += nearest <= std::sqrt(2.0) * cell;
          if (nearest > std::sqrt(2.0) * cell)
            (rm < ours.obs->getScanRange(i) ? mrptShort : mrptLong)++;
        }
      }
      auto pct = [](std::vector<double> v, double q) {
        std::sort(v.begin(), v.end());
        return v.empty() ? 0.0 : v[static_cast<std::size_t>(q * (v.size() - 1))];
      };
      const std::size_t n = officeSamples.size();
      std::printf(
          "2D laser, office, %zu scans of %zu beams at %.2f m; MRPT grid %d x %d cells of %.3f m\n",
          n, cfg.beams, h, cells.nx, cells.ny, cell);
      std::printf("  ours (BVH ray casting, exact geometry) : %8.3f ms per scan\n", oursMs / n);
      std::printf("  MRPT laserScanSimulator (grid)         : %8.3f ms per scan\n", mrptMs / n);
      std::printf("  time ratio ours / MRPT                 : %8.2f\n", oursMs / mrptMs);
      std::printf(
          "  beams valid in both                    : %zu of %zu (validity agrees on %.2f %%)\n",
          both, beams, 100.0 * validityAgree / beams);
      std::printf(
          "  |range difference| <= one cell         : %.2f %% (median %.4f m, 95th pct %.4f m)\n",
          100.0 * within / std::max<std::size_t>(1, both), pct(errors, 0.5), pct(errors, 0.95));
      std::printf(
          "  the same along the surface normal      : %.2f %% (median %.4f m, 95th pct %.4f m)\n",
          100.0 * withinNormal / std::max<std::size_t>(1, both), pct(normalErrors, 0.5),
          pct(normalErrors, 0.95));
      std::printf(
          "  beams within 60 deg of the normal      : %.2f %% of them within one cell (%zu)\n",
          100.0 * withinSteep / std::max<std::size_t>(1, steep), steep);
      std::printf(
          "  MRPT returns within a cell diagonal of a true surface: %.2f %% (others: %zu short,"
          " %zu long)\n",
          100.0 * mrptOnSurface / std::max<std::size_t>(1, both), mrptShort, mrptLong);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_sim_world: %s\n", e.what());
    return 1;
  }
  return 0;
}
