// Tests of the grid_astar core (A*, spline repair) and its plugin glue; the cost grid, its zones
// and the segment check are strata::grid's (tests/framework/grid).
#include "grid_astar/astar.h"
#include "grid_astar/grid_planner.h"
#include "grid_astar/plugin.h"
#include "grid_astar/smoothing.h"

#include "grid_test_maps.h"

#include <strata/errors.h>
#include <strata/outputs.h>
#include <strata/products.h>
#include <strata/testing.h>

#include <mrpt/img/CImage.h>
#include <mrpt/maps/COccupancyGridMap2D.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <queue>
#include <random>
#include <sstream>

using namespace strata::grid_astar;
using namespace strata::grid::testing;
using strata::PlanStatus;
using strata::grid::CellClass;
using strata::grid::CostParams;
using strata::grid::UnknownPolicy;
using strata::grid::Zone;

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;

// Textbook Dijkstra with the planner's cost model (independent of searchAStar): step L between
// 8-neighbours a, b costs L (c(a) + c(b)) / 2; no diagonal step next to a lethal cell.
double bruteDijkstra(const CostGrid& g, int sx, int sy, int gx, int gy) {
  const int w = g.width(), h = g.height();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> d(static_cast<std::size_t>(w) * h, inf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
  d[sx + sy * w] = 0;
  pq.push({0, sx + sy * w});
  while (!pq.empty()) {
    auto [du, u] = pq.top();
    pq.pop();
    if (du > d[u]) continue;
    const int x = u % w, y = u / w;
    if (x == gx && y == gy) return du * g.resolution();
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy) continue;
        const int nx = x + dx, ny = y + dy;
        if (g.blocked(nx, ny)) continue;
        if (dx && dy && (g.blocked(x + dx, y) || g.blocked(x, y + dy))) continue;
        const double len = (dx && dy) ? kSqrt2 : 1.0;
        const double nd = du + len * 0.5 * (double(g.costFactor(x, y)) + g.costFactor(nx, ny));
        if (nd < d[nx + ny * w]) {
          d[nx + ny * w] = nd;
          pq.push({nd, nx + ny * w});
        }
      }
  }
  return inf;
}

SmoothingParams defaultSmoothing() { return SmoothingParams{}; }

}  // namespace

// ---- analytic planning cases ---------------------------------------------------------------

TEST(Planner, EmptyGridStraightLinesHaveOctileLength) {
  const int w = 100, h = 100;
  const double res = 0.1;
  const auto g = CostGrid::fromClasses(emptyClasses(w, h), w, h, res, 0, 0, CostParams{});
  // Along a row, cell centre to cell centre: exactly 9 m, spline identical.
  auto plan = planOnGrid(g, Point(0.55, 0.55), Point(9.55, 0.55), 1.0, defaultSmoothing());
  ASSERT_EQ(plan.status, PlanStatus::Found) << plan.message;
  EXPECT_NEAR(plan.cost, 9.0, 1e-9);
  EXPECT_NEAR(plan.rawLength, 9.0, 1e-9);
  EXPECT_NEAR(plan.length, 9.0, 1e-9);
  EXPECT_EQ(plan.rawPath.size(), 91u);
  // Diagonal: 50 diagonal steps.
  plan = planOnGrid(g, Point(0.55, 0.55), Point(5.55, 5.55), 1.0, defaultSmoothing());
  ASSERT_EQ(plan.status, PlanStatus::Found);
  EXPECT_NEAR(plan.cost, 5.0 * kSqrt2, 1e-9);
  EXPECT_NEAR(plan.length, 5.0 * kSqrt2, 1e-9);
  // Off-axis (dx 90, dy 30 cells): octile cost; the spline is shorter than the cell path and
  // no shorter than the straight line.
  plan = planOnGrid(g, Point(0.55, 0.55), Point(9.55, 3.55), 1.0, defaultSmoothing());
  ASSERT_EQ(plan.status, PlanStatus::Found);
  EXPECT_NEAR(plan.cost, (60 + 30 * kSqrt2) * res, 1e-9);
  const double euclid = std::hypot(9.0, 3.0);
  EXPECT_GE(plan.length, euclid - 1e-9);
  EXPECT_LT(plan.length, plan.rawLength);
  EXPECT_LT(plan.length, euclid * 1.01);  // the tie-breaking keeps the cells along the line
  EXPECT_NEAR(plan.path.front().x, 0.55, 1e-12);
  EXPECT_NEAR(plan.path.back().y, 3.55, 1e-12);
  // A* with the octile heuristic on an empty grid expands only the cells of one path.
  EXPECT_LE(plan.expanded, 200u);
}

