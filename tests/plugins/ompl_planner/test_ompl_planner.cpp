// Tests of the ompl_planner core (grid validity, motion cost, reachability, every OMPL planner
// on synthetic grids, statuses, determinism, RRT* against grid_astar's A*) and its plugin glue.
#include "grid_astar/astar.h"
#include "grid_astar/grid_planner.h"
#include "grid_astar/smoothing.h"
#include "ompl_planner/grid_space.h"
#include "ompl_planner/plugin.h"
#include "ompl_planner/sampling_planner.h"

#include "grid_test_maps.h"

#include <strata/errors.h>
#include <strata/grid/cost_grid.h>
#include <strata/grid/segment_check.h>
#include <strata/products.h>
#include <strata/testing.h>

#include <mrpt/img/CImage.h>
#include <mrpt/maps/COccupancyGridMap2D.h>

#include <ompl/base/ScopedState.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

using namespace strata::ompl_planner;
using strata::PlanStatus;
using strata::grid::CellClass;
using strata::grid::CostParams;

namespace {

std::vector<CellClass> emptyClasses(int w, int h) {
  return std::vector<CellClass>(static_cast<std::size_t>(w) * h, CellClass::Drivable);
}

void setRect(std::vector<CellClass>& c, int w, int x0, int y0, int x1, int y1, CellClass v) {
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) c[x + y * w] = v;
}

CostParams zones(double robot = 0.3, double avoid = 0.3) {
  CostParams p;
  p.robotRadius = robot;
  p.avoidWidth = avoid;
  return p;
}

// 20 m x 10 m at 0.1 m, a wall at x = 10 m with a 1.2 m gap at y in [7, 8.2).
CostGrid wallWithGap(bool gap = true) {
  const int w = 200, h = 100;
  auto c = emptyClasses(w, h);
  setRect(c, w, 99, 0, 100, h - 1, CellClass::Obstacle);
  if (gap) setRect(c, w, 99, 70, 100, 81, CellClass::Drivable);
  return CostGrid::fromClasses(std::move(c), w, h, 0.1, 0, 0, zones());
}

// Serpentine corridors: 3 horizontal corridors joined at alternating ends, 15 m x 9 m.
CostGrid corridors() {
  const int w = 150, h = 90;
  auto c = emptyClasses(w, h);
  setRect(c, w, 0, 29, 129, 31, CellClass::Obstacle);   // wall 1, open at the right
  setRect(c, w, 20, 59, 149, 61, CellClass::Obstacle);  // wall 2, open at the left
  return CostGrid::fromClasses(std::move(c), w, h, 0.1, 0, 0, zones());
}

// 30 m x 30 m open map at 0.1 m with scattered rectangular and round obstacles.
CostGrid openWithObstacles() {
  const int w = 300, h = 300;
  auto c = emptyClasses(w, h);
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> ux(20, w - 40), us(5, 25);
  for (int i = 0; i < 14; ++i) {
    const int x = ux(rng), y = ux(rng), s = us(rng);
    if (i % 2)
      setRect(c, w, x, y, x + s, y + s / 2, CellClass::Obstacle);
    else
      for (int yy = y - s / 2; yy <= y + s / 2; ++yy)
        for (int xx = x - s / 2; xx <= x + s / 2; ++xx)
          if ((xx - x) * (xx - x) + (yy - y) * (yy - y) <= s * s / 4)
            c[xx + yy * w] = CellClass::Obstacle;
  }
  return CostGrid::fromClasses(std::move(c), w, h, 0.1, 0, 0, zones());
}

SamplingParams withPlanner(PlannerType t) {
  SamplingParams p;
  p.planner = t;
  p.log = OmplLog::None;
  return p;
}

