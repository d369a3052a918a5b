// Tests of the colored_2d_map core (node scans, absolute points, obstacle grid) and of its
// plugin glue, on synthetic scans at known poses whose cells are known by construction, and on
// a ray-cast room whose true walls are known analytically.
#include "colored_2d_map/plugin.h"

#include "colored_2d_map/colored_map.h"
#include "colored_2d_map/map_render.h"
#include "colored_2d_map/obstacle_grid.h"

#include <strata/errors.h>
#include <strata/frame.h>
#include <strata/products.h>
#include <strata/testing.h>

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/serialization/CArchive.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <set>
#include <sstream>
#include <typeindex>

using namespace strata::colored_2d_map;
using mrpt::obs::CObservation2DRangeScan;
using mrpt::poses::CPose3D;

namespace {

constexpr double kDeg = M_PI / 180.0;
using Values = std::map<std::string, std::string>;

// A scan of `ranges` (negative: invalid ray) spread over `aperture` (documented geometry).
CObservation2DRangeScan::Ptr makeScan(const std::string& label, const std::vector<float>& ranges,
                                      double aperture, const CPose3D& sensorPose) {
  auto s = CObservation2DRangeScan::Create();
  s->sensorLabel = label;
  s->aperture = static_cast<float>(aperture);
  s->rightToLeft = true;
  s->maxRange = 80;
  s->sensorPose = sensorPose;
  s->resizeScan(ranges.size());
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    s->setScanRange(i, ranges[i] < 0 ? 0.0f : ranges[i]);
    s->setScanRangeValidity(i, ranges[i] >= 0);
  }
  return s;
}

NodeScans nodeFrom(std::size_t frame, const Pose& pose, const CObservation2DRangeScan& obstacle) {
  NodeScans n;
  n.frame = frame;
  n.hasPose = true;
  n.pose = pose;
  n.hasObstacleScan = true;
  obstacleRaysInRobotFrame(obstacle, n.obstacleOrigin, n.obstacleRays);
  return n;
}

// The known scene: resolution 0.5 m, robot at (10.25, 5.25) heading north (90 deg), the
// obstacle scan's origin 0.5 m ahead of it, at (10.25, 5.75) = centre of cell (20, 11). Three
// rays over 180 deg: sensor -90 deg (map east) without obstacle, 0 deg (north) hitting at
// 3.0 m (10.25, 8.75) = cell (20, 17), +90 deg (west) hitting at 2.0 m (8.25, 5.75) = (16, 11).
const Pose kRobot(10.25, 5.25, 90 * kDeg);
CObservation2DRangeScan::Ptr knownObstacleScan() {
  return makeScan("OBSTACLE_SCAN", {-1.0f, 3.0f, 2.0f}, M_PI, CPose3D(0.5, 0, 0, 0, 0, 0));
}

GridParams knownParams() {
  GridParams p;
  p.resolution = 0.5;
  p.maxRange = 4.0;
  p.margin = 0.5;
  return p;
}

std::set<std::pair<int, int>> cellsOf(const ObstacleGrid& g, CellClass c) {
  std::set<std::pair<int, int>> out;
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx)
      if (g.at(cx, cy) == c) out.insert({cx + g.i0, cy + g.j0});  // absolute cell indices
  return out;
}

}  // namespace

TEST(TraverseCells, VisitsEveryCrossedCellInOrder) {
  std::vector<std::pair<int, int>> seen;
  auto rec = [&](int x, int y) {
    seen.push_back({x, y});
    return true;
  };
  EXPECT_EQ(traverseCells(0.5, 0.5, 3.5, 0.5, rec), 4u);
  EXPECT_EQ(seen, (std::vector<std::pair<int, int>>{{0, 0}, {1, 0}, {2, 0}, {3, 0}}));
  seen.clear();
  // Slope 1/4 from (0.5, 0.2): crosses y = 1 at x = 3.7.
  traverseCells(0.5, 0.2, 4.5, 1.2, rec);
  EXPECT_EQ(seen,
            (std::vector<std::pair<int, int>>{{0, 0}, {1, 0}, {2, 0}, {3, 0}, {3, 1}, {4, 1}}));
  seen.clear();
  traverseCells(2.5, 2.5, -0.5, 2.5, rec);  // negative direction, into negative cells
  EXPECT_EQ(seen, (std::vector<std::pair<int, int>>{{2, 2}, {1, 2}, {0, 2}, {-1, 2}}));
  seen.clear();
  traverseCells(1.3, 1.7, 1.6, 1.2, rec);  // within one cell
  EXPECT_EQ(seen.size(), 1u);
}

