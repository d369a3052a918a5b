// Benchmark of colored_2d_map's obstacle grid (paper 001, Sec. III-B: obstacle, drivable and
// unknown cells from the obstacle points) against the anchor, MRPT's Bayesian occupancy grid
// (COccupancyGridMap2D::insertObservation, through occupancy_grid_2d's GridBuilder, which also
// re-renders from revised poses), built from the same virtual obstacle scans of the simulated
// campus (sim_world's rotating laser on every route position -> virtual_scans' perception) at
// the true poses, both at 0.1 m and read with grid_astar's default thresholds. Printed side by
// side with the ratio, in one run:
//   - build time of the whole grid from the kept scans (what a re-render after a revision
//     costs; thread CPU time, median of --repeats);
//   - agreement with the world's true occupancy of the column between H_min and the robot's
//     height (campus_score.h: precision, recall of the visible surface, drivable cells that are
//     truly occupied, obstacle cells under canopies or the cross bar).
// Usage: bench_colored_2d_map [--repeats N] [--positions N]
#include "campus_score.h"
#include "colored_2d_map/colored_map.h"
#include "colored_2d_map/obstacle_grid.h"
#include "occupancy_grid_2d/grid_builder.h"
#include "sim_world/rotating_laser.h"
#include "sim_world/route.h"
#include "sim_world/scene.h"
#include "sim_world/world_parser.h"
#include "virtual_scans/perception.h"
#include "virtual_scans/scan_adapter.h"
#include "virtual_scans/scan_output.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

namespace sw = strata::sim_world;
namespace vs = strata::virtual_scans;
namespace og = strata::occupancy_grid_2d;
namespace cm = strata::colored_2d_map;