void expectValidPath(const CostGrid& g, const SamplingPlan& plan, const Point& s, const Point& e) {
  ASSERT_EQ(plan.status, PlanStatus::Found) << plan.message;
  ASSERT_GE(plan.path.size(), 2u);
  EXPECT_DOUBLE_EQ(plan.path.front().x, s.x);
  EXPECT_DOUBLE_EQ(plan.path.front().y, s.y);
  EXPECT_DOUBLE_EQ(plan.path.back().x, e.x);
  EXPECT_DOUBLE_EQ(plan.path.back().y, e.y);
  for (const auto& p : plan.path) {
    int cx, cy;
    g.cellOf(p.x, p.y, cx, cy);
    EXPECT_FALSE(g.blocked(cx, cy)) << "point " << p.x << " " << p.y;
  }
  for (std::size_t i = 1; i < plan.path.size(); ++i)
    EXPECT_TRUE(strata::grid::segmentFree(g, plan.path[i - 1], plan.path[i])) << i;
  for (std::size_t i = 1; i < plan.rawPath.size(); ++i)
    EXPECT_TRUE(strata::grid::segmentFree(g, plan.rawPath[i - 1], plan.rawPath[i])) << i;
  EXPECT_NEAR(plan.length, strata::grid::polylineLength(plan.path), 1e-9);
  EXPECT_GE(plan.length, std::hypot(e.x - s.x, e.y - s.y) - 1e-9);
  EXPECT_LE(plan.length, plan.rawLength + 1e-9);
  EXPECT_GT(plan.firstSolutionSeconds, 0);
  EXPECT_LE(plan.firstSolutionSeconds,
            plan.reachabilitySeconds + plan.setupSeconds + plan.solveSeconds + 1e-3);
}

// Numerical line integral of the cost factor (fine midpoint rule).
double denseCost(const CostGrid& g, const Point& a, const Point& b, int n) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  double s = 0;
  for (int k = 0; k < n; ++k) {
    const double u = (k + 0.5) / n;
    int cx, cy;
    g.cellOf(a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), cx, cy);
    s += g.costFactor(cx, cy);
  }
  return s * len / n;
}

}  // namespace

// ---- grid space ---------------------------------------------------------------------------

TEST(GridSpace, SegmentCostIsTheLineIntegralOfTheCostFactors) {
  const CostGrid g = openWithObstacles();
  ASSERT_GT(g.count(strata::grid::Zone::Avoid), 1000u);
  // Exact on free ground: the length.
  EXPECT_NEAR(segmentCost(g, Point(0.55, 0.55), Point(1.85, 1.05)), std::hypot(1.3, 0.5), 1e-12);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 29.99);
  int finite = 0, weighted = 0;
  for (int i = 0; i < 400; ++i) {
    const Point a(u(rng), u(rng)), b(a.x + (u(rng) - 15) * 0.2, a.y + (u(rng) - 15) * 0.2);
    if (!g.containsPoint(b.x, b.y)) continue;
    const double c = segmentCost(g, a, b);
    const bool free = strata::grid::segmentFree(g, a, b);
    EXPECT_EQ(std::isfinite(c), free) << i;
    if (!free) continue;
    ++finite;
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    EXPECT_GE(c, len - 1e-9);
    if (c > len * 1.01) ++weighted;
    EXPECT_NEAR(c, denseCost(g, a, b, 20000), 1e-3 * c + 1e-6) << i;
  }
  EXPECT_GT(finite, 200);
  EXPECT_GT(weighted, 10);
}

TEST(GridSpace, ValidityAndMotionFollowTheCostGrid) {
  const CostGrid g = openWithObstacles();
  const auto si = makeSpaceInformation(g);
  ompl::base::ScopedState<> a(si->getStateSpace()), b(si->getStateSpace());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 30.5);
  int invalidMotions = 0;
  for (int i = 0; i < 2000; ++i) {
    a[0] = u(rng);
    a[1] = u(rng);
    b[0] = a[0] + (u(rng) - 15) * 0.3;
    b[1] = a[1] + (u(rng) - 15) * 0.3;
    const Point pa(a[0], a[1]), pb(b[0], b[1]);
    int cx, cy;
    g.cellOf(pa.x, pa.y, cx, cy);
    EXPECT_EQ(si->isValid(a.get()), g.containsPoint(pa.x, pa.y) && !g.blocked(cx, cy));
    const bool free = strata::grid::segmentFree(g, pa, pb);
    EXPECT_EQ(si->checkMotion(a.get(), b.get()), free);
    if (free || !si->isValid(a.get())) continue;
    ++invalidMotions;
    std::pair<ompl::base::State*, double> last(si->allocState(), -1);
    EXPECT_FALSE(si->getMotionValidator()->checkMotion(a.get(), b.get(), last));
    const double t = last.second;
    ASSERT_GE(t, 0);
    ASSERT_LT(t, 1);
    const Point pt = toPoint(last.first);
    EXPECT_NEAR(pt.x, pa.x + t * (pb.x - pa.x), 1e-9);
    EXPECT_TRUE(strata::grid::segmentFree(g, pa, pt));
    const double t2 = std::min(1.0, t + 2e-6);
    EXPECT_FALSE(strata::grid::segmentFree(
        g, pa, Point(pa.x + t2 * (pb.x - pa.x), pa.y + t2 * (pb.y - pa.y))));
    si->freeState(last.first);
  }
  EXPECT_GT(invalidMotions, 100);
}