TEST(ScanConversion, PointsInTheRobotFrameFollowTheDocumentedRayGeometry) {
  // 5 rays over 180 deg at -90, -45, 0, 45, 90 deg; sensor 1 m ahead, turned by 90 deg.
  const auto s = makeScan("L", {1, -1, 2, std::numeric_limits<float>::quiet_NaN(), 3}, M_PI,
                          CPose3D(1, 0, 0.3, 90 * kDeg, 0, 0));
  s->setScanRangeValidity(3, true);  // a NaN flagged valid is rejected, not used
  ScanConversion st;
  const auto pts = scanPointsInRobotFrame(*s, &st);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_EQ(st.rays, 5u);
  EXPECT_EQ(st.valid, 3u);
  EXPECT_EQ(st.nonFinite, 1u);
  EXPECT_NEAR(pts[0].x, 2, 1e-6);  // sensor -90 deg = robot 0 deg: 1 m ahead of the sensor
  EXPECT_NEAR(pts[0].y, 0, 1e-6);
  EXPECT_NEAR(pts[1].x, 1, 1e-6);  // sensor 0 deg = robot +90 deg
  EXPECT_NEAR(pts[1].y, 2, 1e-6);
  EXPECT_NEAR(pts[2].x, -2, 1e-6);  // sensor +90 deg = robot 180 deg
  EXPECT_NEAR(pts[2].y, 0, 1e-6);

  const auto left = makeScan("L", {1, 1}, M_PI, CPose3D());
  left->rightToLeft = false;  // clockwise: the first ray is at +90 deg
  const auto lp = scanPointsInRobotFrame(*left);
  EXPECT_NEAR(lp[0].y, 1, 1e-6);
  EXPECT_NEAR(lp[1].y, -1, 1e-6);

  const auto bad = makeScan("L", {1}, 0, CPose3D(std::nan(""), 0, 0, 0, 0, 0));
  EXPECT_THROW(scanPointsInRobotFrame(*bad), std::invalid_argument);
  const auto wide = makeScan("L", {1, 1}, std::nan(""), CPose3D());
  EXPECT_THROW(scanPointsInRobotFrame(*wide), std::invalid_argument);
  wide->aperture = 7;
  Point o;
  std::vector<ObstacleRay> rays;
  EXPECT_THROW(obstacleRaysInRobotFrame(*wide, o, rays), std::invalid_argument);
}

TEST(ObstacleGrid, KnownRaysGiveKnownCells) {
  ColoredMap map;
  map.add(nodeFrom(0, kRobot, *knownObstacleScan()));
  const auto g = buildObstacleGrid(map, knownParams());
  EXPECT_EQ(cellsOf(g, CellClass::Obstacle), (std::set<std::pair<int, int>>{{20, 17}, {16, 11}}));
  std::set<std::pair<int, int>> drivable;
  for (int j = 11; j <= 16; ++j) drivable.insert({20, j});  // north ray, up to its hit cell
  for (int i = 17; i <= 19; ++i) drivable.insert({i, 11});  // west ray
  for (int i = 21; i <= 28; ++i) drivable.insert({i, 11});  // east ray, no hit: to 4 m
  EXPECT_EQ(cellsOf(g, CellClass::Drivable), drivable);
  EXPECT_EQ(g.obstacleCells, 2u);
  EXPECT_EQ(g.drivableCells, 17u);
  EXPECT_EQ(g.unknownCells, static_cast<std::size_t>(g.width * g.height) - 19);
  EXPECT_EQ(g.hitPoints, 2u);
  // Extent: x 8.25 .. 14.25, y 5.25 .. 8.75 plus the 0.5 m margin, in whole cells.
  EXPECT_DOUBLE_EQ(g.xMin(), 7.5);
  EXPECT_DOUBLE_EQ(g.xMax(), 15.0);
  EXPECT_DOUBLE_EQ(g.yMin(), 4.5);
  EXPECT_DOUBLE_EQ(g.yMax(), 9.5);
  EXPECT_EQ(g.hits[g.index(20 - g.i0, 17 - g.j0)], 1u);
  EXPECT_EQ(g.passes[g.index(20 - g.i0, 11 - g.j0)], 3u);  // every ray starts there
}

