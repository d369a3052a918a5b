// The Colored 2D map of the simulated campus through the `strata` command (sim_robot's rotating
// laser -> virtual_scans -> colored_2d_map at the true poses, campus_colored_map.ini), scored
// against the world's true 2D occupancy (sim_world's occupancy.h):
// - obstacle cells vs. the cells whose column holds a solid between H_min (0.15 m, virtual_scans'
//   smallest obstacle) and the robot's height (1.25 m) above the ground: precision, recall;
// - no obstacle cell under the canopies or the monument's cross bar (solids only above the
//   robot), while the robot's rays did sweep those cells;
// - drivable cells that are truly occupied;
// - grid_astar plans on the published grid, checked collision-free against the true world;
// - with network_slam's poses (campus_colored_map_slam.ini): nodes on its final trajectory.
#include "campus_score.h"
#include "sim_world/occupancy.h"
#include "sim_world/route.h"
#include "sim_world/scene.h"
#include "sim_world/world_parser.h"

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/serialization/CArchive.h>

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace strata::sim_world;
using strata::colored_2d_map::scoring::print;
using strata::colored_2d_map::scoring::Score;
using strata::colored_2d_map::scoring::score;

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::pair<double, double>> readPoints(const fs::path& p) {
  std::vector<std::pair<double, double>> out;
  std::ifstream in(p);
  double x, y;
  while (in >> x >> y) out.push_back({x, y});
  return out;
}

struct RunResult {
  int exitCode = -1;
  fs::path dir, out;
  std::string log;
};

RunResult runCampus(const std::string& name, const std::string& config, const std::string& extra) {
  RunResult r;
  r.dir = fs::temp_directory_path() / ("strata-cmap-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(r.dir);
  fs::create_directories(r.dir);
  r.out = r.dir / "run";
  const std::string cmd = std::string(STRATA_CLI) + " run " + STRATA_SOURCE_DIR +
                          "/tests/plugins/colored_2d_map/" + config + " -o " + r.out.string() +
                          " " + extra + " > " + (r.dir / "log.txt").string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.log = readFile(r.dir / "log.txt");
  return r;
}

mrpt::maps::COccupancyGridMap2D loadGrid(const fs::path& p) {
  mrpt::maps::COccupancyGridMap2D g;
  mrpt::io::CFileGZInputStream in(p.string());
  mrpt::serialization::archiveFrom(in) >> g;
  return g;
}

}  // namespace

TEST(ColoredMapCampus, ObstacleCellsAgreeWithTheTrueLowOccupancy) {
  const World world = loadWorld(std::string(STRATA_SOURCE_DIR) + "/datasets/worlds/campus.world");
  // The whole route (63 positions, a few seconds): it passes under the south tree's canopy and
  // the monument's cross bar.
  const RunResult r = runCampus("gt", "campus_colored_map.ini", "");
  ASSERT_EQ(r.exitCode, 0) << r.log;
  const fs::path dir = r.out / "cmap";
  for (const char* f : {"landmarks.txt", "obstacles.txt", "nodes.txt", "colored_map.png",
                        "grid.gridmap.gz", "grid.png"})
    ASSERT_TRUE(fs::exists(dir / f)) << f;
  const auto grid = loadGrid(dir / "grid.gridmap.gz");
  EXPECT_NEAR(grid.getResolution(), 0.1, 1e-6);
  const Score s = score(grid, world, 0.15, world.robot.height);
  print("campus, true poses", s);

  EXPECT_GT(s.obstacle, 3000u);
  EXPECT_GT(s.precision(), 0.995);
  EXPECT_GT(s.precisionExact(), 0.9);
  EXPECT_GT(s.recall(), 0.9);
  // Drivable cells that hold a solid: measured 0.94 %, mostly the porous bikes and bushes (rays
  // pass between spokes and leaves) and the curbs (0.12 m high at their centre, more than
  // H_min above the sloped ground at one end); only 57 cells lie beyond the robot's radius
  // (0.4 m) from every obstacle cell: slivers of car sides seen at grazing incidence.
  EXPECT_LT(static_cast<double>(s.drivableOccupied), 0.015 * s.drivable);
  EXPECT_LT(s.drivableOccupiedUnguarded, 100u);
  // The canopies and the cross bar were in view and swept under, yet gave no obstacle cell.
  EXPECT_GT(s.overheadSwept, 1000u);
  EXPECT_EQ(s.overheadObstacle, 0u);

  // Fig. 8 left: the nodes are the route's positions; the cross bar is a landmark
  // ("the cross bar of the steel monument ... is used as a natural landmark", Sec. IV-A) but no
  // obstacle.
  const auto nodes = readPoints(dir / "nodes.txt");
  const Route* route = world.route("acquisition");
  ASSERT_TRUE(route);
  const auto positions = samplePositions(*route);
  ASSERT_EQ(nodes.size(), positions.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    EXPECT_NEAR(nodes[i].first, positions[i].x, 2e-3) << i;
    EXPECT_NEAR(nodes[i].second, positions[i].y, 2e-3) << i;
  }
  std::size_t crossbarLandmarks = 0, crossbarObstacles = 0;
  auto underCrossbar = [](double x, double y) {  // between the posts (y 29.85 .. 32.15)
    return std::abs(x - 30.0) < 0.15 && y > 29.95 && y < 32.05;
  };
  for (const auto& p : readPoints(dir / "landmarks.txt"))
    crossbarLandmarks += underCrossbar(p.first, p.second);
  for (const auto& p : readPoints(dir / "obstacles.txt"))
    crossbarObstacles += underCrossbar(p.first, p.second);
  std::printf("cross bar: %zu landmark points, %zu obstacle points\n", crossbarLandmarks,
              crossbarObstacles);
  EXPECT_GT(crossbarLandmarks, 0u);
  EXPECT_EQ(crossbarObstacles, 0u);

  // Fig. 8 right: grid_astar plans on the published grid (the host calls planners after the
  // mappers' finalize()); the paths pass under the cross bar and around the rack, and the true
  // world confirms that the robot's footprint cylinder touches nothing along them.
  const Scene scene(world);
  for (const char* planner : {"astar_monument", "astar_rack"}) {
    std::ifstream csv(r.out / planner / "path.csv");
    std::string line;
    std::getline(csv, line);  // header
    std::vector<std::pair<double, double>> path;
    for (double x, y; std::getline(csv, line);)
      if (std::sscanf(line.c_str(), "%lf,%lf", &x, &y) == 2) path.push_back({x, y});
    ASSERT_GT(path.size(), 10u) << planner;
    double length = 0;
    for (std::size_t i = 1; i < path.size(); ++i)
      length += std::hypot(path[i].first - path[i - 1].first, path[i].second - path[i - 1].second);
    std::pair<double, double> where;
    const bool collides = pathCollides(scene, path, world.robot, 0.05, &where);
    std::printf("%s: %zu points, %.2f m, %s\n", planner, path.size(), length,
                collides ? "collides" : "collision-free in the true world");
    EXPECT_FALSE(collides) << planner << " at " << where.first << ", " << where.second;
    if (std::string(planner) == "astar_monument")
      EXPECT_LT(length, 20.5);  // straight along y = 31, under the cross bar, between its posts
    else
      EXPECT_GT(length, 10.0);  // the rack (6.7 m straight) is not driven through
  }
  fs::remove_all(r.dir);
}

