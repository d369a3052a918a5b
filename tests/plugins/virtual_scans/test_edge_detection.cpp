// Eq. (1) of the urban paper: the gradient continuity test, and vertical/horizontal edges on
// ray-cast range images with analytic answers.
#include "synthetic_scene.h"
#include "virtual_scans/edge_detection.h"

#include <gtest/gtest.h>

namespace strata::virtual_scans {
namespace {

using synth::Scene;
using synth::SensorConfig;

constexpr float kRel = 3.0f, kMin = 0.05f;

TEST(GradientContinuity, ConstantSlopeIsContinuous) {
  EXPECT_TRUE(gradientContinuous(10.0f, 10.5f, 11.0f, kRel, kMin));
  EXPECT_TRUE(gradientContinuous(11.0f, 10.5f, 10.0f, kRel, kMin));  // falling ranges too
  EXPECT_TRUE(gradientContinuous(10.0f, 10.2f, 10.7f, kRel, kMin));  // ratio 2.5 < 3
}

TEST(GradientContinuity, JumpIsAnEdge) {
  EXPECT_FALSE(gradientContinuous(10.0f, 10.2f, 14.0f, kRel, kMin));  // jump onto a far surface
  EXPECT_FALSE(gradientContinuous(10.0f, 10.2f, 10.9f, kRel, kMin));  // ratio 3.5 > 3
  EXPECT_FALSE(gradientContinuous(10.0f, 10.5f, 10.6f, kRel, kMin));  // ratio 0.2 < 1/3
}

TEST(GradientContinuity, NoiseTestUsesAbsoluteDifferences) {
  // Signed, eq. (1)'s second clause would accept any strongly falling pair (-0.1 < D_min and
  // -3 < D_min): a jump onto a nearer object. Read as |a|, |b| < D_min it is an edge.
  EXPECT_FALSE(gradientContinuous(10.1f, 10.0f, 7.0f, kRel, kMin));
  EXPECT_TRUE(gradientContinuous(10.0f, 10.03f, 10.01f, kRel, kMin));  // noise, sign change
  EXPECT_TRUE(gradientContinuous(10.0f, 10.0f, 10.0f, kRel, kMin));    // a = b = 0
}

TEST(GradientContinuity, SignChangeBeyondNoiseIsACrease) {
  EXPECT_FALSE(gradientContinuous(5.0f, 5.3f, 5.0f, kRel, kMin));  // range maximum: concave
  EXPECT_FALSE(gradientContinuous(5.3f, 5.0f, 5.3f, kRel, kMin));  // range minimum: convex
}

TEST(GradientContinuity, ZeroDenominator) {
  // a = 0: the ratio is infinite; only the noise clause can make the point continuous.
  EXPECT_FALSE(gradientContinuous(5.0f, 5.0f, 5.2f, kRel, kMin));
  EXPECT_TRUE(gradientContinuous(5.0f, 5.0f, 5.04f, kRel, kMin));
}

// A lone wall (no ground): inside it no point is an edge; its outline is.
TEST(EdgeDetection, FlatWallHasNoEdgesInside) {
  Scene s;
  s.hasGround = false;
  s.addBox({5.0, -3.0, 0.0}, {5.2, 3.0, 3.0}, synth::kWall);
  std::vector<std::uint8_t> labels;
  const RangeImage img = synth::renderImage(s, SensorConfig{}, &labels);
  std::vector<std::uint8_t> edges;
  const EdgeCounts c = detectEdges(img, EdgeParams{3.0, 0.05}, edges);
  std::size_t interior = 0, border = 0;
  for (std::size_t i = 1; i + 1 < img.cols; ++i)
    for (std::size_t j = 1; j + 1 < img.rows; ++j) {
      const std::size_t k = img.index(i, j);
      if (!img.valid(k)) continue;
      const bool inside = img.valid(k - 1) && img.valid(k + 1) && img.valid(k - img.rows) &&
                          img.valid(k + img.rows);
      if (inside) {
        ++interior;
        EXPECT_EQ(edges[k], 0) << "column " << i << " row " << j;
      } else {
        ++border;
        EXPECT_NE(edges[k], 0) << "border point without an edge, column " << i << " row " << j;
      }
    }
  EXPECT_GT(interior, 1500u);
  EXPECT_EQ(c.vertical + c.horizontal + c.both, border);
}

// With LMS-291-like noise (1 cm) a few interior points of the wall are edges (where the true
// range steps are near D_min the noise pushes the ratio past D_rel,max); they are isolated, and
// the dilation gives them back to the wall (test_segmentation.cpp).
TEST(EdgeDetection, NoisyWallHasFewInteriorEdges) {
  Scene s;
  s.hasGround = false;
  s.addBox({5.0, -3.0, 0.0}, {5.2, 3.0, 3.0}, synth::kWall);
  SensorConfig cfg;
  cfg.noiseSigma = 0.01;
  const RangeImage img = synth::renderImage(s, cfg);
  std::vector<std::uint8_t> edges;
  detectEdges(img, EdgeParams{3.0, 0.05}, edges);
  std::size_t interior = 0, interiorEdges = 0;
  for (std::size_t k = img.rows; k + img.rows < img.size(); ++k) {
    if (!img.valid(k) || !img.valid(k - 1) || !img.valid(k + 1) || !img.valid(k - img.rows) ||
        !img.valid(k + img.rows))
      continue;
    ++interior;
    interiorEdges += edges[k] != 0;
  }
  EXPECT_LT(static_cast<double>(interiorEdges), 0.08 * static_cast<double>(interior));
  EXPECT_GT(interior, 1500u);
}

// A box in front of a wall: across every box/wall boundary both sides carry the edge of that
// direction, and the inside of the box is edge-free.
TEST(EdgeDetection, JumpEdgesAroundABoxInFrontOfAWall) {
  Scene s;
  s.hasGround = false;
  s.addBox({8.0, -5.0, -1.0}, {8.3, 5.0, 4.0}, synth::kWall);
  s.addBox({4.0, -0.5, 0.5}, {4.5, 0.5, 1.5}, synth::kBox);
  std::vector<std::uint8_t> labels;
  const RangeImage img = synth::renderImage(s, SensorConfig{}, &labels);
  std::vector<std::uint8_t> edges;
  detectEdges(img, EdgeParams{3.0, 0.05}, edges);
  std::size_t horizontalPairs = 0, verticalPairs = 0, boxInterior = 0;
  for (std::size_t i = 0; i + 1 < img.cols; ++i)
    for (std::size_t j = 0; j + 1 < img.rows; ++j) {
      const std::size_t k = img.index(i, j), right = img.index(i + 1, j), up = k + 1;
      if (!img.valid(k)) continue;
      if (img.valid(right) && labels[k] != labels[right]) {
        ++horizontalPairs;
        EXPECT_TRUE(edges[k] & kHorizontalEdge);
        EXPECT_TRUE(edges[right] & kHorizontalEdge);
      }
      if (img.valid(up) && labels[k] != labels[up]) {
        ++verticalPairs;
        EXPECT_TRUE(edges[k] & kVerticalEdge);
        EXPECT_TRUE(edges[up] & kVerticalEdge);
      }
      if (labels[k] == synth::kBox && i > 0 && j > 0) {
        const std::size_t nb[4] = {k - 1, k + 1, k - img.rows, k + img.rows};
        bool inside = true;
        for (std::size_t q : nb) inside = inside && labels[q] == synth::kBox;
        if (inside) {
          ++boxInterior;
          EXPECT_EQ(edges[k], 0);
        }
      }
    }
  EXPECT_GT(horizontalPairs, 20u);
  EXPECT_GT(verticalPairs, 10u);
  EXPECT_GT(boxInterior, 50u);
}

// In a full turn the first and last columns are neighbours: no horizontal edge at the seam.
TEST(EdgeDetection, FullTurnWrapsAround) {
  Scene s;  // ground only
  const RangeImage img = synth::renderImage(s, SensorConfig{});
  ASSERT_TRUE(img.fullTurn);
  std::vector<std::uint8_t> edges;
  detectEdges(img, EdgeParams{3.0, 0.05}, edges);
  for (std::size_t j = 5; j < 60; ++j) {
    EXPECT_FALSE(edges[img.index(0, j)] & kHorizontalEdge) << j;
    EXPECT_FALSE(edges[img.index(img.cols - 1, j)] & kHorizontalEdge) << j;
  }
  RangeImage partial = img;
  partial.fullTurn = false;
  detectEdges(partial, EdgeParams{3.0, 0.05}, edges);
  EXPECT_TRUE(edges[partial.index(0, 10)] & kHorizontalEdge);
}

}  // namespace
}  // namespace strata::virtual_scans
