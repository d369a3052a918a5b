// Unit tests of the layered contours core (eqs. 3-9, layer maps, initial segments) and of the
// plugin glue through the harness, on small synthetic worlds with known answers.
#include "layered_contours/active_contour.h"
#include "layered_contours/contours.h"
#include "layered_contours/initial_segments.h"
#include "layered_contours/layers.h"
#include "layered_contours/plugin.h"

#include <strata/errors.h>
#include <strata/products.h>
#include <strata/testing.h>

#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/math/TPolygon3D.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

using namespace strata::layered_contours;
namespace fs = std::filesystem;

namespace {

/// A straight corridor along +x: free for |y| < 1 (LRF), walls at |y| >= 1 seen by the LRF;
/// in layers 1-3 a "table" edge protrudes on the left side to y = 0.7 over x in [2, 8), and the
/// walls at |y| in [1, 1.1) carry voxels in every layer.
struct Corridor {
  mrpt::maps::COccupancyGridMap2D grid;
  std::vector<Point3> voxels;
  std::vector<Pose2> route;
  double tableEdge = 0.7;
};

Corridor makeCorridor(bool withTable = true) {
  Corridor c;
  const double cell = 0.05;
  c.grid.setSize(-1, 11, -2, 2, cell, 0.5f);
  for (unsigned iy = 0; iy < c.grid.getSizeY(); ++iy)
    for (unsigned ix = 0; ix < c.grid.getSizeX(); ++ix) {
      const double y = c.grid.idx2y(iy), x = c.grid.idx2x(ix);
      if (x < -0.5 || x > 10.5) continue;
      const double ay = std::abs(y);
      if (ay < 1.0)
        c.grid.setCell(ix, iy, 0.95f);  // free
      else if (ay < 1.1)
        c.grid.setCell(ix, iy, 0.05f);  // wall
    }
  // The walls' voxels run the grid's whole length, so their far sides are closed off.
  for (double x = -0.975; x < 11; x += cell)
    for (double z = 0.625; z < 1.6; z += cell) {
      for (double y : {1.025, 1.075, -1.025, -1.075}) c.voxels.push_back(Point3{x, y, z});
      // the table top and its edge, layer 1 only (0.60-0.85)
      if (withTable && x >= 2 && x < 8 && z < 0.85)
        for (double y = c.tableEdge + 0.025; y < 1.0; y += cell)
          c.voxels.push_back(Point3{x, y, z});
    }
  for (double x = 0; x <= 10.0 + 1e-9; x += 0.25) c.route.push_back(Pose2{x, 0, 0});
  return c;
}

std::vector<Point2> positionsOf(const std::vector<Pose2>& route) {
  std::vector<Point2> out;
  for (const auto& p : route) out.push_back(Point2{p.x, p.y});
  return out;
}

double meanAbsY(const Chains& chains, const Raster& r, int side, double expected, double x0,
                double x1) {
  double sum = 0;
  int n = 0;
  for (const auto& ch : chains)
    for (const auto& p : ch) {
      const Point2 w = toWorld(r, p);
      if ((side > 0) != (w.y > 0) || w.x < x0 || w.x >= x1) continue;
      sum += std::abs(std::abs(w.y) - expected);
      ++n;
    }
  return n ? sum / n : std::numeric_limits<double>::infinity();
}

}  // namespace

TEST(LayeredContoursEnergy, InternalEnergyEqs4To6) {
  const cv::Point2d p(0, 0), c(3, 4), n(6, 0);
  // eq. 4: 5 + 5; eq. 5: ||(3,-4) - (3,4)|| = 8; eq. 6 with k = 5: 0 + 0.
  EXPECT_NEAR(internalEnergy(c, &p, &n, 5.0), 18.0, 1e-12);
  // k = 2: eq. 6 adds |5 - 2| twice.
  EXPECT_NEAR(internalEnergy(c, &p, &n, 2.0), 24.0, 1e-12);
  // A chain end: eq. 4 and eq. 6 with its one neighbour, no eq. 5.
  EXPECT_NEAR(internalEnergy(c, &p, nullptr, 2.0), 5.0 + 3.0, 1e-12);
  EXPECT_NEAR(internalEnergy(c, nullptr, nullptr, 2.0), 0.0, 1e-12);
}

