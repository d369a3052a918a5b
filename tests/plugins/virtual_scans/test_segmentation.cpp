// Flood fill, the dilation step and rough-surface points (urban paper, Sec. II.B).
#include "synthetic_scene.h"
#include "virtual_scans/edge_detection.h"
#include "virtual_scans/segmentation.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

namespace strata::virtual_scans {
namespace {

using synth::Scene;
using synth::SensorConfig;

Segmentation segment(const RangeImage& img, int passes, std::size_t minSize,
                     std::vector<std::uint8_t>* edgesOut = nullptr) {
  std::vector<std::uint8_t> edges;
  detectEdges(img, EdgeParams{3.0, 0.05}, edges);
  Segmentation seg;
  SegmentationWorkspace work;
  segmentImage(img, edges, SegmentationParams{passes, minSize}, seg, work);
  if (edgesOut) *edgesOut = edges;
  return seg;
}

Scene loneWall() {
  Scene s;
  s.hasGround = false;
  s.addBox({5.0, -3.0, 0.0}, {5.2, 3.0, 3.0}, synth::kWall);
  return s;
}

TEST(Segmentation, FlatWallIsOneSegment) {
  const RangeImage img = synth::renderImage(loneWall(), SensorConfig{});
  const std::size_t wall = img.validCount();
  // Two dilation passes: every point of the wall on one segment.
  const Segmentation two = segment(img, 2, 20);
  EXPECT_EQ(two.segments, 1u);
  EXPECT_EQ(two.flatPoints, wall);
  EXPECT_EQ(two.roughPoints, 0u);
  // One pass (the paper's single step): only border points with no non-edge 4-neighbour — the
  // corners of the wall's outline — stay rough.
  std::vector<std::uint8_t> edges;
  const Segmentation one = segment(img, 1, 20, &edges);
  EXPECT_EQ(one.segments, 1u);
  std::size_t corners = 0;
  for (std::size_t i = 0; i < img.cols; ++i)
    for (std::size_t j = 0; j < img.rows; ++j) {
      const std::size_t k = img.index(i, j);
      if (!img.valid(k)) continue;
      bool touchesInterior = false;
      const long nb[4] = {static_cast<long>(k) - 1, static_cast<long>(k) + 1,
                          static_cast<long>(k) - static_cast<long>(img.rows),
                          static_cast<long>(k + img.rows)};
      for (long q : nb)
        if (q >= 0 && q < static_cast<long>(img.size()) && img.valid(static_cast<std::size_t>(q)) &&
            edges[static_cast<std::size_t>(q)] == 0)
          touchesInterior = true;
      if (edges[k] != 0 && !touchesInterior) {
        ++corners;
        EXPECT_EQ(one.label[k], kRough);
      } else {
        EXPECT_EQ(one.label[k], 0) << "column " << i << " row " << j;
      }
    }
  EXPECT_LE(corners, 4u);
  EXPECT_EQ(one.roughPoints, corners);
}

// With 1 cm range noise the wall's scattered noise edges are absorbed by the dilation.
TEST(Segmentation, NoisyWallIsOneSegment) {
  synth::SensorConfig cfg;
  cfg.noiseSigma = 0.01;
  const RangeImage img = synth::renderImage(loneWall(), cfg);
  const Segmentation seg = segment(img, 1, 40);
  ASSERT_GE(seg.segments, 1u);
  std::uint32_t largest = 0;
  for (std::uint32_t n : seg.size) largest = std::max(largest, n);
  EXPECT_GE(largest, img.validCount() * 99 / 100);
}

TEST(Segmentation, BoxInFrontOfWallGivesTwoPureSegments) {
  Scene s;
  s.hasGround = false;
  s.addBox({8.0, -5.0, -1.0}, {8.3, 5.0, 4.0}, synth::kWall);
  s.addBox({4.0, -0.5, 0.5}, {4.5, 0.5, 1.5}, synth::kBox);
  std::vector<std::uint8_t> labels;
  const RangeImage img = synth::renderImage(s, SensorConfig{}, &labels);
  const Segmentation seg = segment(img, 2, 20);
  ASSERT_EQ(seg.segments, 2u);
  std::map<std::int32_t, std::set<std::uint8_t>> classesOf;
  std::map<std::uint8_t, std::size_t> onSegment, total;
  for (std::size_t k = 0; k < img.size(); ++k) {
    if (!img.valid(k)) continue;
    ++total[labels[k]];
    if (seg.label[k] >= 0) {
      classesOf[seg.label[k]].insert(labels[k]);
      ++onSegment[labels[k]];
    }
  }
  for (const auto& [id, classes] : classesOf) EXPECT_EQ(classes.size(), 1u) << "segment " << id;
  EXPECT_GE(onSegment[synth::kBox], total[synth::kBox] * 9 / 10);
  EXPECT_GE(onSegment[synth::kWall], total[synth::kWall] * 95 / 100);
}

// Hand-made 5 x 3 image: the dilation joins a border point touching one segment, leaves one
// between two segments rough, and min_segment_size dissolves small segments.
TEST(Segmentation, DilationRule) {
  RangeImage img;
  img.resize(5, 3);  // 5 rows, 3 columns
  for (std::size_t k = 0; k < img.size(); ++k) img.range[k] = 1.0f;
  img.setAzimuths(0, 0.1, false);
  std::vector<std::uint8_t> edges(img.size(), 0);
  // Column 1 is all edges: it separates column 0 from column 2.
  for (std::size_t j = 0; j < 5; ++j) edges[img.index(1, j)] = kHorizontalEdge;
  // Row 4 of column 0 is an edge too, touching only column 0's segment (below it).
  edges[img.index(0, 4)] = kVerticalEdge;
  Segmentation seg;
  SegmentationWorkspace work;
  segmentImage(img, edges, SegmentationParams{1, 1, 0.0}, seg, work);
  ASSERT_EQ(seg.segments, 2u);
  const std::int32_t left = seg.label[img.index(0, 0)], right = seg.label[img.index(2, 0)];
  EXPECT_NE(left, right);
  EXPECT_EQ(seg.label[img.index(0, 4)], left);  // joined its only segment
  for (std::size_t j = 0; j < 4; ++j)           // between two segments: rough
    EXPECT_EQ(seg.label[img.index(1, j)], kRough) << j;
  // (1, 4) sees (0, 4) still unlabelled (the pass is simultaneous) and (2, 4): it joins the
  // right segment.
  EXPECT_EQ(seg.label[img.index(1, 4)], right);
  EXPECT_EQ(seg.absorbedEdges, 2u);
  // The left segment has 5 points, the right one 6: a minimum of 6 dissolves the left one,
  // 7 both.
  segmentImage(img, edges, SegmentationParams{1, 6, 0.0}, seg, work);
  EXPECT_EQ(seg.segments, 1u);
  EXPECT_EQ(seg.label[img.index(0, 0)], kRough);
  segmentImage(img, edges, SegmentationParams{1, 7, 0.0}, seg, work);
  EXPECT_EQ(seg.segments, 0u);
  EXPECT_EQ(seg.roughPoints, img.size());
  EXPECT_EQ(seg.dissolved, 2u);
}

// A full-turn ground plane is one segment: the flood fill wraps from the last to the first
// column.
TEST(Segmentation, FullTurnGroundIsOneSegment) {
  Scene s;
  const RangeImage img = synth::renderImage(s, SensorConfig{});
  const Segmentation seg = segment(img, 1, 20);
  EXPECT_EQ(seg.segments, 1u);
  EXPECT_GE(seg.flatPoints, img.validCount() * 98 / 100);
}

// A canopy of random scatterers (leaves 5-10 cm, as sim_world builds them) is rough.
TEST(Segmentation, CanopyOfScatterersIsRough) {
  Scene s;
  s.hasGround = false;
  s.addScatter({6.0, 0.0, 3.0}, {2.5, 2.5, 1.5}, 1500, 0.05, 0.10, synth::kCanopy, 11);
  SensorConfig cfg;
  cfg.noiseSigma = 0.01;
  std::vector<std::uint8_t> labels;
  const RangeImage img = synth::renderImage(s, cfg, &labels);
  const Segmentation seg = segment(img, 1, 20);
  const std::size_t n = img.validCount();
  ASSERT_GT(n, 2000u);
  EXPECT_GT(seg.roughPoints, n * 9 / 10) << seg.segments << " segments";
}

}  // namespace
}  // namespace strata::virtual_scans
