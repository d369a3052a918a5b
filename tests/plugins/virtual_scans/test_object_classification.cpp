// Eq. (2) of the urban paper: object and ground points.
#include "synthetic_scene.h"
#include "virtual_scans/object_classification.h"

#include <gtest/gtest.h>

#include <random>

namespace strata::virtual_scans {
namespace {

using synth::Scene;
using synth::SensorConfig;

const ClassificationParams kParams{0.10, 0.5, 30.0 * M_PI / 180.0};

std::vector<std::uint8_t> classify(const RangeImage& img, const ClassificationParams& p = kParams) {
  std::vector<std::uint8_t> object;
  ClassificationWorkspace work;
  classifyObjects(img, p, object, work);
  return object;
}

TEST(ObjectClassification, GroundPlaneIsGround) {
  Scene s;
  SensorConfig cfg;
  cfg.noiseSigma = 0.01;
  const RangeImage img = synth::renderImage(s, cfg);
  const auto object = classify(img);
  std::size_t objects = 0;
  for (std::size_t k = 0; k < img.size(); ++k) objects += object[k];
  EXPECT_EQ(objects, 0u);
  EXPECT_GT(img.validCount(), 30000u);
}

// A gentle ramp (20 deg) is ground: two points of it are "above" each other only for slopes
// steeper than 90 deg - alpha.
TEST(ObjectClassification, RampIsGround) {
  Scene s;
  s.groundSlopeX = std::tan(20.0 * M_PI / 180.0);
  const RangeImage img = synth::renderImage(s, SensorConfig{});
  const auto object = classify(img);
  std::size_t objects = 0;
  for (std::size_t k = 0; k < img.size(); ++k) objects += object[k];
  EXPECT_EQ(objects, 0u);
}

// With the default alpha = 75 deg, ground steeper than 15 deg is an object, gentler is ground.
TEST(ObjectClassification, SlopeLimitIsNinetyMinusAlpha) {
  for (double deg : {10.0, 13.0, 17.0, 25.0}) {
    Scene s;
    s.groundSlopeX = std::tan(deg * M_PI / 180.0);
    const RangeImage img = synth::renderImage(s, SensorConfig{});
    const auto object = classify(img, ClassificationParams{});
    std::size_t objects = 0, ahead = 0;
    for (std::size_t k = 0; k < img.size(); ++k) {
      if (!img.valid(k) || img.x[k] < 2.0 || img.x[k] > 15.0 || std::fabs(img.y[k]) > 1.0) continue;
      ++ahead;  // uphill, where points are dense enough to lie H_min above one another
      objects += object[k];
    }
    ASSERT_GT(ahead, 100u) << deg;
    if (deg < 15.0)
      EXPECT_EQ(objects, 0u) << deg << " deg";
    else
      EXPECT_GT(objects, ahead / 2) << deg << " deg";
  }
}

// A wall standing on the ground: its points higher than H_min above its foot (plus the 5 cm
// between two beams at 6 m) are objects, its lowest H_min and the ground are ground.
TEST(ObjectClassification, WallOnGroundIsObjectAboveHMin) {
  Scene s;
  s.addBox({6.0, -4.0, 0.0}, {6.3, 4.0, 3.0}, synth::kWall);
  std::vector<std::uint8_t> labels;
  const RangeImage img = synth::renderImage(s, SensorConfig{}, &labels);
  const auto object = classify(img);
  std::size_t wallObjects = 0;
  for (std::size_t k = 0; k < img.size(); ++k) {
    if (!img.valid(k)) continue;
    if (labels[k] == synth::kGround) {
      EXPECT_EQ(object[k], 0) << "ground point at z " << img.z[k];
    } else if (img.z[k] <= kParams.hMin) {
      EXPECT_EQ(object[k], 0) << "wall point at z " << img.z[k];
    } else if (img.z[k] > kParams.hMin + 0.06) {
      EXPECT_EQ(object[k], 1) << "wall point at z " << img.z[k];
      ++wallObjects;
    }
  }
  EXPECT_GT(wallObjects, 2000u);
}

// The bucketed search is exact: it agrees with the pair-by-pair definition everywhere.
TEST(ObjectClassification, FastEqualsBruteForce) {
  SensorConfig cfg;
  cfg.noiseSigma = 0.01;
  const RangeImage img = synth::renderImage(synth::urbanScene(), cfg);
  for (const ClassificationParams& p :
       {kParams, ClassificationParams{0.05, 0.2, 10.0 * M_PI / 180.0},
        ClassificationParams{0.3, 2.0, 60.0 * M_PI / 180.0},
        ClassificationParams{0.15, 5.0, 45.0 * M_PI / 180.0}}) {
    std::vector<std::uint8_t> fast, slow;
    ClassificationWorkspace work;
    const std::size_t nFast = classifyObjects(img, p, fast, work);
    const std::size_t nSlow = classifyObjectsBruteForce(img, p, slow);
    EXPECT_EQ(nFast, nSlow);
    EXPECT_TRUE(fast == slow) << "H_min " << p.hMin << " R_max " << p.rMax;
    EXPECT_GT(nFast, 5000u);
  }
}

// Random point columns (no geometry at all) also agree, including far and negative heights.
TEST(ObjectClassification, FastEqualsBruteForceOnRandomColumns) {
  RangeImage img;
  img.resize(120, 50);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> ur(0.0f, 30.0f), uz(-2.0f, 6.0f), drop(0.0f, 1.0f);
  for (std::size_t k = 0; k < img.size(); ++k) {
    if (drop(rng) < 0.1f) continue;
    img.range[k] = 1.0f;
    img.radial[k] = ur(rng) * (drop(rng) < 0.5f ? 0.05f : 1.0f);
    img.z[k] = uz(rng);
  }
  std::vector<std::uint8_t> fast, slow;
  ClassificationWorkspace work;
  const ClassificationParams p{0.2, 1.5, 40.0 * M_PI / 180.0};
  classifyObjects(img, p, fast, work);
  classifyObjectsBruteForce(img, p, slow);
  EXPECT_TRUE(fast == slow);
}

// A far (corrupt) point once sized the bucket array (1e18 m: 5e17 buckets, std::bad_alloc on a
// uos scan with a value of 99999999999999999999 cm). Far buckets now share slots with near ones:
// still exact, in bounded memory.
TEST(ObjectClassification, FarPointsShareBucketsAndStayExact) {
  RangeImage img;
  img.resize(200, 40);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> ur(0.0f, 30.0f), uz(-2.0f, 6.0f), pick(0.0f, 1.0f);
  // 65539 slots of R_max = 1.5 m: r + 65539 * 1.5 m shares r's slot.
  const float wrap = 65539.0f * 1.5f;
  for (std::size_t k = 0; k < img.size(); ++k) {
    const float u = pick(rng);
    img.range[k] = 1.0f;
    img.radial[k] = u < 0.1f ? 1e18f : (u < 0.3f ? ur(rng) + wrap : ur(rng));
    img.z[k] = uz(rng);
  }
  std::vector<std::uint8_t> fast, slow;
  ClassificationWorkspace work;
  const ClassificationParams p{0.2, 1.5, 40.0 * M_PI / 180.0};
  const std::size_t n = classifyObjects(img, p, fast, work);
  classifyObjectsBruteForce(img, p, slow);
  EXPECT_TRUE(fast == slow);
  EXPECT_GT(n, 100u);
  EXPECT_LE(work.head.size(), 65539u);
}

// The three conditions of eq. (2) one by one on a two-point column.
TEST(ObjectClassification, EachConditionOfEquation2) {
  RangeImage img;
  img.resize(2, 1);
  img.range = {1.0f, 1.0f};
  auto isObject = [&](float r0, float z0, float r1, float z1) {
    img.radial = {r0, r1};
    img.z = {z0, z1};
    return classify(img)[1] == 1;
  };
  EXPECT_TRUE(isObject(5.0f, 0.0f, 5.0f, 0.2f));
  EXPECT_FALSE(isObject(5.0f, 0.0f, 5.0f, 0.1f));  // dz = H_min: not more than H_min
  EXPECT_FALSE(isObject(5.0f, 0.0f, 5.6f, 2.0f));  // |dr| = 0.6 >= R_max
  EXPECT_TRUE(isObject(5.0f, 0.0f, 5.45f, 2.0f));  // |dr| < R_max and < tan(alpha) dz
  EXPECT_FALSE(isObject(5.0f, 0.0f, 5.3f, 0.5f));  // |dr / dz| = 0.6 > tan 30 deg
  EXPECT_TRUE(isObject(5.0f, 0.0f, 4.75f, 0.5f));  // |dr / dz| = 0.5 < tan 30 deg
  EXPECT_FALSE(isObject(5.0f, 0.5f, 5.0f, 0.0f));  // the higher point comes first (k < j)
}

}  // namespace
}  // namespace strata::virtual_scans
