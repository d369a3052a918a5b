// The urban 3D-laser system on the simulated campus (configs/urban_3dlaser_ompl.ini: the main
// job's pipeline with both A* and OMPL's RRT* on each planning problem), checked against the true
// 3D world: no planned path brings the robot's footprint cylinder (radius 0.40 m, height
// 1.25 m) into contact with a solid, the paths along the route's north side drive under the
// monument's cross bar (which the shortest route does), and the paths across the bike rack go
// around the bikes, under a rack tree's canopy.
#include "sim_world/occupancy.h"
#include "sim_world/scene.h"
#include "sim_world/world_parser.h"

#include "strata_test_support.h"

#include <strata/testing.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace strata::sim_world;
using Path = std::vector<std::pair<double, double>>;

namespace {

const std::string kRoot = STRATA_SOURCE_DIR;
const RobotDims kRobot{1.25, 0.40};  // campus.world's robot

Path readPathCsv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  Path p;
  while (std::getline(in, line)) {
    double x = 0, y = 0;
    char comma = 0;
    std::istringstream s(line);
    if (s >> x >> comma >> y) p.emplace_back(x, y);
  }
  return p;
}

double length(const Path& p) {
  double l = 0;
  for (std::size_t i = 1; i < p.size(); ++i)
    l += std::hypot(p[i].first - p[i - 1].first, p[i].second - p[i - 1].second);
  return l;
}

struct UrbanRun {
  fs::path dir;
  nlohmann::json json;
};

// One run of the shipped config for all tests of this file.
const UrbanRun& urbanRun() {
  static UrbanRun run = [] {
    UrbanRun r;
    r.dir = strata::testing::makeTempFolder("strata-urban");
    const auto res = strata::test::runStrata(
        "run " + strata::test::shellQuote(kRoot + "/configs/urban_3dlaser_ompl.ini") + " -o " +
        strata::test::shellQuote(r.dir.string()) + " --overwrite");
    if (res.exitCode != 0) throw std::runtime_error("strata run failed: " + res.err);
    r.json = nlohmann::json::parse(strata::test::readFile((r.dir / "run.json").string()));
    return r;
  }();
  return run;
}

const Scene& campus() {
  static const Scene scene(loadWorld(kRoot + "/datasets/worlds/campus.world"));
  return scene;
}

bool haveRawlog() {
  return fs::exists(kRoot + "/datasets/worlds/generated/campus_acquisition.rawlog.gz");
}

void checkMonumentPath(const UrbanRun& run, const std::string& name) {
  SCOPED_TRACE(name);
  ASSERT_EQ(run.json["plans"][name]["status"], "found");
  const Path path = readPathCsv(run.dir / name / "path.csv");
  ASSERT_GE(path.size(), 2u);  // A*: a dense spline; RRT*: a simplified polyline
  std::pair<double, double> where;
  EXPECT_FALSE(pathCollides(campus(), path, kRobot, 0.02, &where))
      << "collides at " << where.first << ", " << where.second;
  // It crosses x = 30 between the monument's posts (y 29.85 .. 32.15), under the cross bar.
  bool underBar = false;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const auto [x0, y0] = path[i - 1];
    const auto [x1, y1] = path[i];
    if ((x0 - 30) * (x1 - 30) <= 0) {
      const double y = x1 == x0 ? y0 : y0 + (y1 - y0) * (30 - x0) / (x1 - x0);
      underBar = underBar || (y > 29.85 && y < 32.15);
    }
  }
  EXPECT_TRUE(underBar) << "the path does not pass under the cross bar";
  // The straight line is the shortest route here: the path follows it closely.
  EXPECT_LT(length(path), 20.0 * 1.05);
}

void checkRackPath(const UrbanRun& run, const std::string& name) {
  SCOPED_TRACE(name);
  ASSERT_EQ(run.json["plans"][name]["status"], "found");
  const Path path = readPathCsv(run.dir / name / "path.csv");
  ASSERT_GE(path.size(), 2u);
  // The straight line runs through the parked bikes: the check is not vacuous.
  EXPECT_TRUE(pathCollides(campus(), {path.front(), path.back()}, kRobot, 0.02, nullptr));
  std::pair<double, double> where;
  EXPECT_FALSE(pathCollides(campus(), path, kRobot, 0.02, &where))
      << "collides at " << where.first << ", " << where.second;
  // Around the rack's west or east end, which lie under the rack trees' canopies.
  bool underCanopy = false;
  for (const auto& [x, y] : path)
    underCanopy =
        underCanopy || std::hypot(x - 23.5, y - 25) < 3.0 || std::hypot(x - 36.5, y - 25) < 2.8;
  EXPECT_TRUE(underCanopy);
}

// One test (one run of the pipeline, about 8 s) for every figure.
TEST(UrbanSystem, PathsAndTrajectoryAgainstTheTrueWorld) {
  if (!haveRawlog())
    GTEST_SKIP() << "the generated campus rawlog is absent (datasets/worlds/generate_rawlogs.sh)";
  const UrbanRun& run = urbanRun();
  for (const char* planner : {"astar_", "rrt_"}) {
    checkMonumentPath(run, std::string(planner) + "monument");
    checkRackPath(run, std::string(planner) + "rack");
  }

  // Issue figure: ATE <= 0.10 m RMS with odometry noise that alone drifts more than 1 m.
  EXPECT_LE(run.json["metrics"]["ground_truth"]["ate_m"]["rmse"].get<double>(), 0.10);
  const fs::path dir = strata::testing::makeTempFolder("strata-urban-odometry");
  strata::test::writeFile((dir / "odometry.ini").string(),
                          "[pipeline]\nsources = log\npose_source = odometry\n\n[log]\n"
                          "plugin = rawlog_source\nlabels = none\nfile = " +
                              kRoot + "/datasets/worlds/generated/campus_acquisition.rawlog.gz\n");
  const auto res = strata::test::runStrata("run " + (dir / "odometry.ini").string() + " -o " +
                                           (dir / "run").string());
  ASSERT_EQ(res.exitCode, 0) << res.err;
  const auto odo = nlohmann::json::parse(strata::test::readFile((dir / "run/run.json").string()));
  EXPECT_GT(odo["metrics"]["ground_truth"]["ate_m"]["max"].get<double>(), 1.0);
  fs::remove_all(dir);
  fs::remove_all(run.dir);
}

}  // namespace
