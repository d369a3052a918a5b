// The virtual obstacle scan (urban paper, Sec. II.E): the nearest object point lower than the
// robot over a linearly approximated ground.
#include "synthetic_scene.h"
#include "virtual_scans/obstacle_scan.h"
#include "virtual_scans/perception.h"

#include <gtest/gtest.h>

namespace strata::virtual_scans {
namespace {

using synth::Scene;
using synth::SensorConfig;

struct Outcome {
  RangeImage image;
  std::vector<std::uint8_t> labels;
  PerceptionResult result;
};

Outcome perceive(const Scene& s, PerceptionParams params = {}) {
  Outcome r;
  SensorConfig cfg;
  cfg.noiseSigma = 0.01;
  r.image = synth::renderImage(s, cfg, &r.labels);
  Perception p(params);
  p.run(r.image, r.result);
  return r;
}

/// Columns of `img` whose ray meets the plane x = x0 within |y| < yMax.
template <class F>
std::size_t forColumnsHitting(const RangeImage& img, double x0, double yMax, F f) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < img.cols; ++i) {
    const double az = img.azimuth[i];
    if (std::cos(az) < 0.1 || std::fabs(std::tan(az) * x0) >= yMax) continue;
    f(i, x0 / std::cos(az));
    ++n;
  }
  return n;
}

TEST(ObstacleScan, BoxBeforeAWallIsTheNearestObstacle) {
  Scene s;
  s.addBox({8.0, -5.0, 0.0}, {8.3, 5.0, 3.0}, synth::kWall);
  s.addBox({3.0, -1.0, 0.0}, {3.5, 1.0, 0.5}, synth::kBox);
  const Outcome r = perceive(s);
  const auto& scan = r.result.obstacles;
  const std::size_t n = forColumnsHitting(r.image, 3.0, 0.9, [&](std::size_t i, double range) {
    ASSERT_TRUE(scan.has(i)) << i;
    EXPECT_EQ(r.labels[static_cast<std::size_t>(scan.pixel[i])], synth::kBox);
    EXPECT_NEAR(scan.range[i], range, 0.05);
  });
  EXPECT_GE(n, 30u);
  forColumnsHitting(r.image, 8.0, 4.5, [&](std::size_t i, double range) {
    if (std::fabs(std::tan(r.image.azimuth[i]) * 3.0) < 1.1) return;  // behind the box
    ASSERT_TRUE(scan.has(i)) << i;
    EXPECT_NEAR(scan.range[i], range, 0.05);
  });
}

// A thin bar above the robot (1.8-2.0 m; robot 1.25 m) is not an obstacle: the wall behind is.
TEST(ObstacleScan, BarAboveRobotHeightIsNotAnObstacle) {
  Scene s;
  s.addBox({9.0, -5.0, 0.0}, {9.3, 5.0, 3.0}, synth::kWall);
  s.addBox({4.0, -3.0, 1.8}, {4.2, 3.0, 2.0}, synth::kBar);
  const Outcome r = perceive(s);
  std::size_t barPoints = 0, barObjects = 0;
  for (std::size_t k = 0; k < r.image.size(); ++k)
    if (r.image.valid(k) && r.labels[k] == synth::kBar) {
      ++barPoints;
      barObjects += r.result.object[k];
    }
  ASSERT_GT(barPoints, 100u);
  EXPECT_GT(barObjects, 0u);  // it is an object, only too high to hit the robot
  const auto& scan = r.result.obstacles;
  const std::size_t n = forColumnsHitting(r.image, 9.0, 2.9, [&](std::size_t i, double range) {
    ASSERT_TRUE(scan.has(i)) << i;
    EXPECT_EQ(r.labels[static_cast<std::size_t>(scan.pixel[i])], synth::kWall) << i;
    EXPECT_NEAR(scan.range[i], range, 0.05);
  });
  EXPECT_GT(n, 30u);
  // Lower the bar under the robot height and it is the obstacle.
  Scene low = s;
  low.boxes.back() = {{4.0, -3.0, 0.9}, {4.2, 3.0, 1.1}, synth::kBar};
  const Outcome rl = perceive(low);
  forColumnsHitting(rl.image, 4.0, 2.9, [&](std::size_t i, double) {
    ASSERT_TRUE(rl.result.obstacles.has(i)) << i;
    EXPECT_EQ(rl.labels[static_cast<std::size_t>(rl.result.obstacles.pixel[i])], synth::kBar);
  });
}