TEST(LayeredContoursEnergy, BetweenEnergyEq8) {
  EXPECT_DOUBLE_EQ(betweenEnergy(0, 10, 100), -100);
  EXPECT_DOUBLE_EQ(betweenEnergy(4, 10, 100), -20);
  EXPECT_DOUBLE_EQ(betweenEnergy(9.99, 10, 100), -100 / 10.99);
  EXPECT_DOUBLE_EQ(betweenEnergy(10, 10, 100), 0);
  EXPECT_DOUBLE_EQ(betweenEnergy(std::numeric_limits<double>::infinity(), 10, 100), 0);
}

TEST(LayeredContoursEnergy, ExternalEnergyEq7IsMinusTheBlurredObstacleImage) {
  cv::Mat img(61, 61, CV_8U, cv::Scalar(0));
  img.at<unsigned char>(30, 30) = 1;
  const cv::Mat sum = externalEnergy(img, 4.0, GaussianScale::UnitSum);
  const cv::Mat peak = externalEnergy(img, 4.0, GaussianScale::UnitPeak);
  EXPECT_NEAR(sum.at<float>(30, 30), -1.0 / (2 * M_PI * 16), 2e-4);
  EXPECT_NEAR(peak.at<float>(30, 30), -1.0, 5e-3);
  EXPECT_NEAR(peak.at<float>(30, 34), -std::exp(-0.5), 5e-3);  // one sigma away
  EXPECT_NEAR(cv::sum(sum)[0], -1.0, 1e-3);
  // Farther than 4 sigma: nothing.
  EXPECT_EQ(sum.at<float>(30, 47), 0.0f);
}

TEST(LayeredContoursEnergy, FreeDistanceEq9) {
  cv::Mat free(21, 21, CV_8U, cv::Scalar(0));
  free(cv::Rect(5, 5, 11, 11)).setTo(1);
  const cv::Mat d = freeSpaceDistance(free);
  EXPECT_FLOAT_EQ(d.at<float>(0, 0), 0.0f);     // outside: 0
  EXPECT_NEAR(d.at<float>(5, 10), 1.0f, 1e-4);  // free cell on the edge: 1 pixel to the boundary
  EXPECT_NEAR(d.at<float>(10, 10), 6.0f, 1e-3);
}

TEST(LayeredContoursLayers, SmallClustersInFreeSpaceAreRemoved) {
  cv::Mat obstacle(20, 20, CV_8U, cv::Scalar(0));
  cv::Mat free(20, 20, CV_8U, cv::Scalar(1));
  free.col(19).setTo(0);
  obstacle(cv::Rect(2, 2, 2, 1)).setTo(1);   // 2 cells in free space: removed
  obstacle(cv::Rect(18, 5, 2, 1)).setTo(1);  // 2 cells touching non-free: kept
  obstacle(cv::Rect(8, 8, 3, 3)).setTo(1);   // 9 cells: kept
  std::size_t cells = 0;
  EXPECT_EQ(removeSmallClusters(obstacle, free, 4, cells), 1u);
  EXPECT_EQ(cells, 2u);
  EXPECT_EQ(cv::countNonZero(obstacle), 2 + 9);
  EXPECT_EQ(obstacle.at<unsigned char>(2, 2), 0);
}