TEST(ColoredMapCampus, FollowsTheRevisedPosesOfNetworkSlam) {
  const World world = loadWorld(std::string(STRATA_SOURCE_DIR) + "/datasets/worlds/campus.world");
  // Positions 0..47 (the south and east sides and the cross bar, no loop closure): the
  // localizer's final network solution still revises every node.
  const RunResult r =
      runCampus("slam", "campus_colored_map_slam.ini", "--set sim.last_position=47");
  ASSERT_EQ(r.exitCode, 0) << r.log;
  const fs::path dir = r.out / "cmap";
  const auto grid = loadGrid(dir / "grid.gridmap.gz");
  const Score s = score(grid, world, 0.15, world.robot.height);
  print("campus, network_slam poses", s);
  const std::string json = readFile(r.out / "run.json");
  // The localizer revised the trajectory (at least in its finalize()) and the nodes followed.
  EXPECT_NE(json.find("\"revisions_followed\": "), std::string::npos);
  EXPECT_EQ(json.find("\"revisions_followed\": 0"), std::string::npos) << "no revision followed";
  const auto nodes = readPoints(dir / "nodes.txt");
  const auto positions = samplePositions(*world.route("acquisition"));
  ASSERT_EQ(nodes.size(), 48u);
  double worst = 0, sum2 = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const double e = std::hypot(nodes[i].first - positions[i].x, nodes[i].second - positions[i].y);
    worst = std::max(worst, e);
    sum2 += e * e;
  }
  std::printf("nodes vs. true positions: rmse %.3f m, max %.3f m\n", std::sqrt(sum2 / nodes.size()),
              worst);
  // The nodes sit at the localizer's final poses (its trajectory, revised in finalize()).
  std::ifstream tum(r.out / "trajectory.tum");
  std::size_t k = 0;
  for (std::string line; std::getline(tum, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    double t, x, y;
    ASSERT_TRUE(in >> t >> x >> y) << line;
    ASSERT_LT(k, nodes.size());
    EXPECT_NEAR(nodes[k].first, x, 1e-3) << k;
    EXPECT_NEAR(nodes[k].second, y, 1e-3) << k;
    ++k;
  }
  EXPECT_EQ(k, nodes.size());
  EXPECT_GT(s.precision(), 0.98);
  EXPECT_GT(s.recall(), 0.85);
  EXPECT_EQ(s.overheadObstacle, 0u);
  fs::remove_all(r.dir);
}
