// The figures for the perception on the simulated campus (datasets/worlds/campus.world,
// sim_world's rotating laser with 1 cm range noise, ground truth from its ray classes):
// - landmark scan: >= 95 % of its points on flat object surfaces (walls, doors, trunks, car
//   bodies, the monument and its cross bar, containers, benches, posts), none on bikes or the
//   ground and (see below) next to none on vegetation;
// - obstacle scan: >= 98 % of the ground-truth obstacle returns lower than the robot found, none
//   from the canopies or the cross bar above the robot.
#include "virtual_scans/perception.h"
#include "virtual_scans/scan_adapter.h"

#include "sim_world/classes.h"
#include "sim_world/rotating_laser.h"
#include "sim_world/route.h"
#include "sim_world/scene.h"
#include "sim_world/world_parser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

namespace strata::virtual_scans {
namespace {

namespace sw = strata::sim_world;

bool flatClass(sw::ClassId c) {
  switch (c) {
    case sw::kWall:
    case sw::kDoor:
    case sw::kTrunk:
    case sw::kCar:
    case sw::kMonument:
    case sw::kOverhang:
    case sw::kContainer:
    case sw::kFurniture:
    case sw::kPole:
    case sw::kCurb:
      return true;
    default:
      return false;
  }
}
bool forbiddenLandmark(sw::ClassId c) {
  return c == sw::kVegetation || c == sw::kBike || c == sw::kGround || c == sw::kNone;
}
bool clutterOrGround(sw::ClassId c) { return c == sw::kBike || c == sw::kGround || c == sw::kNone; }

struct CampusFigures {
  std::size_t frames = 0;
  std::size_t landmarks = 0, landmarksFlat = 0, landmarksForbidden = 0, landmarksClutter = 0;
  std::map<int, std::size_t> landmarkClasses;
  std::size_t gtObstacleColumns = 0, found = 0, nearer = 0, fartherOrMissing = 0;
  std::size_t obstacles = 0, obstaclesOverhead = 0;  // from canopies or the cross bar
  std::size_t obstaclesOnGround = 0, obstaclesWithoutTruth = 0;
  std::map<int, std::size_t> obstacleClasses, missedClasses;
};

class Campus : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string path = std::string(STRATA_WORLDS_DIR) + "/campus.world";
    scene_ = std::make_unique<sw::Scene>(sw::loadWorld(path));
  }
  static void TearDownTestSuite() { scene_.reset(); }
  static std::unique_ptr<sw::Scene> scene_;
};
std::unique_ptr<sw::Scene> Campus::scene_;