TEST(Planner, StartAndGoalInOneCell) {
  const auto g = CostGrid::fromClasses(emptyClasses(10, 10), 10, 10, 1.0, 0, 0, CostParams{});
  const auto plan = planOnGrid(g, Point(5.2, 5.2), Point(5.8, 5.6), 1.0, defaultSmoothing());
  ASSERT_EQ(plan.status, PlanStatus::Found);
  ASSERT_EQ(plan.path.size(), 2u);
  EXPECT_NEAR(plan.length, std::hypot(0.6, 0.4), 1e-12);
}

TEST(Planner, WallWithGapIsPassedThroughTheGap) {
  const int w = 100, h = 100;
  const double res = 0.1;
  auto c = emptyClasses(w, h);
  setRect(c, w, 50, 0, 51, 99, CellClass::Obstacle);   // wall at x in [5.0, 5.2)
  setRect(c, w, 50, 70, 51, 79, CellClass::Drivable);  // gap y in [7.0, 8.0)
  CostParams p;
  p.robotRadius = 0.2;
  p.avoidWidth = 0.1;
  p.avoidCost = 1.0;
  const auto g = CostGrid::fromClasses(c, w, h, res, 0, 0, p);
  const Point s(1.05, 1.05), goal(9.05, 1.05);
  const auto plan = planOnGrid(g, s, goal, 1.0, defaultSmoothing());
  ASSERT_EQ(plan.status, PlanStatus::Found) << plan.message;
  // The path crosses the wall's band only inside the gap, away from its edges by the radius.
  bool crossed = false;
  for (std::size_t i = 1; i < plan.path.size(); ++i) {
    const auto& a = plan.path[i - 1];
    const auto& b = plan.path[i];
    if ((a.x - 5.1) * (b.x - 5.1) <= 0) {
      crossed = true;
      EXPECT_GT(a.y, 7.0 + 0.2 - 1e-9);
      EXPECT_LT(a.y, 8.0 - 0.2 + 1e-9);
    }
  }
  EXPECT_TRUE(crossed);
  // Through the gap centre the detour is at least |s - gap| + |gap - goal| less the half gap.
  const double lower = std::hypot(5.1 - 1.05, 7.25 - 1.05) + std::hypot(9.05 - 5.1, 7.25 - 1.05);
  EXPECT_GT(plan.length, lower - 0.1);
  EXPECT_NEAR(plan.cost, bruteDijkstra(g, 10, 10, 90, 10), 1e-9);
  EXPECT_TRUE(denseSampleFree(g, plan.path));
}

TEST(Planner, EnclosedGoalIsNoPath) {
  const int w = 40, h = 40;
  auto c = emptyClasses(w, h);
  setRect(c, w, 25, 25, 35, 35, CellClass::Obstacle);
  setRect(c, w, 27, 27, 33, 33, CellClass::Drivable);  // a closed room
  const auto g = CostGrid::fromClasses(c, w, h, 0.5, 0, 0, noInflation());
  const auto plan = planOnGrid(g, Point(1, 1), Point(15, 15), 1.0, defaultSmoothing());
  EXPECT_EQ(plan.status, PlanStatus::NoPath);
  EXPECT_TRUE(plan.path.empty());
  EXPECT_FALSE(plan.message.empty());
  // Every cell outside the room's walls is reachable and was expanded.
  EXPECT_EQ(plan.expanded, static_cast<std::size_t>(w * h - 11 * 11));
}

