// The virtual landmark scan (urban paper, Sec. II.D): flat object points only, foot points,
// the most distant object per vertical raw scan, and the final filter.
#include "synthetic_scene.h"
#include "virtual_scans/landmark_filter.h"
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

Outcome perceive(const Scene& s, double noise = 0.01) {
  Outcome r;
  SensorConfig cfg;
  cfg.noiseSigma = noise;
  r.image = synth::renderImage(s, cfg, &r.labels);
  Perception p;  // the plugin's defaults
  p.run(r.image, r.result);
  return r;
}

/// Horizontal distance from the sensor axis to the plane x = x0 along column i.
double planeRange(const RangeImage& img, std::size_t i, double x0) {
  return x0 / std::cos(img.azimuth[i]);
}

TEST(LandmarkScan, SmallBoxInFrontOfAWallGivesTheWall) {
  Scene s;
  s.addBox({10.0, -6.0, 0.0}, {10.3, 6.0, 4.0}, synth::kWall);
  s.addBox({5.0, -0.6, 0.0}, {5.6, 0.6, 0.8}, synth::kBox);
  const Outcome r = perceive(s);
  const auto& scan = r.result.landmarksUnfiltered;
  std::size_t wallColumns = 0, boxColumns = 0;
  for (std::size_t i = 0; i < r.image.cols; ++i) {
    const double az = r.image.azimuth[i];
    const double wallY = std::fabs(std::tan(az)) * 10.0;  // where the column meets x = 10
    if (std::cos(az) < 0.1 || wallY > 6.5) {
      EXPECT_FALSE(scan.has(i)) << "column " << i << " sees no wall";
      continue;
    }
    if (wallY > 5.5) continue;  // the wall's end
    ++wallColumns;
    const bool behindBox = std::fabs(std::tan(az)) * 5.0 < 0.5;
    boxColumns += behindBox;
    ASSERT_TRUE(scan.has(i)) << "column " << i;
    EXPECT_EQ(r.labels[static_cast<std::size_t>(scan.pixel[i])], synth::kWall) << i;
    EXPECT_NEAR(scan.range[i], planeRange(r.image, i, 10.0), 0.05) << "column " << i;
  }
  EXPECT_GT(wallColumns, 50u);
  EXPECT_GE(boxColumns, 9u);
  // The box is a flat object too: it had foot points, which lost to the wall.
  EXPECT_GT(r.result.landmarkCounts.footPoints, r.result.landmarkCounts.points);
}

// The foot point is the lowest flat object point of the segment in the column, projected: a
// wall whose foot is hidden behind a low box still gives the wall's distance.
TEST(LandmarkScan, FootPointOfAPartlyHiddenWall) {
  Scene s;
  s.addBox({9.0, -3.0, 0.0}, {9.3, 3.0, 3.0}, synth::kWall);
  s.addBox({4.0, -4.0, 0.0}, {4.3, 4.0, 1.0}, synth::kBox);  // hides the wall up to ~1 m
  const Outcome r = perceive(s);
  const auto& scan = r.result.landmarksUnfiltered;
  std::size_t n = 0;
  for (std::size_t i = 0; i < r.image.cols; ++i) {
    const double az = r.image.azimuth[i];
    if (std::cos(az) < 0.2 || std::fabs(std::tan(az)) * 9.0 > 2.8) continue;
    ASSERT_TRUE(scan.has(i)) << i;
    const auto k = static_cast<std::size_t>(scan.pixel[i]);
    EXPECT_EQ(r.labels[k], synth::kWall);
    EXPECT_NEAR(scan.range[i], planeRange(r.image, i, 9.0), 0.05);
    EXPECT_GT(r.image.z[k], 0.9);  // the lowest visible wall point is above the box
    ++n;
  }
  EXPECT_GT(n, 25u);
}

TEST(LandmarkScan, GroundOnlyGivesNoLandmark) {
  const Outcome r = perceive(Scene{});
  EXPECT_EQ(r.result.landmarks.count(), 0u);
  EXPECT_EQ(r.result.landmarkCounts.candidates, 0u);
}