TEST_F(Campus, LandmarkAndObstacleScansAgainstGroundTruth) {
  const sw::World& world = scene_->world();
  const sw::Route* route = world.route("acquisition");
  ASSERT_NE(route, nullptr);
  const auto positions = sw::samplePositions(*route);
  ASSERT_GT(positions.size(), 20u);

  const sw::RotatingLaserConfig laser;  // the paper's scanner: 360 x 181, 1 cm noise
  const double robotHeight = world.robot.height;
  Perception perception;  // the plugin's default parameters
  ASSERT_DOUBLE_EQ(perception.params().obstacles.robotHeight, robotHeight);
  const double hMin = perception.params().classification.hMin;
  ScanAdapter adapter;
  RangeImage img;
  AdapterInfo info;
  PerceptionResult res;
  CampusFigures f;
  std::vector<double> trueHeight;
  for (std::size_t p = 0; p < positions.size(); ++p) {
    const auto& s = positions[p];
    const auto robot = sw::robotPoseOnGround(world, s.x, s.y, s.yaw);
    const sw::RotatingScan scan =
        sw::simulateRotatingScan(*scene_, robot, laser, 1000 + p, mrpt::Clock::now());
    adapter.convert(*scan.obs, img, info);
    ASSERT_FALSE(info.columnsReversed);
    ASSERT_FALSE(info.rowsFlipped);
    perception.run(img, res);
    ++f.frames;

    // True height over the ground of every return, from the world point.
    trueHeight.assign(img.size(), 0.0);
    for (std::size_t k = 0; k < img.size(); ++k) {
      if (!img.valid(k)) continue;
      double wx, wy, wz;
      robot.composePoint(img.x[k], img.y[k], img.z[k], wx, wy, wz);
      trueHeight[k] = wz - world.groundHeight(wx, wy);
    }
    auto classOf = [&](std::size_t k) {
      const std::size_t i = k / img.rows, j = k % img.rows;
      return scan.labels[j * img.cols + i];
    };

    for (std::size_t i = 0; i < img.cols; ++i) {
      if (res.landmarks.has(i)) {
        const auto c = classOf(static_cast<std::size_t>(res.landmarks.pixel[i]));
        ++f.landmarks;
        ++f.landmarkClasses[c];
        f.landmarksFlat += flatClass(c);
        f.landmarksForbidden += forbiddenLandmark(c);
        f.landmarksClutter += clutterOrGround(c);
      }
      if (res.obstacles.has(i)) {
        const auto k = static_cast<std::size_t>(res.obstacles.pixel[i]);
        const auto c = classOf(k);
        ++f.obstacles;
        ++f.obstacleClasses[c];
        // Canopies start at 1.7 m and the cross bar at 1.75 m; bushes end at 1.5 m.
        if ((c == sw::kVegetation && trueHeight[k] > 1.6) || c == sw::kOverhang)
          ++f.obstaclesOverhead;
        f.obstaclesOnGround += c == sw::kGround;
      }
      // Ground truth: the nearest return of an object rising more than H_min above the ground
      // and lower than the robot.
      std::int64_t gt = -1;
      for (std::size_t j = 0; j < img.rows; ++j) {
        const std::size_t k = img.index(i, j);
        if (!img.valid(k)) continue;
        const auto c = classOf(k);
        if (c == sw::kNone || c == sw::kGround) continue;
        if (!(trueHeight[k] > hMin && trueHeight[k] < robotHeight)) continue;
        if (gt < 0 || img.radial[k] < img.radial[static_cast<std::size_t>(gt)])
          gt = static_cast<std::int64_t>(k);
      }
      if (gt < 0) {
        f.obstaclesWithoutTruth += res.obstacles.has(i);
        continue;
      }
      ++f.gtObstacleColumns;
      const double rGt = img.radial[static_cast<std::size_t>(gt)];
      const double tol = std::max(0.15, 0.02 * rGt);
      if (res.obstacles.has(i) && std::fabs(res.obstacles.range[i] - rGt) <= tol) {
        ++f.found;
      } else if (res.obstacles.has(i) && res.obstacles.range[i] < rGt) {
        ++f.nearer;
      } else {
        ++f.fartherOrMissing;
        ++f.missedClasses[classOf(static_cast<std::size_t>(gt))];
      }
    }
  }

  const double landmarkFlat = static_cast<double>(f.landmarksFlat) / f.landmarks;
  const double obstacleFound = static_cast<double>(f.found) / f.gtObstacleColumns;
  std::printf("campus: %zu scans\n", f.frames);
  std::printf(
      "  landmark scan: %zu points, %.2f %% on flat object surfaces, %zu on vegetation, "
      "bikes or ground\n   by class:",
      f.landmarks, 100 * landmarkFlat, f.landmarksForbidden);
  for (auto [c, n] : f.landmarkClasses) std::printf(" %s=%zu", sw::className(c), n);
  std::printf(
      "\n  obstacle scan: %zu points; ground-truth obstacle columns %zu, found %.2f %% "
      "(nearer %zu, farther or missing %zu); %zu from canopies or the cross bar, %zu on "
      "the ground, %zu in columns without a true obstacle\n"
      "   by class:",
      f.obstacles, f.gtObstacleColumns, 100 * obstacleFound, f.nearer, f.fartherOrMissing,
      f.obstaclesOverhead, f.obstaclesOnGround, f.obstaclesWithoutTruth);
  for (auto [c, n] : f.obstacleClasses) std::printf(" %s=%zu", sw::className(c), n);
  std::printf("\n   missed by class:");
  for (auto [c, n] : f.missedClasses) std::printf(" %s=%zu", sw::className(c), n);
  std::printf("\n");
  RecordProperty("landmark_flat_percent", std::to_string(100 * landmarkFlat));
  RecordProperty("obstacle_found_percent", std::to_string(100 * obstacleFound));

  EXPECT_GT(f.landmarks, 200 * f.frames);
  EXPECT_GE(landmarkFlat, 0.95);
  EXPECT_EQ(f.landmarksClutter, 0u);  // none on bikes or the ground
  // Vegetation: a handful of leaf pixels in 17,600 points (0.02 %), where leaves touch a trunk
  // or branch within D_min and joined its segment, within 0.15 m of that trunk.
  EXPECT_LE(f.landmarksForbidden, f.landmarks / 2000);
  EXPECT_GE(obstacleFound, 0.98);
  EXPECT_EQ(f.obstaclesOverhead, 0u);
  EXPECT_EQ(f.obstaclesOnGround, 0u);
  // No phantom obstacles: no ray nearer than the true nearest low obstacle of its column, and
  // next to none where the column has no low obstacle at all.
  EXPECT_EQ(f.nearer, 0u);
  EXPECT_LE(f.obstaclesWithoutTruth, f.obstacles / 1000);
}

}  // namespace
}  // namespace strata::virtual_scans