TEST(Planner, InvalidStartGoalAndOutsideMap) {
  const int w = 40, h = 40;
  auto c = emptyClasses(w, h);
  setRect(c, w, 20, 20, 21, 21, CellClass::Obstacle);
  CostParams p;
  p.robotRadius = 0.5;  // 1 cell at 0.5 m
  const auto g = CostGrid::fromClasses(c, w, h, 0.5, -10, -10, p);
  const SmoothingParams sp;
  // In an obstacle.
  auto plan = planOnGrid(g, Point(0.25, 0.25), Point(5, 5), 1.0, sp);
  EXPECT_EQ(plan.status, PlanStatus::InvalidStart);
  EXPECT_NE(plan.message.find("obstacle"), std::string::npos) << plan.message;
  // In the safe zone next to it.
  plan = planOnGrid(g, Point(-0.25, 0.25), Point(5, 5), 1.0, sp);
  EXPECT_EQ(plan.status, PlanStatus::InvalidStart);
  EXPECT_NE(plan.message.find("safe zone"), std::string::npos) << plan.message;
  plan = planOnGrid(g, Point(5, 5), Point(0.75, 0.75), 1.0, sp);
  EXPECT_EQ(plan.status, PlanStatus::InvalidGoal);
  // Outside: the grid covers [-10, 10) in x and y.
  plan = planOnGrid(g, Point(5, 5), Point(10.0, 0), 1.0, sp);
  EXPECT_EQ(plan.status, PlanStatus::OutsideMap);
  EXPECT_NE(plan.message.find("goal"), std::string::npos);
  plan = planOnGrid(g, Point(-10.01, 0), Point(0.25, 0.25), 1.0, sp);
  EXPECT_EQ(plan.status, PlanStatus::OutsideMap);  // outside is reported before invalid
  plan = planOnGrid(g, Point(std::nan(""), 0), Point(5, 5), 1.0, sp);
  EXPECT_EQ(plan.status, PlanStatus::OutsideMap);
}

TEST(Planner, TimeBudgetGivesTimeout) {
  const int w = 600, h = 600;
  auto c = emptyClasses(w, h);
  // A long wall forces a search over most of the grid.
  setRect(c, w, 300, 0, 301, 598, CellClass::Obstacle);
  const auto g = CostGrid::fromClasses(c, w, h, 0.1, 0, 0, noInflation());
  auto plan = planOnGrid(g, Point(29.05, 0.05), Point(31.05, 0.05), 1e-6, defaultSmoothing());
  EXPECT_EQ(plan.status, PlanStatus::Timeout);
  EXPECT_GE(plan.expanded, 1024u);
  plan = planOnGrid(g, Point(29.05, 0.05), Point(31.05, 0.05), 10.0, defaultSmoothing());
  EXPECT_EQ(plan.status, PlanStatus::Found);
}

TEST(Planner, UnknownPolicies) {
  // A straight unknown corridor between start and goal, a known detour around it.
  const int w = 60, h = 30;
  auto c = emptyClasses(w, h);
  setRect(c, w, 10, 0, 49, 14, CellClass::Unknown);
  const Point s(0.55, 0.55), goal(5.95, 0.55);
  CostParams p = noInflation();
  p.unknown = UnknownPolicy::Free;
  auto gFree = CostGrid::fromClasses(c, w, h, 0.1, 0, 0, p);
  auto free = planOnGrid(gFree, s, goal, 1.0, defaultSmoothing());
  ASSERT_EQ(free.status, PlanStatus::Found);
  EXPECT_NEAR(free.cost, 5.4, 1e-9);
  p.unknown = UnknownPolicy::Lethal;
  auto gLethal = CostGrid::fromClasses(c, w, h, 0.1, 0, 0, p);
  auto lethal = planOnGrid(gLethal, s, goal, 1.0, defaultSmoothing());
  ASSERT_EQ(lethal.status, PlanStatus::Found);
  for (const auto& q : lethal.path) EXPECT_FALSE(q.x > 1.0 && q.x < 5.0 && q.y < 1.5);
  // Up to row 15, across, down again (worked out by hand: 66.39 cells of 0.1 m).
  EXPECT_NEAR(lethal.cost, (6 + 4 * kSqrt2 + 41 + 1 + 9 * kSqrt2) * 0.1, 1e-9);
  EXPECT_NEAR(lethal.cost, bruteDijkstra(gLethal, 5, 5, 59, 5), 1e-9);
  p.unknown = UnknownPolicy::Avoid;
  p.unknownCost = 10;  // going through costs 4 m * 11 > the detour
  auto gAvoid = CostGrid::fromClasses(c, w, h, 0.1, 0, 0, p);
  auto avoid = planOnGrid(gAvoid, s, goal, 1.0, defaultSmoothing());
  ASSERT_EQ(avoid.status, PlanStatus::Found);
  // The same detour, except that diagonals may now graze the two unknown corners.
  EXPECT_NEAR(avoid.cost, (5 + 5 * kSqrt2 + 39 + 10 * kSqrt2) * 0.1, 1e-9);
  EXPECT_NEAR(avoid.cost, bruteDijkstra(gAvoid, 5, 5, 59, 5), 1e-9);
  for (const auto& q : avoid.rawPath) {
    int cx, cy;
    gAvoid.cellOf(q.x, q.y, cx, cy);
    EXPECT_NE(static_cast<int>(gAvoid.cellClass(cx, cy)), static_cast<int>(CellClass::Unknown));
  }
  p.unknownCost = 0.01;  // cheap: straight through
  auto gCheap = CostGrid::fromClasses(c, w, h, 0.1, 0, 0, p);
  auto cheap = planOnGrid(gCheap, s, goal, 1.0, defaultSmoothing());
  ASSERT_EQ(cheap.status, PlanStatus::Found);
  EXPECT_NEAR(cheap.rawLength, 5.4, 1e-9);
}