TEST(GridSpace, ReachabilityAgreesWithAStar) {
  std::mt19937 rng(8);
  int unreachable = 0, reach = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 60, h = 40;
    auto c = emptyClasses(w, h);
    std::uniform_int_distribution<int> ux(0, w - 1), uy(0, h - 1);
    // Random walls with random gaps.
    for (int k = 0; k < 4; ++k) {
      const int x = ux(rng);
      const int g0 = uy(rng), gl = trial % 3 == 0 ? 0 : 3;
      for (int y = 0; y < h; ++y)
        if (y < g0 || y >= g0 + gl) c[x + y * w] = CellClass::Obstacle;
    }
    const CostGrid g = CostGrid::fromClasses(c, w, h, 0.1, 0, 0, zones(0.1, 0.1));
    const Point s(0.05, 0.05 + 0.1 * uy(rng)), e(5.95, 0.05 + 0.1 * uy(rng));
    int sx, sy, ex, ey;
    g.cellOf(s.x, s.y, sx, sy);
    g.cellOf(e.x, e.y, ex, ey);
    if (g.blocked(sx, sy) || g.blocked(ex, ey)) continue;
    const auto r = strata::grid_astar::searchAStar(g, sx, sy, ex, ey, 10.0);
    const bool ok = reachable(g, s, e);
    EXPECT_EQ(ok, r.status == strata::grid_astar::SearchStatus::Found) << trial;
    (ok ? reach : unreachable)++;
  }
  EXPECT_GT(reach, 5);
  EXPECT_GT(unreachable, 5);
}

// ---- planning -----------------------------------------------------------------------------

TEST(OmplPlan, EveryPlannerPassesTheWallGapAndTheCorridors) {
  const CostGrid gap = wallWithGap(), corr = corridors();
  for (PlannerType t : {PlannerType::RrtStar, PlannerType::PrmStar, PlannerType::RrtConnect,
                        PlannerType::BitStar, PlannerType::InformedRrtStar}) {
    SCOPED_TRACE(plannerTypeName(t));
    {
      const Point s(2, 2), e(18, 2);
      const SamplingPlan p = planWithOmpl(gap, s, e, 0.25, withPlanner(t));
      expectValidPath(gap, p, s, e);
      // Through the gap: some point beyond y = 7 m near the wall.
      bool throughGap = false;
      for (std::size_t i = 1; i < p.path.size(); ++i)
        if ((p.path[i - 1].x - 10) * (p.path[i].x - 10) <= 0) {
          const double f = (10 - p.path[i - 1].x) / (p.path[i].x - p.path[i - 1].x);
          const double y = p.path[i - 1].y + f * (p.path[i].y - p.path[i - 1].y);
          throughGap = throughGap || (y > 7.3 && y < 7.9);
        }
      EXPECT_TRUE(throughGap);
      EXPECT_GT(p.length, 2 * std::hypot(8, 5.6) - 0.5);
    }
    {
      const Point s(1, 1.5), e(1, 7.5);
      const SamplingPlan p = planWithOmpl(corr, s, e, 0.4, withPlanner(t));
      expectValidPath(corr, p, s, e);
      EXPECT_GT(p.length, 2 * 11.5);  // right end and back to the left end at least
    }
  }
}