TEST(ObstacleGrid, RangeLimitNoHitSweepingAndMinimumCounts) {
  ColoredMap map;
  map.add(nodeFrom(0, kRobot, *knownObstacleScan()));
  GridParams p = knownParams();
  p.sweepWithoutHit = false;  // the east ray sweeps nothing
  auto g = buildObstacleGrid(map, p);
  EXPECT_EQ(g.drivableCells, 9u);
  EXPECT_EQ(g.at(21 - g.i0, 11 - g.j0), CellClass::Unknown);

  p = knownParams();
  p.maxRange = 2.0;  // the north hit at 3 m: swept to 2 m only, still an obstacle
  g = buildObstacleGrid(map, p);
  EXPECT_EQ(g.at(20 - g.i0, 15 - g.j0), CellClass::Drivable);
  EXPECT_EQ(g.at(20 - g.i0, 16 - g.j0), CellClass::Unknown);
  EXPECT_EQ(g.at(20 - g.i0, 17 - g.j0), CellClass::Obstacle);
  EXPECT_EQ(g.at(16 - g.i0, 11 - g.j0), CellClass::Obstacle);  // hit at exactly 2 m
  EXPECT_EQ(g.at(24 - g.i0, 11 - g.j0), CellClass::Drivable);  // east, 2 m
  EXPECT_EQ(g.at(25 - g.i0, 11 - g.j0), CellClass::Unknown);

  p = knownParams();
  p.minHits = 2;  // one hit is not enough; the hit cells were never swept: unknown
  g = buildObstacleGrid(map, p);
  EXPECT_EQ(g.obstacleCells, 0u);
  EXPECT_EQ(g.at(20 - g.i0, 17 - g.j0), CellClass::Unknown);
  // A second node 1 m west sees the north obstacle point again (same cell) -> obstacle.
  const Pose second(9.25, 5.25, 90 * kDeg);
  // From (9.25, 5.75): the point (10.25, 8.75) is at distance sqrt(1 + 9) and bearing
  // atan2(3, 1) in the map, i.e. -18.43 deg from the robot's heading.
  const double bearing = std::atan2(3.0, 1.0) - 90 * kDeg;
  const auto s2 = makeScan("OBSTACLE_SCAN", {static_cast<float>(std::sqrt(10.0))}, 0,
                           CPose3D(0.5, 0, 0, bearing, 0, 0));
  map.add(nodeFrom(1, second, *s2));
  g = buildObstacleGrid(map, p);
  EXPECT_EQ(cellsOf(g, CellClass::Obstacle), (std::set<std::pair<int, int>>{{20, 17}}));

  p = knownParams();
  p.minPasses = 2;  // only the origin cell has 2 passes or more (3)
  g = buildObstacleGrid(map, p);
  EXPECT_EQ(g.at(20 - g.i0, 11 - g.j0), CellClass::Drivable);
  EXPECT_EQ(g.at(21 - g.i0, 11 - g.j0), CellClass::Unknown);
}

TEST(ObstacleGrid, RevisedPosesMoveThePointsAndTheCells) {
  ColoredMap map;
  map.add(nodeFrom(3, kRobot, *knownObstacleScan()));
  EXPECT_FALSE(map.setPose(4, kRobot));  // no such node
  EXPECT_FALSE(map.setPose(3, kRobot));  // unchanged
  // Turned to face west: the north ray now points west, hitting (10.25 - 0.5 - 3, 5.25).
  EXPECT_TRUE(map.setPose(3, Pose(10.25, 5.25, 180 * kDeg)));
  const auto pts = map.obstaclePoints();
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_NEAR(pts[0].x, 6.75, 1e-6);
  EXPECT_NEAR(pts[0].y, 5.25, 1e-6);
  const auto g = buildObstacleGrid(map, knownParams());
  EXPECT_EQ(g.at(13 - g.i0, 10 - g.j0), CellClass::Obstacle);
  EXPECT_THROW(map.add(nodeFrom(2, kRobot, *knownObstacleScan())), std::invalid_argument);
}