namespace {

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  std::size_t maxPositions = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc)
      repeats = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--positions") && i + 1 < argc)
      maxPositions = static_cast<std::size_t>(std::max(1, std::atoi(argv[++i])));
    else {
      std::fprintf(stderr, "usage: %s [--repeats N] [--positions N]\n", argv[0]);
      return 2;
    }
  }
  const std::string worldPath = std::string(STRATA_BENCH_WORLDS) + "/campus.world";
  const sw::Scene scene(sw::loadWorld(worldPath));
  const sw::World& world = scene.world();
  auto positions = sw::samplePositions(*world.route("acquisition"));
  if (maxPositions && positions.size() > maxPositions) positions.resize(maxPositions);

  // The virtual obstacle scans and the robot's 2D poses (the plugin keeps x, y, yaw).
  const sw::RotatingLaserConfig laser;
  vs::Perception perception;
  vs::ScanAdapter adapter;
  vs::RangeImage image;
  vs::AdapterInfo info;
  vs::PerceptionResult result;
  std::vector<mrpt::obs::CObservation2DRangeScan::Ptr> scans;
  std::vector<mrpt::poses::CPose3D> poses;
  for (std::size_t p = 0; p < positions.size(); ++p) {
    const auto& s = positions[p];
    const auto robot = sw::robotPoseOnGround(world, s.x, s.y, s.yaw);
    const auto scan = sw::simulateRotatingScan(scene, robot, laser, 1000 + p, mrpt::Clock::now());
    adapter.convert(*scan.obs, image, info);
    perception.run(image, result);
    vs::ScanOutputOptions so;
    so.label = "OBSTACLE_SCAN";
    so.groundZ = perception.params().obstacles.groundZ;
    scans.push_back(vs::toRangeScan(image, result.obstacles, so));
    poses.emplace_back(robot.x(), robot.y(), 0, robot.yaw(), 0, 0);
  }

  const double res = 0.1, maxRange = 20.0;
  // Anchor: MRPT's grid, every scan inserted (MRPT's default update certainties; rays without
  // an obstacle clear space as MRPT does by default).
  og::GridOptions anchorOptions;
  anchorOptions.resolution = res;
  anchorOptions.insertion.maxDistanceInsertion = static_cast<float>(maxRange);
  std::vector<double> anchorTimes;
  std::shared_ptr<mrpt::maps::COccupancyGridMap2D> anchorGrid;
  std::size_t anchorInserted = 0;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = cpuSeconds();
    og::GridBuilder builder(anchorOptions);
    for (std::size_t k = 0; k < scans.size(); ++k) builder.insert(k, *scans[k], poses[k]);
    anchorGrid = builder.result();
    anchorTimes.push_back(cpuSeconds() - t0);
    anchorInserted = builder.stats().inserted;
  }

  // Ours: the nodes as the plugin keeps them, the grid built from all of them.
  cm::ColoredMap map;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    cm::NodeScans n;
    n.frame = k;
    n.hasPose = true;
    n.pose = cm::Pose(poses[k].x(), poses[k].y(), poses[k].yaw());
    n.hasObstacleScan = true;
    cm::obstacleRaysInRobotFrame(*scans[k], n.obstacleOrigin, n.obstacleRays);
    map.add(std::move(n));
  }
  cm::GridParams params;
  params.resolution = res;
  params.maxRange = maxRange;
  std::vector<double> oursTimes, classifyTimes;
  std::shared_ptr<mrpt::maps::COccupancyGridMap2D> oursGrid;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = cpuSeconds();
    const cm::ObstacleGrid g = cm::buildObstacleGrid(map, params);
    const double t1 = cpuSeconds();
    oursGrid = cm::toOccupancyGrid(g);
    oursTimes.push_back(cpuSeconds() - t0);
    classifyTimes.push_back(t1 - t0);
  }

  using cm::scoring::score;
  const auto a = score(*anchorGrid, world, 0.15, world.robot.height);
  const auto o = score(*oursGrid, world, 0.15, world.robot.height);

  std::printf(
      "campus.world, %zu positions, %zu scans inserted by MRPT, resolution %.2f m, "
      "sweep range %.0f m, median of %d (thread CPU time)\n\n",
      positions.size(), anchorInserted, res, maxRange, repeats);
  std::printf("%-46s %14s %14s %10s\n", "", "MRPT grid", "colored_2d_map", "ours/MRPT");
  auto row = [](const char* what, double anchor, double ours, const char* fmt) {
    char a[32], b[32];
    std::snprintf(a, sizeof a, fmt, anchor);
    std::snprintf(b, sizeof b, fmt, ours);
    std::printf("%-46s %14s %14s %10.3f\n", what, a, b, anchor != 0 ? ours / anchor : 0.0);
  };
  row("build time, all scans (ms)", 1e3 * median(anchorTimes), 1e3 * median(oursTimes), "%.2f");
  std::printf("%-46s %14s %14.2f\n", "  of which counting and classifying (ms)", "",
              1e3 * median(classifyTimes));
  row("grid cells", static_cast<double>(anchorGrid->getSizeX()) * anchorGrid->getSizeY(),
      static_cast<double>(oursGrid->getSizeX()) * oursGrid->getSizeY(), "%.0f");
  row("obstacle cells", static_cast<double>(a.obstacle), static_cast<double>(o.obstacle), "%.0f");
  row("obstacle precision (true cell within 1)", a.precision(), o.precision(), "%.4f");
  row("obstacle precision (same cell)", a.precisionExact(), o.precisionExact(), "%.4f");
  row("recall of the visible true surface", a.recall(), o.recall(), "%.4f");
  row("drivable cells", static_cast<double>(a.drivable), static_cast<double>(o.drivable), "%.0f");
  row("drivable cells truly occupied (%)", a.drivable ? 100.0 * a.drivableOccupied / a.drivable : 0,
      o.drivable ? 100.0 * o.drivableOccupied / o.drivable : 0, "%.3f");
  row("... of them > 0.4 m from an obstacle cell", static_cast<double>(a.drivableOccupiedUnguarded),
      static_cast<double>(o.drivableOccupiedUnguarded), "%.0f");
  row("obstacle cells under canopies / cross bar", static_cast<double>(a.overheadObstacle),
      static_cast<double>(o.overheadObstacle), "%.0f");
  row("cells under canopies / cross bar swept", static_cast<double>(a.overheadSwept),
      static_cast<double>(o.overheadSwept), "%.0f");
  return 0;
}