// A canopy of random scatterers (as sim_world builds tree tops) is rough: no landmark on it.
TEST(LandmarkScan, CanopyIsRoughNotLandmark) {
  Scene s;
  s.addScatter({6.0, 0.0, 3.5}, {2.5, 2.5, 1.5}, 1500, 0.05, 0.10, synth::kCanopy, 3);
  s.addScatter({-4.0, 4.0, 3.0}, {1.8, 1.8, 1.2}, 900, 0.05, 0.10, synth::kCanopy, 4);
  const Outcome r = perceive(s);
  std::size_t canopy = 0, canopyRough = 0;
  for (std::size_t k = 0; k < r.image.size(); ++k) {
    if (!r.image.valid(k) || r.labels[k] != synth::kCanopy) continue;
    ++canopy;
    canopyRough += r.result.segmentation.label[k] == kRough;
  }
  ASSERT_GT(canopy, 3000u);
  EXPECT_GT(canopyRough, canopy * 9 / 10);
  for (const VirtualScan* scan : {&r.result.landmarksUnfiltered, &r.result.landmarks})
    for (std::size_t i = 0; i < scan->range.size(); ++i)
      if (scan->has(i))
        ADD_FAILURE() << "landmark on class "
                      << int(r.labels[static_cast<std::size_t>(scan->pixel[i])]) << " in column "
                      << i;
}

// Bikes (tangles of thin tubes) in front of a wall: the wall is the landmark, no bike point.
TEST(LandmarkScan, BikesAreNotLandmarks) {
  Scene s;
  s.addBox({7.0, -6.0, 0.0}, {7.3, 6.0, 3.0}, synth::kWall);
  for (int b = 0; b < 4; ++b) s.addBike(5.5, -2.4 + 1.6 * b, 1.4, 20 + b);
  const Outcome r = perceive(s);
  std::size_t bikePoints = 0;
  for (std::size_t k = 0; k < r.image.size(); ++k) bikePoints += r.labels[k] == synth::kBike;
  ASSERT_GT(bikePoints, 150u);
  for (std::size_t i = 0; i < r.image.cols; ++i) {
    if (r.result.landmarks.has(i)) {
      EXPECT_EQ(r.labels[static_cast<std::size_t>(r.result.landmarks.pixel[i])], synth::kWall)
          << "column " << i;
    }
  }
}

// Step 4 on a hand-made scan: a lone point goes, so does every second point of a dense run.
TEST(LandmarkFilter, RemovesSeparatedAndDensePoints) {
  RangeImage img;
  img.resize(3, 20);
  img.setAzimuths(0.0, 0.01, false);  // 0.01 rad between rays
  // The filter works on the 3D points behind the rays: row 0 of column i at range r.
  auto put = [&](VirtualScan& scan, std::size_t i, float r) {
    const std::size_t k = img.index(i, 0);
    img.x[k] = r * std::cos(img.azimuth[i]);
    img.y[k] = r * std::sin(img.azimuth[i]);
    scan.range[i] = r;
    scan.pixel[i] = static_cast<std::int32_t>(k);
  };
  VirtualScan scan;
  scan.reset(20);
  for (std::size_t i = 0; i < 8; ++i) put(scan, i, 5.0f);  // a wall at 5 m: 5 cm apart
  put(scan, 15, 9.0f);                                     // a lone point
  LandmarkFilterParams p;                                  // 2 rays, 1 neighbour, 0.3 m, 5 %
  p.minSpacing = 0.09;
  const LandmarkFilterCounts c = filterLandmarkScan(img, p, scan);
  EXPECT_EQ(c.isolated, 1u);
  EXPECT_FALSE(scan.has(15));
  EXPECT_EQ(c.dense, 4u);  // 5 cm apart, 9 cm spacing: every second one is dropped
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(scan.has(i), i % 2 == 0) << i;
  // Its range-relative radius keeps far points that are farther apart than 0.3 m.
  VirtualScan far;
  far.reset(20);
  for (std::size_t i = 0; i < 3; ++i) put(far, i, 40.0f);  // 0.4 m apart, radius 2 m
  EXPECT_EQ(filterLandmarkScan(img, p, far).isolated, 0u);
}

}  // namespace
}  // namespace strata::virtual_scans