TEST(OmplPlan, StatusValues) {
  const CostGrid gap = wallWithGap(), closed = wallWithGap(false);
  const SamplingParams p = withPlanner(PlannerType::RrtStar);
  EXPECT_EQ(planWithOmpl(gap, Point(-1, 2), Point(18, 2), 0.1, p).status, PlanStatus::OutsideMap);
  EXPECT_EQ(planWithOmpl(gap, Point(2, 2), Point(18, 10.0), 0.1, p).status, PlanStatus::OutsideMap);
  const SamplingPlan inObstacle = planWithOmpl(gap, Point(9.95, 2), Point(18, 2), 0.1, p);
  EXPECT_EQ(inObstacle.status, PlanStatus::InvalidStart);
  EXPECT_NE(inObstacle.message.find("obstacle"), std::string::npos) << inObstacle.message;
  const SamplingPlan inSafe = planWithOmpl(gap, Point(2, 2), Point(10.3, 2), 0.1, p);
  EXPECT_EQ(inSafe.status, PlanStatus::InvalidGoal);
  EXPECT_NE(inSafe.message.find("safe zone"), std::string::npos) << inSafe.message;

  const SamplingPlan none = planWithOmpl(closed, Point(2, 2), Point(18, 2), 0.1, p);
  EXPECT_EQ(none.status, PlanStatus::NoPath) << none.message;
  EXPECT_TRUE(none.path.empty());
  EXPECT_LT(none.firstSolutionSeconds, 0);
  // Without the flood fill a sampling planner cannot prove it: the budget runs out.
  SamplingParams noCheck = p;
  noCheck.reachabilityCheck = false;
  const SamplingPlan t = planWithOmpl(closed, Point(2, 2), Point(18, 2), 0.05, noCheck);
  EXPECT_EQ(t.status, PlanStatus::Timeout) << t.message;
  EXPECT_GE(t.solveSeconds, 0.04);
  EXPECT_LT(t.solveSeconds, 0.5);
  // An iteration limit too small for the detour ends the search too.
  SamplingParams few = p;
  few.maxIterations = 3;
  const SamplingPlan f = planWithOmpl(gap, Point(2, 2), Point(18, 2), 5.0, few);
  EXPECT_EQ(f.status, PlanStatus::Timeout) << f.message;
  EXPECT_NE(f.message.find("iterations"), std::string::npos) << f.message;
  EXPECT_LT(f.solveSeconds, 1.0);
}

TEST(OmplPlan, RrtStarWithinFivePercentOfAStarOnAnOpenMap) {
  const CostGrid g = openWithObstacles();
  const Point s(1.0, 1.0), e(29.0, 28.5);
  const auto astar =
      strata::grid_astar::planOnGrid(g, s, e, 5.0, strata::grid_astar::SmoothingParams{});
  ASSERT_EQ(astar.status, PlanStatus::Found) << astar.message;
  // The obstacles are in the way: A*'s path is longer than the straight line.
  ASSERT_GT(astar.length, std::hypot(e.x - s.x, e.y - s.y) * 1.005);
  SamplingParams p = withPlanner(PlannerType::RrtStar);
  p.seed = 5;
  const SamplingPlan r = planWithOmpl(g, s, e, 1.0, p);
  expectValidPath(g, r, s, e);
  EXPECT_GE(r.solveSeconds, 0.8);  // an anytime planner uses its budget
  EXPECT_LE(r.length, 1.05 * astar.length) << "A* " << astar.length << " RRT* " << r.length;
  // Same objective: the cost comparison is the fair one; allow the same 5 %.
  EXPECT_LE(r.cost, 1.05 * polylineCost(g, astar.path));
  std::printf("A* %.3f m (cost %.3f), RRT* %.3f m (cost %.3f), first solution %.3f s\n",
              astar.length, polylineCost(g, astar.path), r.length, r.cost, r.firstSolutionSeconds);
}

TEST(OmplPlan, DeterministicForASeedWithAnIterationLimit) {
  const CostGrid g = wallWithGap();
  const Point s(2, 2), e(18, 2);
  for (PlannerType t : {PlannerType::RrtStar, PlannerType::BitStar, PlannerType::RrtConnect,
                        PlannerType::InformedRrtStar}) {
    SCOPED_TRACE(plannerTypeName(t));
    SamplingParams p = withPlanner(t);
    p.maxIterations = 600;
    p.seed = 42;
    const SamplingPlan a = planWithOmpl(g, s, e, 30.0, p);
    SamplingParams other = p;
    other.seed = 43;
    const SamplingPlan b = planWithOmpl(g, s, e, 30.0, other);
    const SamplingPlan c = planWithOmpl(g, s, e, 30.0, p);  // after another plan in-process
    ASSERT_EQ(a.status, PlanStatus::Found) << a.message;
    ASSERT_EQ(b.status, PlanStatus::Found) << b.message;
    ASSERT_EQ(c.status, PlanStatus::Found) << c.message;
    ASSERT_EQ(a.rawPath.size(), c.rawPath.size());
    for (std::size_t i = 0; i < a.rawPath.size(); ++i) {
      EXPECT_EQ(a.rawPath[i].x, c.rawPath[i].x);
      EXPECT_EQ(a.rawPath[i].y, c.rawPath[i].y);
    }
    ASSERT_EQ(a.path.size(), c.path.size());
    for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i].x, c.path[i].x);
    EXPECT_EQ(a.iterations, c.iterations);
    bool differs = a.rawPath.size() != b.rawPath.size();
    for (std::size_t i = 0; !differs && i < a.rawPath.size(); ++i)
      differs = a.rawPath[i].x != b.rawPath[i].x;
    EXPECT_TRUE(differs) << "another seed gave the same path";
  }
}

