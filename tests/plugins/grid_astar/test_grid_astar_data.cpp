// grid_astar on a real map: MRPT's 2006-MalagaCampus.gridmap.gz (Debian mrpt-common, 1888 x 2738
// cells at 8 cm, built from a campus survey), planned through the plugin across its largest
// distance, checked against a textbook Dijkstra and for collisions.
#include "grid_astar/plugin.h"
#include "grid_astar/smoothing.h"

#include <strata/grid/cost_grid.h>
#include <strata/grid/segment_check.h>
#include <strata/outputs.h>
#include <strata/products.h>
#include <strata/testing.h>

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/serialization/CArchive.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <limits>
#include <queue>

using namespace strata::grid_astar;
using namespace strata::grid;

namespace {

const std::string kMap = std::string(STRATA_MRPT_DATASETS) + "/2006-MalagaCampus.gridmap.gz";

bool diagonalOk(const CostGrid& g, int x, int y, int dx, int dy) {
  return !(dx && dy) || (!g.blocked(x + dx, y) && !g.blocked(x, y + dy));
}

double dijkstra(const CostGrid& g, int sx, int sy, int gx, int gy) {
  const int w = g.width(), h = g.height();
  std::vector<double> d(static_cast<std::size_t>(w) * h, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
  d[sx + sy * w] = 0;
  pq.push({0, sx + sy * w});
  while (!pq.empty()) {
    const auto [du, u] = pq.top();
    pq.pop();
    if (du > d[u]) continue;
    const int x = u % w, y = u / w;
    if (x == gx && y == gy) return du * g.resolution();
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((!dx && !dy) || g.blocked(x + dx, y + dy) || !diagonalOk(g, x, y, dx, dy)) continue;
        const double nd = du + (dx && dy ? std::sqrt(2.0) : 1.0) * 0.5 *
                                   (double(g.costFactor(x, y)) + g.costFactor(x + dx, y + dy));
        const int v = (x + dx) + (y + dy) * w;
        if (nd < d[v]) {
          d[v] = nd;
          pq.push({nd, v});
        }
      }
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

TEST(GridAStarData, MalagaCampusAcrossTheLargestReachableDistance) {
  if (!std::filesystem::exists(kMap)) GTEST_SKIP() << kMap << " is not installed";
  auto map = std::make_shared<mrpt::maps::COccupancyGridMap2D>();
  {
    mrpt::io::CFileGZInputStream in(kMap);
    mrpt::serialization::archiveFrom(in) >> *map;
  }
  ASSERT_EQ(map->getSizeX(), 1888u);
  ASSERT_EQ(map->getSizeY(), 2738u);

  CostParams p;
  p.robotRadius = 0.35;
  p.avoidWidth = 0.4;
  p.avoidCost = 2;
  p.unknown = UnknownPolicy::Lethal;
  const auto grid = CostGrid::fromOccupancy(*map, p);
  std::printf(
      "Malaga campus: %d x %d cells, inflation %.1f ms, %zu drivable, %zu avoid, %zu safe\n",
      grid.width(), grid.height(), grid.inflationSeconds() * 1e3, grid.count(Zone::Drivable),
      grid.count(Zone::Avoid), grid.count(Zone::Safe));

  // Start: the traversable cell nearest the map's centre; goal: the reachable cell farthest
  // from it (breadth-first over the planner's moves), so that a path is known to exist.
  int sx = -1, sy = -1;
  double best = std::numeric_limits<double>::infinity();
  for (int y = 0; y < grid.height(); y += 2)
    for (int x = 0; x < grid.width(); x += 2)
      if (!grid.blocked(x, y) && grid.zone(x, y) == Zone::Drivable) {
        const double d = std::hypot(x - grid.width() / 2.0, y - grid.height() / 2.0);
        if (d < best) best = d, sx = x, sy = y;
      }
  ASSERT_GE(sx, 0);
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(grid.width()) * grid.height(), 0);
  std::deque<std::pair<int, int>> q{{sx, sy}};
  seen[grid.index(sx, sy)] = 1;
  int gx = sx, gy = sy;
  double far = 0;
  std::size_t reachable = 0;
  while (!q.empty()) {
    const auto [x, y] = q.front();
    q.pop_front();
    ++reachable;
    const double d = std::hypot(x - sx, y - sy);
    if (d > far && grid.zone(x, y) == Zone::Drivable) far = d, gx = x, gy = y;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if ((dx || dy) && !grid.blocked(x + dx, y + dy) && diagonalOk(grid, x, y, dx, dy) &&
            !seen[grid.index(x + dx, y + dy)]) {
          seen[grid.index(x + dx, y + dy)] = 1;
          q.emplace_back(x + dx, y + dy);
        }
  }
  ASSERT_GT(far * grid.resolution(), 50.0) << "the reachable part of the campus is too small";

  strata::Products products;
  products.put("campus.grid", map, "campus");
  char start[64], goal[64];
  std::snprintf(start, sizeof start, "%.4f %.4f 0", grid.centreX(sx), grid.centreY(sy));
  std::snprintf(goal, sizeof goal, "%.4f %.4f 0", grid.centreX(gx), grid.centreY(gy));
  strata::testing::Harness<GridAStarPlanner> h({{"map", "campus.grid"},
                                                {"start", start},
                                                {"goal", goal},
                                                {"robot_radius", "0.35"},
                                                {"avoid_zone", "0.4"},
                                                {"unknown", "lethal"},
                                                {"png_cell_pixels", "1"},
                                                {"time_budget", "30"}},
                                               &products, "planner");
  const auto r = h.plugin().plan(h.plugin().configuredRequest());
  ASSERT_EQ(r.status, strata::PlanStatus::Found) << r.message;
  const auto& plan = *h.plugin().lastPlan();
  const double ref = dijkstra(grid, sx, sy, gx, gy);
  std::printf(
      "Malaga campus: %.1f m straight, path %.1f m (cells %.1f m), cost %.4f (Dijkstra "
      "%.4f), %zu of %zu reachable cells expanded, search %.1f ms, plan %.1f ms\n",
      far * grid.resolution(), r.length, plan.rawLength, plan.cost, ref, r.expanded, reachable,
      plan.searchSeconds * 1e3, r.planningTime * 1e3);
  EXPECT_NEAR(plan.cost, ref,
              1e-7 * (grid.width() + grid.height()) * grid.resolution() + 1e-9 * ref);
  EXPECT_LT(r.expanded, reachable);
  EXPECT_TRUE(polylineFree(*h.plugin().lastGrid(), r.path));
  // Dense re-check at a twentieth of a cell.
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    const auto& a = r.path[i - 1];
    const auto& b = r.path[i];
    const int m = std::max(1, static_cast<int>(std::hypot(b.x - a.x, b.y - a.y) / 0.004));
    for (int k = 0; k <= m; ++k) {
      int cx, cy;
      grid.cellOf(a.x + (b.x - a.x) * k / m, a.y + (b.y - a.y) * k / m, cx, cy);
      ASSERT_FALSE(grid.blocked(cx, cy)) << "segment " << i;
    }
  }
  EXPECT_LE(r.length, plan.rawLength);
  EXPECT_GE(r.length, far * grid.resolution() - 1e-6);
  h.finish();
  EXPECT_TRUE(std::filesystem::exists(strata::joinPath(h.outputDir(), "plan.png")));
  std::filesystem::remove_all(h.outputDir());
}