TEST(ObstacleGrid, OccupancyGridCarriesTheClassesToTheGridPlanner) {
  ColoredMap map;
  map.add(nodeFrom(0, kRobot, *knownObstacleScan()));
  const auto g = buildObstacleGrid(map, knownParams());
  const auto occ = toOccupancyGrid(g);
  ASSERT_EQ(static_cast<int>(occ->getSizeX()), g.width);
  ASSERT_EQ(static_cast<int>(occ->getSizeY()), g.height);
  EXPECT_NEAR(occ->getXMin(), g.xMin(), 1e-5);
  EXPECT_NEAR(occ->getYMin(), g.yMin(), 1e-5);
  // grid_astar reads the product with its own thresholds (defaults 0.65 / 0.4).
  const auto cost = strata::grid::CostGrid::fromOccupancy(*occ, strata::grid::CostParams());
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx)
      ASSERT_EQ(cost.cellClass(cx, cy), g.at(cx, cy)) << cx << "," << cy;
  EXPECT_LT(occ->getPos(10.25f, 8.75f), 0.05f);          // obstacle: p(free) ~ 0
  EXPECT_GT(occ->getPos(10.25f, 6.75f), 0.95f);          // drivable
  EXPECT_NEAR(occ->getPos(12.25f, 8.75f), 0.5f, 0.01f);  // unknown
}

TEST(ObstacleGrid, LimitsAndEmptyMaps) {
  ColoredMap empty;
  const auto g = buildObstacleGrid(empty, knownParams());
  EXPECT_EQ(g.width, 1);
  EXPECT_EQ(g.unknownCells, 1u);
  GridParams p = knownParams();
  p.maxCells = 100;
  ColoredMap map;
  map.add(nodeFrom(0, kRobot, *knownObstacleScan()));
  EXPECT_THROW(buildObstacleGrid(map, p), std::length_error);
  p = knownParams();
  p.resolution = 0;
  EXPECT_THROW(buildObstacleGrid(map, p), std::invalid_argument);
}

// ---- a ray-cast room: precision and recall of the obstacle cells against the true walls ----

namespace {
struct Rect {
  double x0, y0, x1, y1;
};
// Distance from (ox, oy) along angle a to the first face of the room's walls or of the
// pillar (a solid box inside), or +inf.
double castRoom(const Rect& room, const Rect& pillar, double ox, double oy, double a) {
  const double dx = std::cos(a), dy = std::sin(a);
  double best = std::numeric_limits<double>::infinity();
  auto face = [&](bool vertical, double c, double lo, double hi) {
    const double d = vertical ? dx : dy;
    if (std::abs(d) < 1e-12) return;
    const double t = (c - (vertical ? ox : oy)) / d;
    const double u = vertical ? oy + t * dy : ox + t * dx;
    if (t > 1e-9 && u >= lo && u <= hi) best = std::min(best, t);
  };
  for (const Rect& r : {room, pillar}) {
    face(true, r.x0, r.y0, r.y1);
    face(true, r.x1, r.y0, r.y1);
    face(false, r.y0, r.x0, r.x1);
    face(false, r.y1, r.x0, r.x1);
  }
  return best;
}
}  // namespace