TEST(OmplPlan, CostObjectiveKeepsOutOfTheAvoidZone) {
  // A 1 m wide corridor along y = 5 beside a wall: the avoid band covers most of the direct
  // line at the wall; the cost objective pays 3x there, the length objective does not care.
  const int w = 200, h = 100;
  auto c = emptyClasses(w, h);
  setRect(c, w, 40, 48, 160, 49, CellClass::Obstacle);  // a wall at y in [4.8, 5.0)
  const CostGrid g = CostGrid::fromClasses(c, w, h, 0.1, 0, 0, zones(0.3, 1.0));
  const Point s(3.0, 5.2), e(17.0, 5.2);  // both just above the wall, in the avoid band
  SamplingParams cost = withPlanner(PlannerType::RrtStar), length = cost;
  length.objective = Objective::Length;
  const SamplingPlan pc = planWithOmpl(g, s, e, 0.5, cost);
  const SamplingPlan pl = planWithOmpl(g, s, e, 0.5, length);
  expectValidPath(g, pc, s, e);
  expectValidPath(g, pl, s, e);
  EXPECT_LT(pc.cost, pl.cost);
  EXPECT_GT(pc.length, pl.length);
}

// ---- plugin glue --------------------------------------------------------------------------

namespace {

std::shared_ptr<mrpt::maps::COccupancyGridMap2D> roomMap() {
  return strata::grid::testing::roomOccupancyMap(false);
}

std::map<std::string, std::string> baseParams() {
  return {{"map", "grid.grid"},
          {"start", "1.5 1.5 0"},
          {"goal", "8.5 1.5 90"},
          {"time_budget", "0.3"},
          {"ompl_log", "none"}};
}

}  // namespace

TEST(OmplPlannerPlugin, PlansOnTheProductAndSavesCsvAndPng) {
  strata::Products products;
  products.put("grid.grid", roomMap(), "grid");
  strata::testing::Harness<OmplPlanner> h(baseParams(), &products, "planner");
  ASSERT_EQ(h.plugin().needs().size(), 1u);
  EXPECT_EQ(h.plugin().needs()[0].name, "grid.grid");
  const strata::PlanRequest req = h.plugin().configuredRequest();
  EXPECT_DOUBLE_EQ(req.timeBudget, 0.3);
  const strata::PlanResult r = h.plugin().plan(req);
  ASSERT_EQ(r.status, strata::PlanStatus::Found) << r.message;
  EXPECT_GT(r.firstSolutionTime, 0);
  EXPECT_LE(r.firstSolutionTime, r.planningTime);
  EXPECT_GT(r.length, 2 * std::hypot(3.5, 4.2));  // through the door
  EXPECT_TRUE(strata::grid::polylineFree(*h.plugin().lastGrid(), r.path));
  h.finish();
  namespace fs = std::filesystem;
  const std::string dir = h.outputDir();
  ASSERT_TRUE(fs::exists(dir + "/path.csv"));
  ASSERT_TRUE(fs::exists(dir + "/path_raw.csv"));
  std::ifstream csv(dir + "/path.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "x,y");
  std::size_t lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, r.path.size());
  mrpt::img::CImage img;
  ASSERT_TRUE(img.loadFromFile(dir + "/plan.png"));
  EXPECT_GE(img.getWidth(), 200u);
  const strata::Report rep = h.plugin().report();
  EXPECT_EQ(rep.texts.at("status"), "found");
  EXPECT_EQ(rep.texts.at("planner"), "rrt_star");
  EXPECT_EQ(rep.texts.at("objective_used"), "cost");
  EXPECT_DOUBLE_EQ(rep.numbers.at("length_m"), r.length);
  EXPECT_GT(rep.numbers.at("graph_vertices"), 10);
  fs::remove_all(dir);
}

