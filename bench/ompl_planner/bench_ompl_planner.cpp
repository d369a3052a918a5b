// Benchmark of ompl_planner: every OMPL planner beside grid_astar's A* (the anchor), same cost
// grid, same start and goal, measured in one run:
//   - a 1000 x 1000 city grid at 0.1 m (blocks, streets, random clutter);
//   - the campus world's true occupancy at 0.1 m (datasets/worlds/campus.world, obstacles
//     between 5 cm above the ground and the robot's height), robot radius from the world.
// For each planner: success over the seeds, median time to the first solution and median final
// length (simplified, re-checked), and their ratios to A*'s planning time and smoothed length.
// Times are wall time from the start of the plan (A*: whole planOnGrid; OMPL: planWithOmpl,
// i.e. flood fill, OMPL setup and search).
// Usage: bench_ompl_planner [--budget S] [--seeds N] [--iterations N]
#include <strata/grid/cost_grid.h>
#include "grid_astar/grid_planner.h"
#include "ompl_planner/sampling_planner.h"

#include "sim_world/occupancy.h"
#include "sim_world/world_parser.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

using namespace strata::ompl_planner;
using strata::PlanStatus;
using strata::grid::CellClass;
using strata::grid::CostParams;

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct Case {
  std::string name;
  CostGrid grid;
  Point start, goal;
};

// A traversable cell near (fx, fy) of the grid's extent (searched outwards).
bool freeNear(const CostGrid& g, double fx, double fy, Point& out) {
  const int cx0 = static_cast<int>(fx * g.width()), cy0 = static_cast<int>(fy * g.height());
  for (int r = 0; r < std::max(g.width(), g.height()); ++r)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        if (std::max(std::abs(dx), std::abs(dy)) != r) continue;
        const int cx = cx0 + dx, cy = cy0 + dy;
        if (g.inside(cx, cy) && g.zone(cx, cy) == strata::grid::Zone::Drivable) {
          out = Point(g.centreX(cx), g.centreY(cy));
          return true;
        }
      }
  return false;
}

// 100 m x 100 m: 14 m blocks separated by 6 m streets, some blocks joined (dead ends), and
// clutter (discs of 0.2-0.8 m) on the streets.
Case cityCase(unsigned seed) {
  const int n = 1000;
  std::vector<CellClass> c(static_cast<std::size_t>(n) * n, CellClass::Drivable);
  std::mt19937 rng(seed);
  auto rect = [&](int x0, int y0, int x1, int y1) {
    for (int y = std::max(0, y0); y <= std::min(n - 1, y1); ++y)
      for (int x = std::max(0, x0); x <= std::min(n - 1, x1); ++x)
        c[x + y * n] = CellClass::Obstacle;
  };
  std::uniform_real_distribution<double> u(0, 1);
  for (int bx = 0; bx < 5; ++bx)
    for (int by = 0; by < 5; ++by) {
      const int x0 = 60 + bx * 200, y0 = 60 + by * 200;
      rect(x0, y0, x0 + 139, y0 + 139);
      if (u(rng) < 0.25 && bx < 4) rect(x0 + 140, y0 + 40, x0 + 200, y0 + 100);  // a closed street
    }
  std::uniform_int_distribution<int> ux(0, n - 1), ur(2, 8);
  for (int i = 0; i < 600; ++i) {
    const int x = ux(rng), y = ux(rng), r = ur(rng);
    for (int yy = std::max(0, y - r); yy <= std::min(n - 1, y + r); ++yy)
      for (int xx = std::max(0, x - r); xx <= std::min(n - 1, x + r); ++xx)
        if ((xx - x) * (xx - x) + (yy - y) * (yy - y) <= r * r)
          c[xx + yy * n] = CellClass::Obstacle;
  }
  CostParams p;  // grid_astar's defaults: 0.3 m safe zone, 0.3 m avoid band
  Case k{"city 1000x1000 @0.1 m", CostGrid::fromClasses(std::move(c), n, n, 0.1, 0, 0, p), Point(),
         Point()};
  freeNear(k.grid, 0.025, 0.025, k.start);
  freeNear(k.grid, 0.975, 0.975, k.goal);
  return k;
}