// ---- optimality and safety over random maps -----------------------------------------------

TEST(Planner, AStarCostEqualsBruteForceDijkstraOnRandomGrids) {
  std::mt19937 rng(2024);
  int found = 0, noPath = 0;
  double maxGap = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const int w = 30 + trial % 17, h = 25 + trial % 13;
    CostParams p;
    p.robotRadius = 0.1 * (trial % 3);
    p.avoidWidth = 0.1 * (trial % 4);
    p.avoidCost = std::uniform_real_distribution<double>(0, 5)(rng);
    p.unknown = static_cast<UnknownPolicy>(trial % 3);
    p.unknownCost = std::uniform_real_distribution<double>(0, 3)(rng);
    const auto g =
        CostGrid::fromClasses(randomMap(rng, w, h, 4 + trial % 29, true), w, h, 0.1, 0, 0, p);
    std::vector<std::pair<int, int>> open;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (!g.blocked(x, y)) open.emplace_back(x, y);
    if (open.size() < 2) continue;
    std::uniform_int_distribution<std::size_t> pick(0, open.size() - 1);
    const auto [sx, sy] = open[pick(rng)];
    const auto [gx, gy] = open[pick(rng)];
    const auto r = searchAStar(g, sx, sy, gx, gy, 10.0);
    const double ref = bruteDijkstra(g, sx, sy, gx, gy);
    if (std::isinf(ref)) {
      EXPECT_EQ(r.status, SearchStatus::NoPath) << "trial " << trial;
      ++noPath;
      continue;
    }
    ASSERT_EQ(r.status, SearchStatus::Found) << "trial " << trial;
    ++found;
    // Optimal up to the tie-breaking term (1e-7 cost per cell from the start-goal line).
    const double tol = 1e-7 * (w + h) * g.resolution() + 1e-9 * ref;
    EXPECT_NEAR(r.cost, ref, tol) << "trial " << trial;
    maxGap = std::max(maxGap, r.cost - ref);
    // The path is a valid chain whose summed cost is the reported one.
    ASSERT_EQ(r.cells.front(), std::make_pair(sx, sy));
    ASSERT_EQ(r.cells.back(), std::make_pair(gx, gy));
    double sum = 0;
    for (std::size_t i = 1; i < r.cells.size(); ++i) {
      const auto [ax, ay] = r.cells[i - 1];
      const auto [bx, by] = r.cells[i];
      const int dx = bx - ax, dy = by - ay;
      ASSERT_TRUE(std::abs(dx) <= 1 && std::abs(dy) <= 1 && (dx || dy));
      ASSERT_FALSE(g.blocked(bx, by));
      if (dx && dy) {
        ASSERT_FALSE(g.blocked(ax + dx, ay) || g.blocked(ax, ay + dy));
      }
      sum +=
          (dx && dy ? kSqrt2 : 1.0) * 0.5 * (double(g.costFactor(ax, ay)) + g.costFactor(bx, by));
    }
    EXPECT_NEAR(sum * g.resolution(), r.cost, 1e-9 * std::max(1.0, ref));
  }
  EXPECT_GT(found, 80);
  EXPECT_GT(noPath, 3);
  RecordProperty("max_cost_above_dijkstra_m", std::to_string(maxGap));
  std::printf("A* vs Dijkstra: %d found, %d unreachable, largest excess %.3g m\n", found, noPath,
              maxGap);
}