TEST(OmplPlannerPlugin, StatusesSeedAndConfigErrors) {
  strata::Products products;
  products.put("grid.grid", roomMap(), "grid");
  auto params = baseParams();
  params["planner"] = "rrt_connect";
  strata::testing::Harness<OmplPlanner> h(params, &products, "planner");
  h.context().seed = 77;
  strata::PlanRequest req = h.plugin().configuredRequest();
  req.start = {5.02, 1.5, 0};  // in the door wall
  EXPECT_EQ(h.plugin().plan(req).status, strata::PlanStatus::InvalidStart);
  EXPECT_EQ(h.plugin().lastSeed(), 77u);
  req.start = {1.5, 1.5, 0};
  req.goal = {12, 1, 0};
  EXPECT_EQ(h.plugin().plan(req).status, strata::PlanStatus::OutsideMap);
  req.goal = {9.95, 4, 0};
  EXPECT_EQ(h.plugin().plan(req).status, strata::PlanStatus::InvalidGoal);
  req.goal = {8.5, 1.5, 0};
  const auto found = h.plugin().plan(req);
  EXPECT_EQ(found.status, strata::PlanStatus::Found) << found.message;
  EXPECT_GT(found.firstSolutionTime, 0);

  params["seed"] = "9";
  strata::testing::Harness<OmplPlanner> h9(params, &products, "planner");
  h9.plugin().plan(h9.plugin().configuredRequest());
  EXPECT_EQ(h9.plugin().lastSeed(), 9u);

  auto bad = baseParams();
  bad["free_threshold"] = "0.7";
  EXPECT_THROW(strata::testing::Harness<OmplPlanner>(bad, &products), strata::ConfigError);
  bad = baseParams();
  bad["planner"] = "rrt";
  EXPECT_THROW(strata::testing::Harness<OmplPlanner>(bad, &products), strata::ConfigError);
  bad = baseParams();
  bad["time_budgett"] = "1";
  EXPECT_THROW(strata::testing::Harness<OmplPlanner>(bad, &products), strata::ConfigError);
  strata::Products none;
  strata::testing::Harness<OmplPlanner> h2(baseParams(), &none, "planner");
  EXPECT_THROW(h2.plugin().plan(h2.plugin().configuredRequest()), strata::Error);
}

TEST(OmplPlannerPlugin, OnACostGridItsOwnCostKeysAreRefusedWhenGivenAndLeftOutOtherwise) {
  strata::Products products;
  auto onCostGrid = baseParams();
  onCostGrid["map"] = "m.costgrid";
  // Given beside a published cost grid, a cost key is a ConfigError naming the section and key,
  // at the default's value too (the cost grid's own settings would win).
  for (const auto& [key, value] : std::map<std::string, std::string>{{"robot_radius", "0.3"},
                                                                     {"avoid_zone", "0.5"},
                                                                     {"unknown", "avoid"},
                                                                     {"free_threshold", "0.4"}}) {
    auto v = onCostGrid;
    v[key] = value;
    try {
      strata::testing::Harness<OmplPlanner> h(v, &products, "planner");
      ADD_FAILURE() << key << " = " << value << " accepted";
      std::filesystem::remove_all(h.outputDir());
    } catch (const strata::ConfigError& e) {
      EXPECT_EQ(e.section(), "planner");
      EXPECT_EQ(e.key(), key);
      EXPECT_NE(std::string(e.what()).find("is a cost grid"), std::string::npos) << e.what();
    }
  }
  strata::testing::Harness<OmplPlanner> h(onCostGrid, &products, "planner");
  EXPECT_EQ(h.plugin().unusedKeys().size(), 7u);
  EXPECT_EQ(h.plugin().unusedKeys().front(), "robot_radius");
  EXPECT_EQ(h.plugin().needs()[0].name, "m.costgrid");
  std::filesystem::remove_all(h.outputDir());
  // On an occupancy grid every key applies, given or not.
  auto own = baseParams();
  own["robot_radius"] = "0.3";
  strata::testing::Harness<OmplPlanner> h2(own, &products, "planner");
  EXPECT_TRUE(h2.plugin().unusedKeys().empty());
  std::filesystem::remove_all(h2.outputDir());
}