bool campusCase(Case& k) {
  using namespace strata::sim_world;
  const World world = loadWorld(std::string(STRATA_WORLDS_DIR) + "/campus.world");
  const Aabb b = world.bounds();
  const double cell = 0.1;
  auto snap = [&](double v) { return std::floor(v / cell) * cell; };
  const CellGrid2D occ = trueOccupancy2D(world, snap(b.min.x), snap(b.min.y), snap(b.max.x),
                                         snap(b.max.y), cell, 0.05, world.robot.height, true);
  std::vector<CellClass> c(occ.cls.size());
  for (std::size_t i = 0; i < c.size(); ++i)
    c[i] = occ.cls[i] == kNone ? CellClass::Drivable : CellClass::Obstacle;
  CostParams p;
  p.robotRadius = world.robot.radius;
  k.name = "campus " + std::to_string(occ.nx) + "x" + std::to_string(occ.ny) + " @0.1 m";
  k.grid = CostGrid::fromClasses(std::move(c), occ.nx, occ.ny, cell, occ.x0, occ.y0, p);
  // Far-apart free points that are connected.
  const double picks[][4] = {{0.1, 0.1, 0.9, 0.9}, {0.1, 0.5, 0.9, 0.5}, {0.2, 0.2, 0.8, 0.7}};
  for (const auto& f : picks)
    if (freeNear(k.grid, f[0], f[1], k.start) && freeNear(k.grid, f[2], f[3], k.goal) &&
        reachable(k.grid, k.start, k.goal))
      return true;
  return false;
}

void runCase(const Case& k, double budget, int seeds, unsigned long long iterations) {
  std::printf("\n== %s: start (%.2f, %.2f), goal (%.2f, %.2f), straight line %.2f m\n",
              k.name.c_str(), k.start.x, k.start.y, k.goal.x, k.goal.y,
              std::hypot(k.goal.x - k.start.x, k.goal.y - k.start.y));
  const auto t0 = Clock::now();
  const auto astar = strata::grid_astar::planOnGrid(k.grid, k.start, k.goal, 60.0,
                                                    strata::grid_astar::SmoothingParams{});
  const double astarTime = std::chrono::duration<double>(Clock::now() - t0).count();
  if (astar.status != PlanStatus::Found) {
    std::printf("A* found no path (%s): %s\n", strata::planStatusName(astar.status),
                astar.message.c_str());
    return;
  }
  std::printf("anchor grid_astar A*: %.1f ms, length %.2f m (cost %.2f), %zu expanded\n",
              astarTime * 1e3, astar.length, polylineCost(k.grid, astar.path), astar.expanded);
  std::printf("%-18s %6s %12s %10s %11s %10s %11s %10s\n", "planner", "found", "first [ms]",
              "first/A*", "length [m]", "len/A*", "cost", "cost/A*");
  const double astarCost = polylineCost(k.grid, astar.path);
  for (PlannerType t : {PlannerType::RrtConnect, PlannerType::RrtStar, PlannerType::InformedRrtStar,
                        PlannerType::BitStar, PlannerType::PrmStar}) {
    std::vector<double> first, length, cost;
    int found = 0;
    for (int s = 0; s < seeds; ++s) {
      SamplingParams p;
      p.planner = t;
      p.seed = 1000 + s;
      p.log = OmplLog::None;
      p.maxIterations = iterations;
      const SamplingPlan r = planWithOmpl(k.grid, k.start, k.goal, budget, p);
      if (r.status != PlanStatus::Found) continue;
      ++found;
      first.push_back(r.firstSolutionSeconds);
      length.push_back(r.length);
      cost.push_back(r.cost);
    }
    const double f = median(first), l = median(length), c = median(cost);
    std::printf("%-18s %3d/%-2d %12.1f %10.2f %11.2f %10.3f %11.2f %10.3f\n", plannerTypeName(t),
                found, seeds, f * 1e3, f / astarTime, l, l / astar.length, c, c / astarCost);
  }
}

}  // namespace

int main(int argc, char** argv) {
  double budget = 1.0;
  int seeds = 3;
  unsigned long long iterations = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--budget") && i + 1 < argc)
      budget = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--seeds") && i + 1 < argc)
      seeds = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--iterations") && i + 1 < argc)
      iterations = std::strtoull(argv[++i], nullptr, 10);
    else {
      std::fprintf(stderr, "usage: %s [--budget S] [--seeds N] [--iterations N]\n", argv[0]);
      return 2;
    }
  }
  std::printf(
      "ompl_planner vs grid_astar A*: OMPL budget %.2f s per plan, %d seeds, medians; "
      "ratios < 1 are faster / shorter than A*\n",
      budget, seeds);
  runCase(cityCase(7), budget, seeds, iterations);
  Case campus{"campus", CostGrid{}, Point(), Point()};
  try {
    if (campusCase(campus))
      runCase(campus, budget, seeds, iterations);
    else
      std::printf("\ncampus: no connected pair of free points found\n");
  } catch (const std::exception& e) {
    std::printf("\ncampus: %s\n", e.what());
  }
  return 0;
}