TEST(Planner, SmoothedPathNeverEntersLethalCells) {
  std::mt19937 rng(99);
  int plans = 0, repaired = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int w = 80, h = 70;
    CostParams p;
    p.robotRadius = std::uniform_real_distribution<double>(0, 0.35)(rng);
    p.avoidWidth = std::uniform_real_distribution<double>(0, 0.3)(rng);
    p.unknown = static_cast<UnknownPolicy>(trial % 3);
    const auto g =
        CostGrid::fromClasses(randomMap(rng, w, h, 10 + trial % 20, true), w, h, 0.1, 0, 0, p);
    std::vector<std::pair<int, int>> open;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (!g.blocked(x, y)) open.emplace_back(x, y);
    if (open.size() < 2) continue;
    std::uniform_int_distribution<std::size_t> pick(0, open.size() - 1);
    std::uniform_real_distribution<double> frac(0.01, 0.99);
    const auto [sx, sy] = open[pick(rng)];
    const auto [gx, gy] = open[pick(rng)];
    const Point s(0.1 * (sx + frac(rng)), 0.1 * (sy + frac(rng)));
    const Point goal(0.1 * (gx + frac(rng)), 0.1 * (gy + frac(rng)));
    SmoothingParams sp;
    sp.spacing = std::uniform_real_distribution<double>(0.2, 1.5)(rng);
    sp.sampleStep = 0.05;
    const auto plan = planOnGrid(g, s, goal, 10.0, sp);
    if (plan.status != PlanStatus::Found) continue;
    ++plans;
    repaired += plan.smoothing.repairRounds > 0;
    ASSERT_TRUE(denseSampleFree(g, plan.path)) << "trial " << trial;
    ASSERT_TRUE(strata::grid::polylineFree(g, plan.path));
    EXPECT_EQ(plan.path.front(), s);
    EXPECT_EQ(plan.path.back(), goal);
    EXPECT_LE(plan.length, plan.rawLength + 1e-9 + 0.02 * plan.rawLength) << "trial " << trial;
  }
  EXPECT_GT(plans, 150);
  // The repair must actually have been exercised for this test to mean something.
  EXPECT_GT(repaired, 10);
}

TEST(Smoothing, CatmullRomInterpolatesBasePoints) {
  std::vector<Point> out;
  const Point p0(0, 0), p1(1, 0), p2(2, 1), p3(3, 3);
  sampleCatmullRom(p0, p1, p2, p3, 0.01, true, out);
  ASSERT_GE(out.size(), 100u);
  EXPECT_EQ(out.front(), p1);
  EXPECT_EQ(out.back(), p2);
  // Collinear, unevenly spaced base points: the centripetal spline stays on the line and moves
  // monotonically along it (no overshoot loops).
  out.clear();
  sampleCatmullRom(Point(0, 0), Point(0.1, 0), Point(3, 0), Point(3.2, 0), 0.01, true, out);
  for (std::size_t i = 1; i < out.size(); ++i) {
    EXPECT_NEAR(out[i].y, 0, 1e-12);
    EXPECT_GE(out[i].x, out[i - 1].x - 1e-12);
  }
}

// ---- plugin glue -------------------------------------------------------------------------

namespace {

std::shared_ptr<mrpt::maps::COccupancyGridMap2D> roomMap() { return roomOccupancyMap(true); }

std::map<std::string, std::string> baseParams() {
  return {{"map", "grid.grid"}, {"start", "1.5 1.5 0"}, {"goal", "8.5 1.5 90"}};
}

std::vector<std::string> readLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

}  // namespace