// A canopy whose lowest leaves are 2.3 m up is passed underneath: no obstacle point on it.
TEST(ObstacleScan, CanopyAboveRobotIsNotAnObstacle) {
  Scene s;
  s.addBox({10.0, -6.0, 0.0}, {10.3, 6.0, 3.0}, synth::kWall);
  s.addScatter({5.0, 0.0, 3.5}, {2.0, 2.0, 1.2}, 1200, 0.05, 0.10, synth::kCanopy, 8);
  const Outcome r = perceive(s);
  const auto& scan = r.result.obstacles;
  std::size_t wall = 0;
  for (std::size_t i = 0; i < scan.range.size(); ++i) {
    if (!scan.has(i)) continue;
    const auto cls = r.labels[static_cast<std::size_t>(scan.pixel[i])];
    EXPECT_NE(cls, synth::kCanopy) << "column " << i;
    wall += cls == synth::kWall;
  }
  EXPECT_GT(wall, 60u);
}

// On ground falling 4 deg away from the robot, a bar 1.4-1.6 m above the ground at 12 m is
// 0.6 m above the robot's foot: only the linear ground model keeps it out of the scan.
TEST(ObstacleScan, LinearGroundOnASlope) {
  Scene s;
  s.groundSlopeX = -0.07;
  const double gz = -0.07 * 12.0;
  s.addBox({12.0, -2.0, gz + 1.4}, {12.2, 2.0, gz + 1.6}, synth::kBar);
  s.addBox({8.0, 3.0, -0.56 - 0.1}, {8.4, 5.0, -0.56 + 0.5}, synth::kBox);  // low: an obstacle
  const Outcome r = perceive(s);
  const auto& scan = r.result.obstacles;
  std::size_t barColumns = 0;
  forColumnsHitting(r.image, 12.0, 1.9, [&](std::size_t i, double) {
    ++barColumns;
    EXPECT_FALSE(scan.has(i)) << "column " << i;
    ASSERT_GE(r.result.groundFar[i], 0);
    EXPECT_LT(r.image.z[static_cast<std::size_t>(r.result.groundFar[i])], -2.0);
  });
  EXPECT_GT(barColumns, 15u);
  std::size_t boxColumns = 0;
  for (std::size_t i = 0; i < scan.range.size(); ++i) {
    const double az = r.image.azimuth[i];
    if (std::cos(az) < 0.1) continue;
    const double y = std::tan(az) * 8.0;
    if (y < 3.1 || y > 4.9) continue;
    ++boxColumns;
    ASSERT_TRUE(scan.has(i)) << i;
    EXPECT_EQ(r.labels[static_cast<std::size_t>(scan.pixel[i])], synth::kBox);
  }
  EXPECT_GT(boxColumns, 5u);
}

// The far end of the ground line, both readings, on a hand-made column: ground out to 5 m, an
// object point 2 m up at 6 m (a canopy), and a lone point 2.5 m up at 8 m that eq. (2) left as
// ground (nothing below it within R_max).
TEST(ObstacleScan, ChainedAndFarthestGroundPoint) {
  RangeImage img;
  img.resize(7, 1);
  img.setAzimuths(0, 0.01, false);
  const float r[7] = {1, 2, 3, 4, 5, 6, 8}, z[7] = {0, 0, 0, 0, 0, 2.0f, 2.5f};
  for (std::size_t j = 0; j < 7; ++j) {
    img.range[j] = 1.0f;
    img.radial[j] = r[j];
    img.z[j] = z[j];
  }
  std::vector<std::uint8_t> object = {0, 0, 0, 0, 0, 1, 0};
  ObstacleParams p;
  VirtualScan scan;
  std::vector<std::int32_t> far;
  p.farPoint = GroundFarPoint::Chained;
  extractObstacles(img, object, p, scan, &far);
  EXPECT_EQ(far[0], 4);       // (5 m, 0): the lone point does not chain to the ground
  EXPECT_FALSE(scan.has(0));  // 2 m over the ground: above the robot
  p.farPoint = GroundFarPoint::Farthest;
  extractObstacles(img, object, p, scan, &far);
  EXPECT_EQ(far[0], 6);      // the paper as written: the lone point tilts the ground line...
  EXPECT_TRUE(scan.has(0));  // ... and the canopy point becomes an obstacle
  EXPECT_FLOAT_EQ(scan.range[0], 6.0f);
}

}  // namespace
}  // namespace strata::virtual_scans