// Only the obstacle cells a ray from a viewpoint meets first: a desk's front edge, not the pores
// behind it, and nothing beyond the range.
TEST(LayeredContoursLayers, VisibleObstaclesAreTheFirstCellsOnRaysFromTheViewpoints) {
  cv::Mat obstacle(40, 60, CV_8U, cv::Scalar(0));
  obstacle(cv::Rect(10, 20, 30, 6)).setTo(1);  // a desk top, rows 20-25
  obstacle(cv::Rect(15, 22, 4, 2)).setTo(0);   // a pore inside it
  obstacle(cv::Rect(55, 0, 3, 40)).setTo(1);   // a wall 35 cells east of the viewpoint
  const cv::Mat seen = visibleObstacles(obstacle, {cv::Point2d(20, 5)}, 30.0);
  for (int x = 12; x < 28; ++x) EXPECT_EQ(seen.at<unsigned char>(20, x), 1) << "front edge " << x;
  EXPECT_EQ(cv::countNonZero(seen.rowRange(21, 26)), 0);  // the pore's faces are hidden
  EXPECT_EQ(cv::countNonZero(seen.colRange(50, 60)), 0);  // the wall is out of range
  EXPECT_EQ(cv::countNonZero(seen & (obstacle == 0)), 0);
  // From inside an obstacle, or from no viewpoint, nothing is seen.
  EXPECT_EQ(cv::countNonZero(visibleObstacles(obstacle, {cv::Point2d(20, 22)}, 30.0)), 0);
  EXPECT_EQ(cv::countNonZero(visibleObstacles(obstacle, {}, 30.0)), 0);
}

TEST(LayeredContoursLayers, SmallHolesInObstaclesAreFilled) {
  cv::Mat obstacle(20, 20, CV_8U, cv::Scalar(0));
  obstacle(cv::Rect(2, 2, 10, 10)).setTo(1);
  obstacle.at<unsigned char>(5, 5) = 0;     // a pore: filled
  obstacle(cv::Rect(7, 7, 3, 3)).setTo(0);  // a 9-cell hole: kept
  EXPECT_EQ(fillSmallHoles(obstacle, 4), 1u);
  EXPECT_EQ(obstacle.at<unsigned char>(5, 5), 1);
  EXPECT_EQ(obstacle.at<unsigned char>(8, 8), 0);
  EXPECT_EQ(cv::countNonZero(obstacle), 100 - 9);
}

TEST(LayeredContoursLayers, VoxelsAreBinnedIntoTheirHeightBand) {
  Corridor c = makeCorridor();
  c.voxels.push_back(Point3{5.0, 0.0, 0.3});     // below layer 1: not binned
  c.voxels.push_back(Point3{5.0, 0.0, 1.7});     // above layer 3
  c.voxels.push_back(Point3{50.0, 0.0, 1.0});    // outside the grid
  c.voxels.push_back(Point3{1e30, -1e30, 1.0});  // far outside: no integer overflow
  const LayerMaps m = buildLayerMaps(c.grid, c.voxels, LayerOptions(), positionsOf(c.route));
  EXPECT_EQ(m.voxelsOutside, 4u);
  EXPECT_EQ(m.raster.nx, 240);
  EXPECT_EQ(m.raster.ny, 80);
  // Layer 1 has the table, layers 2 and 3 only the walls.
  const int tableRow = m.raster.row(0.8), tableCol = m.raster.col(5.0);
  EXPECT_EQ(m.obstacle[1].at<unsigned char>(tableRow, tableCol), 1);
  EXPECT_EQ(m.obstacle[2].at<unsigned char>(tableRow, tableCol), 0);
  EXPECT_EQ(m.counts[1].at<int>(tableRow, tableCol), 5);  // 0.625 .. 0.825: five voxels
  EXPECT_EQ(m.counts[3].at<int>(m.raster.row(1.03), tableCol), 8);
  // The combined free space stops at the table; layer 0's only at the wall.
  EXPECT_EQ(m.freeSpace.at<unsigned char>(tableRow, tableCol), 0);
  EXPECT_EQ(m.lrfFree.at<unsigned char>(tableRow, tableCol), 1);
}