TEST(ObstacleGrid, RayCastRoomMatchesTheTrueWalls) {
  const Rect room{-4.93, -3.96, 5.07, 4.04}, pillar{0.52, 0.57, 1.48, 1.43};
  const double res = 0.1;
  ColoredMap map;
  std::size_t frame = 0;
  for (double x : {-3.0, -1.0, 2.5, 3.5})
    for (double y : {-2.5, 2.6}) {
      const Pose pose(x, y, 0.3 * frame);
      std::vector<float> ranges(360);
      for (int k = 0; k < 360; ++k) {
        // Ray k at -pi*359/360 + k deg (aperture 359 deg, as virtual_scans writes full turns).
        const double a = pose.phi - M_PI * 359.0 / 360.0 + k * kDeg;
        const double r = castRoom(room, pillar, x, y, a);
        ranges[k] = r <= 8.0 ? static_cast<float>(r) : -1.0f;  // beyond 8 m: no obstacle
      }
      map.add(nodeFrom(frame++, pose, *makeScan("OBSTACLE_SCAN", ranges, 359 * kDeg, CPose3D())));
    }
  GridParams p;
  p.resolution = res;
  p.maxRange = 8.0;
  const auto g = buildObstacleGrid(map, p);
  // True occupancy: the cells a wall face or the pillar's faces pass through.
  auto onFace = [&](int cx, int cy) {
    const double x0 = (cx + g.i0) * res, y0 = (cy + g.j0) * res, x1 = x0 + res, y1 = y0 + res;
    auto crosses = [](double c, double lo, double hi) { return c >= lo && c < hi; };
    for (const Rect& r : {room, pillar}) {
      const bool inY = y1 > r.y0 && y0 <= r.y1, inX = x1 > r.x0 && x0 <= r.x1;
      if ((crosses(r.x0, x0, x1) || crosses(r.x1, x0, x1)) && inY) return true;
      if ((crosses(r.y0, y0, y1) || crosses(r.y1, y0, y1)) && inX) return true;
    }
    return false;
  };
  auto strictlyInside = [&](double x, double y) {
    const bool inRoom = x > room.x0 && x < room.x1 && y > room.y0 && y < room.y1;
    const bool inPillar = x > pillar.x0 && x < pillar.x1 && y > pillar.y0 && y < pillar.y1;
    return inRoom && !inPillar;
  };
  std::size_t obstacle = 0, correct = 0, trueFaces = 0, found = 0, drivableWrong = 0;
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx) {
      const bool face = onFace(cx, cy);
      trueFaces += face;
      if (g.at(cx, cy) == CellClass::Obstacle) {
        ++obstacle;
        correct += face;
      }
      found += face && g.at(cx, cy) == CellClass::Obstacle;
      // A drivable cell must lie inside the free part of the room (its centre at least).
      if (g.at(cx, cy) == CellClass::Drivable &&
          !strictlyInside((cx + g.i0 + 0.5) * res, (cy + g.j0 + 0.5) * res))
        ++drivableWrong;
    }
  std::cout << "room: " << obstacle << " obstacle cells, " << correct << " on a true face; "
            << found << " of " << trueFaces << " face cells found; " << g.drivableCells
            << " drivable, " << drivableWrong << " of them outside the free space\n";
  ASSERT_GT(obstacle, 300u);
  // Exact ranges: every obstacle point lies on a face, so every obstacle cell is a face cell.
  EXPECT_EQ(correct, obstacle);
  // 8 views of the room: nearly every face cell is seen (the pillar's shadow hides a few).
  EXPECT_GT(static_cast<double>(found) / trueFaces, 0.9) << found << " / " << trueFaces;
  EXPECT_EQ(drivableWrong, 0u);
  EXPECT_GT(g.drivableCells, 0.8 * (10.0 * 8.0 - 0.96 * 0.86) / (res * res));
}

// ---- the plugin through the harness -------------------------------------------------------

namespace {
strata::Frame frameWith(std::size_t index, const CPose3D& pose, bool landmark = true) {
  strata::Frame f;
  f.index = index;
  f.sourceRecord = "test#" + std::to_string(index);
  f.pose = pose;
  auto obs = knownObstacleScan();
  f.observations.insert(obs);
  if (landmark)
    f.observations.insert(
        makeScan("LANDMARK_SCAN", {5.0f, 5.0f}, M_PI, CPose3D(0.5, 0, 0, 0, 0, 0)));
  return f;
}
CPose3D pose3(const Pose& p) { return CPose3D(p.x, p.y, 0, p.phi, 0, 0); }
}  // namespace