TEST(GridAStarPlugin, PlansOnTheProductAndSavesCsvAndPng) {
  strata::Products products;
  products.put("grid.grid", roomMap(), "grid");
  strata::testing::Harness<GridAStarPlanner> h(baseParams(), &products, "planner");
  const auto needs = h.plugin().needs();
  ASSERT_EQ(needs.size(), 1u);
  EXPECT_EQ(needs[0].name, "grid.grid");
  EXPECT_EQ(needs[0].type, std::type_index(typeid(mrpt::maps::COccupancyGridMap2D)));

  const auto req = h.plugin().configuredRequest();
  EXPECT_NEAR(req.goal.phi, M_PI / 2, 1e-12);
  const auto r = h.plugin().plan(req);
  ASSERT_EQ(r.status, strata::PlanStatus::Found) << r.message;
  // Through the door: the safe zone leaves centre rows y in [5.3, 6.0) at x = 5.05.
  EXPECT_GT(r.length, std::hypot(3.55, 3.8) + std::hypot(3.45, 3.8));
  EXPECT_GT(r.expanded, 0u);
  h.finish();

  const auto csv = readLines(strata::joinPath(h.outputDir(), "path.csv"));
  ASSERT_GE(csv.size(), 3u);
  EXPECT_EQ(csv[0], "x,y");
  EXPECT_EQ(csv.size() - 1, r.path.size());
  double x, y;
  char comma;
  std::istringstream(csv[1]) >> x >> comma >> y;
  EXPECT_NEAR(x, 1.5, 1e-6);
  EXPECT_NEAR(y, 1.5, 1e-6);
  std::istringstream(csv.back()) >> x >> comma >> y;
  EXPECT_NEAR(x, 8.5, 1e-6);
  const auto raw = readLines(strata::joinPath(h.outputDir(), "path_raw.csv"));
  EXPECT_EQ(raw.size() - 1, r.rawPath.size());

  mrpt::img::CImage png;
  ASSERT_TRUE(png.loadFromFile(strata::joinPath(h.outputDir(), "plan.png")));
  EXPECT_EQ(png.getWidth(), 600u);  // 100 cells x 2 px, widened to the legend's 600 px
  EXPECT_EQ(png.getHeight(), 80u * 2 + 130);
  // A map pixel inside an obstacle wall is black; the safe zone beside it is red.
  const auto* wall = png.ptrLine<std::uint8_t>(80 * 2 - 1 - 30 * 2) + 3 * (50 * 2);
  EXPECT_EQ(wall[0] + wall[1] + wall[2], 0);
  const auto* safe = png.ptrLine<std::uint8_t>(80 * 2 - 1 - 30 * 2) + 3 * (48 * 2);
  EXPECT_GT(safe[2], 200);  // R (B, G, R order)
  EXPECT_LT(safe[1], 60);

  const auto rep = h.plugin().report();
  EXPECT_EQ(rep.texts.at("status"), "found");
  EXPECT_NEAR(rep.numbers.at("length_m"), r.length, 1e-12);
  EXPECT_GT(rep.numbers.at("cells_safe_zone"), 0);
  for (const auto& f : std::filesystem::directory_iterator(h.outputDir()))
    EXPECT_EQ(f.path().filename().string().rfind(".partial", 0), std::string::npos);
  std::filesystem::remove_all(h.outputDir());
}

TEST(GridAStarPlugin, StatusValuesThroughThePluginAndConfigErrors) {
  strata::Products products;
  products.put("grid.grid", roomMap(), "grid");
  strata::testing::Harness<GridAStarPlanner> h(baseParams(), &products, "planner");
  strata::PlanRequest req = h.plugin().configuredRequest();
  req.goal.x = 5.05;  // inside the dividing wall
  req.goal.y = 2.0;
  EXPECT_EQ(h.plugin().plan(req).status, strata::PlanStatus::InvalidGoal);
  req.goal.x = 50;
  EXPECT_EQ(h.plugin().plan(req).status, strata::PlanStatus::OutsideMap);
  h.finish();  // saves the last (failed) plan: empty CSVs with their header, and the picture
  EXPECT_EQ(readLines(strata::joinPath(h.outputDir(), "path.csv")).size(), 1u);
  EXPECT_TRUE(std::filesystem::exists(strata::joinPath(h.outputDir(), "plan.png")));
  EXPECT_EQ(h.plugin().report().texts.at("status"), "outside_map");
  std::filesystem::remove_all(h.outputDir());

  auto bad = baseParams();
  bad["free_threshold"] = "0.7";
  bad["occupied_threshold"] = "0.6";
  EXPECT_THROW(strata::testing::Harness<GridAStarPlanner>(bad, &products), strata::ConfigError);
  bad = baseParams();
  bad["unknown"] = "maybe";
  EXPECT_THROW(strata::testing::Harness<GridAStarPlanner>(bad, &products), strata::ConfigError);
  bad = baseParams();
  bad.erase("goal");
  EXPECT_THROW(strata::testing::Harness<GridAStarPlanner>(bad, &products), strata::ConfigError);

  // A missing product is a wiring error, not a plan status.
  strata::Products none;
  strata::testing::Harness<GridAStarPlanner> h2(baseParams(), &none, "planner");
  EXPECT_THROW(h2.plugin().plan(h2.plugin().configuredRequest()), strata::Error);
  std::filesystem::remove_all(h2.outputDir());
}

TEST(GridAStarPlugin, UnknownLethalPolicyFromConfig) {
  strata::Products products;
  products.put("grid.grid", roomMap(), "grid");
  auto params = baseParams();
  params["unknown"] = "lethal";
  params["goal"] = "8.0 1.5 0";  // inside the unknown patch [7, 9) x [1, 2)
  strata::testing::Harness<GridAStarPlanner> h(params, &products, "planner");
  const auto r = h.plugin().plan(h.plugin().configuredRequest());
  EXPECT_EQ(r.status, strata::PlanStatus::InvalidGoal);
  EXPECT_NE(r.message.find("unknown"), std::string::npos) << r.message;
  std::filesystem::remove_all(h.outputDir());
}