TEST(LayeredContoursInitial, StartPointsAndSegmentsOfAbout75cmOnBothSides) {
  const Corridor c = makeCorridor(false);
  const LayerMaps m = buildLayerMaps(c.grid, c.voxels, LayerOptions(), positionsOf(c.route));
  const auto chains = detectInitialSegments(m.freeSpace, m.raster, c.route, InitialOptions());
  ASSERT_EQ(chains[0].side, +1);
  ASSERT_EQ(chains[1].side, -1);
  for (const auto& ch : chains) {
    ASSERT_GE(ch.points.size(), 12u);
    // The start point is beside the first position, on the wall cell.
    EXPECT_NEAR(ch.points.front().x, 0.025, 0.05);
    EXPECT_NEAR(ch.points.front().y, ch.side * 1.025, 1e-9);
    for (std::size_t i = 1; i < ch.points.size(); ++i) {
      const double len =
          std::hypot(ch.points[i].x - ch.points[i - 1].x, ch.points[i].y - ch.points[i - 1].y);
      EXPECT_GE(len, 0.75 / 2 - 1e-9);
      EXPECT_LT(len, 0.75 + 0.051) << "segment " << i;
      EXPECT_NEAR(ch.points[i].y, ch.side * 1.025, 1e-9);
    }
    EXPECT_NEAR(ch.points.back().x, 10.0, 0.4);  // the tail is searched at the end of the run
  }
  // Without the tail: segments end at position n - 1 of the last full interval (6 m of 9 m).
  InitialOptions noTail;
  noTail.searchTail = false;
  const auto cut = detectInitialSegments(m.freeSpace, m.raster, c.route, noTail);
  EXPECT_LE(cut[0].points.back().x, 6.0 + 1e-9);
  EXPECT_GE(cut[0].points.back().x, 6.0 - 0.75);
}

TEST(LayeredContoursInitial, NoBoundaryWithinReachGivesNoPoint) {
  const Corridor c = makeCorridor(false);
  const LayerMaps m = buildLayerMaps(c.grid, c.voxels, LayerOptions(), positionsOf(c.route));
  Point2 hit;
  EXPECT_TRUE(lateralBoundary(m.freeSpace, m.raster, Pose2{5, 0, 0}, +1, 3.0, hit));
  EXPECT_FALSE(lateralBoundary(m.freeSpace, m.raster, Pose2{5, 0, 0}, +1, 0.9, hit));
  EXPECT_THROW(detectInitialSegments(m.freeSpace, m.raster,
                                     {Pose2{0, 0, 0}, Pose2{std::nan(""), 0, 0}}, InitialOptions()),
               std::invalid_argument);
}

// An edge across open floor (two obstacles either side of a gap) ends the contour; edges along
// the boundary do not, however long.
TEST(LayeredContoursInitial, ChainsSplitWhereAnEdgeCrossesFreeSpace) {
  cv::Mat free(40, 60, CV_8U, cv::Scalar(1));
  free.row(0).setTo(0);  // a wall along the top row
  const cv::Mat d = freeSpaceDistance(free);
  const std::vector<cv::Point> chain = {{2, 1}, {20, 1}, {30, 35}, {45, 1}, {58, 1}};
  const auto pieces = splitAtFreeSpaceGaps(chain, d, 0.8, 2.0);
  // {20,1} -> {30,35} dips 34 rows into the room, as does {30,35} -> {45,1}; the lone {30,35}
  // is dropped.
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_EQ(pieces[0], (std::vector<cv::Point>{{2, 1}, {20, 1}}));
  EXPECT_EQ(pieces[1], (std::vector<cv::Point>{{45, 1}, {58, 1}}));
  EXPECT_EQ(splitAtFreeSpaceGaps(chain, d, 1.0, 2.0).size(), 1u);  // 1: never split
  // A shallow detour (mostly within the clearance) stays one contour.
  EXPECT_EQ(splitAtFreeSpaceGaps({{2, 1}, {20, 2}, {40, 1}}, d, 0.8, 2.0).size(), 1u);
}