TEST(ColoredMapPlugin, PublishesAtTheFinalPosesAndWritesEveryFile) {
  strata::Products products;
  strata::testing::Harness<ColoredMapMapper> h({{"resolution", "0.5"}, {"max_range", "4"}},
                                               &products, "cmap");
  strata::Trajectory traj;
  // Frame 0 at kRobot, frame 1 without scans, frame 2 at kRobot moved 5 m east.
  for (std::size_t i = 0; i < 3; ++i) {
    const Pose p(kRobot.x + (i == 2 ? 5.0 : 0.0), kRobot.y, kRobot.phi);
    traj.append({i, {}, pose3(p), true});
    strata::Frame f = i == 1 ? strata::Frame() : frameWith(i, pose3(p));
    f.index = i;
    h.plugin().process(f, traj);
  }
  EXPECT_EQ(h.plugin().map().nodes().size(), 2u);
  EXPECT_EQ(products.find<mrpt::maps::COccupancyGridMap2D>("cmap.grid"), nullptr);
  // The localizer revises frame 2 back onto frame 0's pose (a loop closure), then a last
  // revision comes only with the final trajectory.
  traj.revise(2, pose3(kRobot));
  traj.bumpRevision();
  strata::Frame last;
  last.index = 3;
  h.plugin().process(last, traj);
  EXPECT_NEAR(h.plugin().map().nodes()[1].pose.x, kRobot.x, 1e-9);
  traj.revise(0, pose3(Pose(kRobot.x, kRobot.y, 180 * kDeg)));
  traj.bumpRevision();
  h.plugin().trajectoryFinal(traj);
  h.finish();

  const auto grid = products.get<mrpt::maps::COccupancyGridMap2D>("cmap.grid", "test");
  ASSERT_TRUE(grid);
  // Node 1 (frame 2) at kRobot: its north hit at (10.25, 8.75); node 0 turned west: its hit
  // at (6.75, 5.25).
  EXPECT_LT(grid->getPos(10.25f, 8.75f), 0.05f);
  EXPECT_LT(grid->getPos(6.75f, 5.25f), 0.05f);
  EXPECT_NEAR(grid->getPos(15.25f, 8.75f), 0.5f, 0.01f);  // nothing there any more
  const auto rep = h.plugin().report();
  EXPECT_EQ(rep.numbers.at("nodes"), 2.0);
  EXPECT_EQ(rep.numbers.at("frames_without_scans"), 2.0);
  EXPECT_EQ(rep.numbers.at("revisions_followed"), 2.0);
  EXPECT_EQ(rep.numbers.at("obstacle_points"), 4.0);
  EXPECT_EQ(rep.numbers.at("landmark_points"), 4.0);

  namespace fs = std::filesystem;
  const fs::path dir = h.outputDir();
  for (const char* f : {"landmarks.txt", "obstacles.txt", "nodes.txt", "colored_map.png",
                        "grid.gridmap.gz", "grid.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  std::ifstream nodes(dir / "nodes.txt");
  double x, y;
  nodes >> x >> y;
  EXPECT_NEAR(x, 10.25, 1e-3);
  EXPECT_NEAR(y, 5.25, 1e-3);
  std::ifstream lm(dir / "landmarks.txt");
  std::size_t lines = 0;
  for (std::string line; std::getline(lm, line);) {
    std::istringstream in(line);
    ASSERT_TRUE(in >> x >> y) << line;
    ++lines;
  }
  EXPECT_EQ(lines, 4u);
  // The saved grid is the published one.
  mrpt::maps::COccupancyGridMap2D loaded;
  mrpt::io::CFileGZInputStream in((dir / "grid.gridmap.gz").string());
  mrpt::serialization::archiveFrom(in) >> loaded;
  EXPECT_EQ(loaded.getSizeX(), grid->getSizeX());
  EXPECT_LT(loaded.getPos(10.25f, 8.75f), 0.05f);
  fs::remove_all(dir);
}

TEST(ColoredMapPlugin, PublishesDuringTheRunWhenAsked) {
  strata::Products products;
  strata::testing::Harness<ColoredMapMapper> h(
      {{"resolution", "0.5"}, {"max_range", "4"}, {"publish_every", "1"}}, &products, "cmap");
  strata::Trajectory traj;
  traj.append({0, {}, pose3(kRobot), true});
  h.plugin().process(frameWith(0, pose3(kRobot)), traj);
  const auto grid = products.find<mrpt::maps::COccupancyGridMap2D>("cmap.grid");
  ASSERT_TRUE(grid);
  EXPECT_LT(grid->getPos(10.25f, 8.75f), 0.05f);
  const auto first = products.find<strata::grid::CostGrid>("cmap.costgrid");
  ASSERT_TRUE(first);
  // A new cost grid at each publication: a planner may still hold the previous one.
  traj.append({1, {}, pose3(kRobot), true});
  h.plugin().process(frameWith(1, pose3(kRobot)), traj);
  EXPECT_NE(products.find<strata::grid::CostGrid>("cmap.costgrid"), first);
  EXPECT_EQ(first->width(), static_cast<int>(grid->getSizeX()));
  std::filesystem::remove_all(h.outputDir());
}

// The cost grid product is the published grid's classes, inflated with this instance's robot and
// zones, on the published grid's geometry: what a planner given the occupancy grid and the same
// cost keys builds for itself.
TEST(ColoredMapPlugin, PublishesItsCostGridWithItsRobotAndZones) {
  strata::Products products;
  strata::testing::Harness<ColoredMapMapper> h({{"resolution", "0.1"},
                                                {"max_range", "4"},
                                                {"robot_radius", "0.45"},
                                                {"avoid_zone", "0.2"},
                                                {"avoid_cost", "3"},
                                                {"unknown", "lethal"}},
                                               &products, "cmap");
  const auto provides = h.plugin().provides();
  ASSERT_EQ(provides.size(), 3u);
  EXPECT_EQ(provides[1].name, "cmap.costgrid");
  EXPECT_EQ(provides[1].type, std::type_index(typeid(strata::grid::CostGrid)));
  strata::Trajectory traj;
  traj.append({0, {}, pose3(kRobot), true});
  h.plugin().process(frameWith(0, pose3(kRobot)), traj);
  h.plugin().trajectoryFinal(traj);
  h.finish();

  const auto occupancy = products.get<mrpt::maps::COccupancyGridMap2D>("cmap.grid", "test");
  const auto cost = products.get<strata::grid::CostGrid>("cmap.costgrid", "test");
  EXPECT_EQ(cost->params().robotRadius, 0.45);
  EXPECT_EQ(cost->params().avoidWidth, 0.2);
  EXPECT_EQ(cost->params().avoidCost, 3.0);
  EXPECT_EQ(cost->params().unknown, strata::grid::UnknownPolicy::Lethal);
  const auto expected = strata::grid::CostGrid::fromOccupancy(*occupancy, cost->params());
  ASSERT_EQ(cost->width(), expected.width());
  ASSERT_EQ(cost->height(), expected.height());
  EXPECT_EQ(cost->xMin(), expected.xMin());
  EXPECT_EQ(cost->yMin(), expected.yMin());
  EXPECT_EQ(cost->resolution(), expected.resolution());
  std::size_t differing = 0;
  for (int cy = 0; cy < cost->height(); ++cy)
    for (int cx = 0; cx < cost->width(); ++cx)
      differing += cost->zone(cx, cy) != expected.zone(cx, cy) ||
                   cost->costFactor(cx, cy) != expected.costFactor(cx, cy);
  EXPECT_EQ(differing, 0u);
  EXPECT_GT(cost->count(strata::grid::Zone::Safe), 0u);
  EXPECT_GT(cost->count(strata::grid::Zone::UnknownLethal), 0u);
  const auto rep = h.plugin().report();
  EXPECT_EQ(rep.texts.at("cost_grid_product"), "cmap.costgrid");
  EXPECT_EQ(rep.numbers.at("cells_safe_zone"),
            static_cast<double>(cost->count(strata::grid::Zone::Safe)));
  std::filesystem::remove_all(h.outputDir());
}

TEST(ColoredMapPlugin, NodesWithoutAPoseJoinWhenTheTrajectoryGivesOne) {
  strata::Products products;
  strata::testing::Harness<ColoredMapMapper> h({{"resolution", "0.5"}, {"max_range", "4"}},
                                               &products, "cmap");
  strata::Trajectory traj;
  strata::Frame f = frameWith(0, pose3(kRobot));
  f.pose.reset();  // a localizer that gives this frame's pose only later
  h.plugin().process(f, traj);
  // A frame with the landmark scan alone is a node too.
  strata::Frame g;
  g.index = 1;
  g.pose = pose3(Pose(0, 0, 0));
  g.observations.insert(makeScan("LANDMARK_SCAN", {2.0f}, 0, CPose3D()));
  h.plugin().process(g, traj);
  ASSERT_EQ(h.plugin().map().nodes().size(), 2u);
  EXPECT_EQ(h.plugin().map().nodesWithPose(), 1u);
  EXPECT_EQ(h.plugin().report().numbers.at("nodes_with_pose"), 1.0);
  traj.append({0, {}, pose3(kRobot), true});
  traj.append({1, {}, pose3(Pose(0, 0, 0)), true});
  traj.bumpRevision();
  h.plugin().trajectoryFinal(traj);
  h.finish();
  EXPECT_EQ(h.plugin().map().nodesWithPose(), 2u);
  const auto grid = products.get<mrpt::maps::COccupancyGridMap2D>("cmap.grid", "test");
  EXPECT_LT(grid->getPos(10.25f, 8.75f), 0.05f);
  const auto lm = h.plugin().map().landmarkPoints();
  ASSERT_EQ(lm.size(), 3u);  // two of frame 0, one of frame 1
  EXPECT_NEAR(lm[2].x, 2.0, 1e-6);
  EXPECT_NEAR(lm[2].y, 0.0, 1e-6);
  std::filesystem::remove_all(h.outputDir());
}

// Frames without a scan of either label: the map and the grid are empty, which finalize() logs.
TEST(ColoredMapPlugin, FramesWithoutLabelledScansAreLogged) {
  strata::testing::Harness<ColoredMapMapper> h;
  strata::Trajectory traj;
  for (std::size_t i = 0; i < 3; ++i) {
    strata::Frame f = frameWith(i, pose3(kRobot), false);
    f.observations.clear();
    h.plugin().process(f, traj);
  }
  h.finish();
  EXPECT_TRUE(h.logged(strata::LogLevel::Warn, "the map and the grid are empty"));
  std::filesystem::remove_all(h.outputDir());
}

TEST(ColoredMapPlugin, BadInputIsADataErrorNamingTheRecord) {
  strata::testing::Harness<ColoredMapMapper> h;
  strata::Trajectory traj;
  strata::Frame f = frameWith(7, CPose3D(std::nan(""), 0, 0, 0, 0, 0));
  try {
    h.plugin().process(f, traj);
    FAIL() << "no error";
  } catch (const strata::DataError& e) {
    EXPECT_EQ(e.record(), 7u);
    EXPECT_NE(std::string(e.what()).find("test#7"), std::string::npos) << e.what();
  }
  strata::Frame g = frameWith(8, pose3(kRobot), false);
  g.observations.clear();
  g.observations.insert(makeScan("OBSTACLE_SCAN", {1}, 0, CPose3D(0, std::nan(""), 0, 0, 0, 0)));
  try {
    h.plugin().process(g, traj);
    FAIL() << "no error";
  } catch (const strata::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("OBSTACLE_SCAN"), std::string::npos) << e.what();
  }
  // A pose far off: the grid would be huge.
  strata::testing::Harness<ColoredMapMapper> small(Values{{"max_cells", "1000"}});
  EXPECT_THROW(small.plugin().process(frameWith(9, pose3(Pose(1e6, 0, 0))), traj),
               strata::DataError);
  std::filesystem::remove_all(h.outputDir());
  std::filesystem::remove_all(small.outputDir());
}

TEST(ColoredMapPlugin, ConfigErrors) {
  using H = strata::testing::Harness<ColoredMapMapper>;
  EXPECT_THROW(H(Values{{"landmark_label", "X"}, {"obstacle_label", "X"}}), strata::ConfigError);
  EXPECT_THROW(H(Values{{"product", ""}}), strata::ConfigError);
  EXPECT_THROW(H(Values{{"product", "costgrid"}}), strata::ConfigError);
  EXPECT_THROW(H(Values{{"resolution", "0"}}), strata::ConfigError);
  EXPECT_THROW(H(Values{{"min_hits", "0"}}), strata::ConfigError);
  EXPECT_THROW(H(Values{{"no_such_key", "1"}}), strata::ConfigError);
}

TEST(ColoredMapImage, PointsLandWhereTheyShould) {
  ColoredMapImageOptions o;
  o.pixelsPerMetre = 10;
  o.margin = 1;
  o.pointPixels = 1;
  o.nodePixels = 1;
  // Landmark at (0, 0), obstacle at (5, 3), node at (2, 1): the map spans x -1..6, y -1..4.
  const auto img = renderColoredMap({Point(0, 0)}, {Point(5, 3)}, {Point(2, 1)}, o);
  auto rgb = [&](int x, int y) {
    const auto* p = img.ptrLine<std::uint8_t>(static_cast<unsigned>(y)) + 3 * x;
    return std::array<int, 3>{p[2], p[1], p[0]};
  };
  EXPECT_EQ(rgb(10, 40), (std::array<int, 3>{220, 0, 0}));  // north up: row = (4 - y) * 10
  EXPECT_EQ(rgb(60, 10), (std::array<int, 3>{0, 0, 230}));
  EXPECT_EQ(rgb(30, 30), (std::array<int, 3>{0, 0, 0}));
  EXPECT_EQ(rgb(5, 5), (std::array<int, 3>{255, 255, 255}));
  EXPECT_EQ(pointsText({Point(1.23456, -2)}), "1.235 -2.000\n");
}