TEST(LayeredContoursAcm, EachLayerSettlesOnItsOwnBoundary) {
  // All layers start from the combined boundary (the table edge at y = 0.7 on the left);
  // layer 0 (LRF) must move back to the wall at y = 1.0, layer 1 stay at the table edge and
  // layers 2 and 3 reach the wall behind the table (its voxels are layer 1 only).
  const Corridor c = makeCorridor();
  ContourOptions o;
  const ContourResult r = computeContours(c.grid, c.voxels, c.route, o);
  const Raster& ra = r.maps.raster;
  // Initial segments over the table: at its edge cells (centre 0.725).
  EXPECT_LT(meanAbsY(r.initial, ra, +1, 0.725, 3, 7), 0.01);
  EXPECT_LT(meanAbsY(r.final[0], ra, +1, 1.025, 3, 7), 0.03);
  EXPECT_LT(meanAbsY(r.final[1], ra, +1, 0.725, 3, 7), 0.03);
  EXPECT_LT(meanAbsY(r.final[2], ra, +1, 1.025, 3, 7), 0.03);
  EXPECT_LT(meanAbsY(r.final[3], ra, +1, 1.025, 3, 7), 0.03);
  // The right side has no table: every layer stays on the wall.
  for (int l = 0; l < kLayers; ++l)
    EXPECT_LT(meanAbsY(r.final[l], ra, -1, 1.025, 0, 10), 0.03) << "layer " << l;
  EXPECT_TRUE(r.stats.converged[0]);
  EXPECT_LT(r.energy[1], r.energy[0]);
}

TEST(LayeredContoursAcm, AGreedyRoundMovesAPointOneCellTowardsLowerEnergy) {
  const Corridor c = makeCorridor(false);
  LayerOptions lo;
  const LayerMaps m = buildLayerMaps(c.grid, c.voxels, lo, positionsOf(c.route));
  AcmOptions ao;
  ActiveContours acm(m, ao);
  // One lone control point 3 cells inside the free space below the left wall.
  const cv::Point start(m.raster.col(5.0), m.raster.row(1.025) - 3);
  acm.setAll({{start}});
  EXPECT_EQ(acm.round(ao.first), 4u);  // each layer's copy moves
  for (int l = 0; l < kLayers; ++l) {
    const cv::Point p = acm.layers()[l][0][0];
    EXPECT_EQ(p.y, start.y + 1) << "layer " << l;
    EXPECT_LE(std::abs(p.x - start.x), 1);
  }
  ActiveContours again(m, ao);
  again.setAll({{start}});
  ApplyOutcome out;
  again.apply(ao.first, &out);
  EXPECT_TRUE(out.converged);
  EXPECT_EQ(again.layers()[0][0][0].y, start.y + 3);  // on the wall cell
}

// --- the plugin, through the harness ---

namespace {

std::shared_ptr<mrpt::maps::CSimplePointsMap> pointsOf(const std::vector<Point3>& v) {
  auto m = std::make_shared<mrpt::maps::CSimplePointsMap>();
  for (const auto& p : v) m->insertPoint(p.x, p.y, p.z);
  return m;
}

strata::Frame frameAt(std::size_t i, const Pose2& p) {
  strata::Frame f;
  f.index = i;
  f.sourceRecord = "test#" + std::to_string(i);
  f.pose = mrpt::poses::CPose3D(p.x, p.y, 0, p.yaw, 0, 0);
  return f;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(LayeredContoursPlugin, PublishesQuadsAndWritesCsvAndPictures) {
  const Corridor c = makeCorridor();
  strata::Products products;
  products.put("voxels.obstacles", pointsOf(c.voxels), "voxels");
  products.put("grid.grid", std::make_shared<mrpt::maps::COccupancyGridMap2D>(c.grid), "grid");
  strata::testing::Harness<LayeredContoursMapper> h({}, &products, "contours");
  const auto decl = h.plugin().provides();
  ASSERT_EQ(decl.size(), 1u);
  EXPECT_EQ(decl[0].name, "contours.segments");
  EXPECT_EQ(h.plugin().needs().size(), 2u);
  strata::Trajectory t;
  for (std::size_t i = 0; i < c.route.size(); ++i) h.plugin().process(frameAt(i, c.route[i]), t);
  h.finish();
  const auto quads = products.get<std::vector<mrpt::math::TPolygon3D>>("contours.segments", "t");
  ASSERT_EQ(quads->size(), h.plugin().finalSegments().size());
  ASSERT_GT(quads->size(), 40u);
  for (const auto& q : *quads) {
    ASSERT_EQ(q.size(), 4u);
    EXPECT_DOUBLE_EQ(q[0].z, q[1].z);
    EXPECT_DOUBLE_EQ(q[2].z, q[3].z);
    EXPECT_GT(q[2].z, q[0].z);
  }
  EXPECT_DOUBLE_EQ(quads->front()[0].z, 0.0);  // layer 0 first, from the floor
  EXPECT_DOUBLE_EQ(quads->back()[2].z, 1.60);  // layer 3 last, up to 1.60 m
  const std::string csv = readFile(h.outputDir() + "/contours.csv");
  EXPECT_EQ(csv.rfind("stage,layer,chain,segment,x0,y0,x1,y1,z_min,z_max\n", 0), 0u);
  EXPECT_NE(csv.find("\ninitial,3,"), std::string::npos);
  EXPECT_NE(csv.find("\nfinal,0,"), std::string::npos);
  for (int l = 0; l < kLayers; ++l)
    EXPECT_GT(fs::file_size(h.outputDir() + "/contours_layer" + std::to_string(l) + ".png"), 1000u);
  const auto rep = h.plugin().report();
  EXPECT_EQ(rep.numbers.at("poses"), static_cast<double>(c.route.size()));
  EXPECT_EQ(h.log().entries().size(), 0u);  // computed at finalize(), inputs were there
  fs::remove_all(h.outputDir());
}

TEST(LayeredContoursPlugin, InputsPublishedAfterItsFinalizeAreUsedInSave) {
  const Corridor c = makeCorridor();
  strata::Products products;
  strata::testing::Harness<LayeredContoursMapper> h({{"basename", "lc"}}, &products, "contours");
  strata::Trajectory t;
  for (std::size_t i = 0; i < c.route.size(); ++i) h.plugin().process(frameAt(i, c.route[i]), t);
  h.plugin().finalize();
  EXPECT_EQ(h.plugin().result(), nullptr);
  products.put("voxels.obstacles", pointsOf(c.voxels), "voxels");
  products.put("grid.grid", std::make_shared<mrpt::maps::COccupancyGridMap2D>(c.grid), "grid");
  h.plugin().save();
  EXPECT_NE(h.plugin().result(), nullptr);
  EXPECT_TRUE(fs::exists(h.outputDir() + "/lc.csv"));
  EXPECT_TRUE(h.logged(strata::LogLevel::Warn, "contours computed in save()"));
  fs::remove_all(h.outputDir());
}

TEST(LayeredContoursPlugin, InputsPublishedAgainAfterItsFinalizeAreRecomputedInSave) {
  // A voxel mapper that publishes intermediate maps and comes later in the config: the
  // contours of finalize() are from the stale map; save() must use the final one.
  const Corridor c = makeCorridor(false);
  const Corridor withTable = makeCorridor(true);
  strata::Products products;
  products.put("voxels.obstacles", pointsOf(c.voxels), "voxels");
  products.put("grid.grid", std::make_shared<mrpt::maps::COccupancyGridMap2D>(c.grid), "grid");
  strata::testing::Harness<LayeredContoursMapper> h({}, &products, "contours");
  strata::Trajectory t;
  for (std::size_t i = 0; i < c.route.size(); ++i) h.plugin().process(frameAt(i, c.route[i]), t);
  h.plugin().finalize();
  const std::size_t before = h.plugin().result()->maps.voxels[1];
  products.put("voxels.obstacles", pointsOf(withTable.voxels), "voxels");
  h.plugin().save();
  EXPECT_GT(h.plugin().result()->maps.voxels[1], before);
  EXPECT_TRUE(h.logged(strata::LogLevel::Warn, "contours recomputed in save()"));
  const auto quads = products.get<std::vector<mrpt::math::TPolygon3D>>("contours.segments", "t");
  EXPECT_EQ(quads->size(), h.plugin().finalSegments().size());
  fs::remove_all(h.outputDir());
}

TEST(LayeredContoursPlugin, MissingProductIsAnErrorNamingIt) {
  strata::Products products;
  strata::testing::Harness<LayeredContoursMapper> h({{"grid", "lrf.map"}}, &products, "contours");
  h.plugin().finalize();
  try {
    h.plugin().save();
    FAIL() << "no error";
  } catch (const strata::Error& e) {
    EXPECT_NE(std::string(e.what()).find("voxels.obstacles"), std::string::npos) << e.what();
  }
  fs::remove_all(h.outputDir());
}

TEST(LayeredContoursPlugin, BadVoxelIsADataErrorNamingProductAndRecord) {
  Corridor c = makeCorridor();
  c.voxels.insert(c.voxels.begin() + 7, Point3{1.0, std::nan(""), 1.0});
  strata::Products products;
  products.put("voxels.obstacles", pointsOf(c.voxels), "voxels");
  products.put("grid.grid", std::make_shared<mrpt::maps::COccupancyGridMap2D>(c.grid), "grid");
  strata::testing::Harness<LayeredContoursMapper> h({}, &products, "contours");
  try {
    h.plugin().finalize();
    FAIL() << "no error";
  } catch (const strata::DataError& e) {
    EXPECT_EQ(e.record(), 7u);
    EXPECT_NE(e.source().find("voxels.obstacles"), std::string::npos);
  }
  strata::Trajectory t;
  strata::Frame f = frameAt(3, Pose2{std::nan(""), 0, 0});
  try {
    h.plugin().process(f, t);
    FAIL() << "no error";
  } catch (const strata::DataError& e) {
    EXPECT_EQ(e.record(), 3u);
    EXPECT_EQ(e.source(), "test#3");
  }
  fs::remove_all(h.outputDir());
}

TEST(LayeredContoursPlugin, InconsistentParametersAreConfigErrorsNamingTheKey) {
  auto keyOf = [](const std::map<std::string, std::string>& v) -> std::string {
    try {
      strata::testing::Harness<LayeredContoursMapper> h(v);
      fs::remove_all(h.outputDir());
    } catch (const strata::ConfigError& e) {
      return e.key();
    }
    return "";
  };
  EXPECT_EQ(keyOf({{"layer2_bottom", "0.5"}}), "layer2_bottom");
  EXPECT_EQ(keyOf({{"layer3_top", "1.1"}}), "layer3_top");
  EXPECT_EQ(keyOf({{"grid_free", "0.5"}, {"grid_occupied", "0.5"}}), "grid_free");
  EXPECT_EQ(keyOf({{"segment_length", "4"}}), "segment_length");
  EXPECT_EQ(keyOf({{"basename", "a/b"}}), "basename");
  EXPECT_EQ(keyOf({{"voxels", ""}}), "voxels");
  EXPECT_EQ(keyOf({{"sigma", "-1"}}), "sigma");                     // schema range
  EXPECT_EQ(keyOf({{"external_image", "all"}}), "external_image");  // schema choice
  EXPECT_EQ(keyOf({}), "");
}
