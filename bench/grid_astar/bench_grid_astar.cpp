// Benchmark of grid_astar on 1000 x 1000 grids: inflation (distance transform + zones) and A*
// against textbook anchors measured in the same run:
//   - inflation anchor: stamp a disc of the avoid radius around every obstacle cell;
//   - search anchors: Dijkstra and A* written the textbook way (std::priority_queue of
//     (f, cell) pairs, bounds checks per neighbour, no tie-breaking), same cost model.
// Times are thread CPU time (user + system) unless --wall.
// Usage: bench_grid_astar [--repeats N] [--seed S] [--png DIR] [--wall]
#include "grid_astar/astar.h"
#include "grid_astar/grid_planner.h"

#include <strata/grid/cost_grid.h>
#include <strata/grid/render.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <limits>
#include <queue>
#include <random>
#include <string>
#include <vector>

using namespace strata::grid_astar;
using namespace strata::grid;

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kSqrt2 = 1.41421356237309504880;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// CPU time of this thread (user + system, so page faults count), which unlike wall time does not
// depend on what else the machine runs.
double threadSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

bool g_wall = false;

template <class F>
double timeIt(int repeats, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const auto a = Clock::now();
    const double c = threadSeconds();
    f();
    t.push_back(g_wall ? seconds(a, Clock::now()) : threadSeconds() - c);
  }
  return median(t);
}

// A city: building blocks on a street grid with random setbacks, random closed streets, and
// clutter (cars, poles) on the streets. Start bottom-left, goal top-right.
std::vector<CellClass> cityMap(int n, std::mt19937& rng) {
  std::vector<CellClass> c(static_cast<std::size_t>(n) * n, CellClass::Drivable);
  auto rect = [&](int x0, int y0, int x1, int y1, CellClass v) {
    for (int y = std::max(0, y0); y <= std::min(n - 1, y1); ++y)
      for (int x = std::max(0, x0); x <= std::min(n - 1, x1); ++x) c[x + y * n] = v;
  };
  const int block = 80, street = 30;
  std::uniform_int_distribution<int> setback(0, 8), coin(0, 9), pos(0, n - 1), small(1, 4);
  for (int by = 0; by * (block + street) < n; ++by)
    for (int bx = 0; bx * (block + street) < n; ++bx) {
      const int x0 = bx * (block + street) + street, y0 = by * (block + street) + street;
      rect(x0 + setback(rng), y0 + setback(rng), x0 + block - setback(rng),
           y0 + block - setback(rng), CellClass::Obstacle);
      if (coin(rng) == 0)  // a street closed by a construction site
        rect(x0 + block, y0, x0 + block + street, y0 + block / 3, CellClass::Obstacle);
      if (coin(rng) < 2)  // an unmapped courtyard
        rect(x0 + block / 3, y0 - street / 2, x0 + block / 2, y0 - 2, CellClass::Unknown);
    }
  for (int i = 0; i < 700; ++i) {  // cars and poles
    const int x = pos(rng), y = pos(rng), s = small(rng);
    rect(x, y, x + s, y + (i % 3 == 0 ? 2 * s : 1), CellClass::Obstacle);
  }
  rect(0, 0, street - 1, street - 1, CellClass::Drivable);
  rect(n - street, n - street, n - 1, n - 1, CellClass::Drivable);
  return c;
}

// Random discs of radius 1-4 cells (obstacles on about 6 % of the cells).
std::vector<CellClass> randomMap(int n, std::mt19937& rng) {
  std::vector<CellClass> c(static_cast<std::size_t>(n) * n, CellClass::Drivable);
  std::uniform_int_distribution<int> pos(0, n - 1), rad(1, 4);
  for (int i = 0; i < 2500; ++i) {
    const int x = pos(rng), y = pos(rng), r = rad(rng);
    for (int yy = std::max(0, y - r); yy <= std::min(n - 1, y + r); ++yy)
      for (int xx = std::max(0, x - r); xx <= std::min(n - 1, x + r); ++xx)
        if ((xx - x) * (xx - x) + (yy - y) * (yy - y) <= r * r)
          c[xx + yy * n] = CellClass::Obstacle;
  }
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 30; ++x) {
      c[x + y * n] = CellClass::Drivable;
      c[(n - 1 - x) + (n - 1 - y) * n] = CellClass::Drivable;
    }
  return c;
}

// Textbook inflation: for every seed cell, mark every cell within the avoid radius.
std::size_t stampInflation(const std::vector<CellClass>& c, int n, double rCells) {
  std::vector<std::uint8_t> inflated(c.size(), 0);
  const int r = static_cast<int>(std::floor(rCells));
  const double r2 = rCells * rCells;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      if (c[x + y * n] != CellClass::Obstacle) continue;
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx)
          if (dx * dx + dy * dy <= r2 && x + dx >= 0 && y + dy >= 0 && x + dx < n && y + dy < n)
            inflated[(x + dx) + (y + dy) * n] = 1;
    }
  return static_cast<std::size_t>(std::count(inflated.begin(), inflated.end(), 1));
}

struct AnchorResult {
  double cost = std::numeric_limits<double>::infinity();
  std::size_t expanded = 0;
};

// Textbook search on the same cost model; heuristic == false gives Dijkstra.
AnchorResult textbookSearch(const CostGrid& g, int sx, int sy, int gx, int gy, bool heuristic) {
  const int w = g.width(), h = g.height();
  std::vector<double> dist(static_cast<std::size_t>(w) * h,
                           std::numeric_limits<double>::infinity());
  std::vector<bool> closed(dist.size(), false);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
  auto hfun = [&](int x, int y) {
    if (!heuristic) return 0.0;
    const int ax = std::abs(x - gx), ay = std::abs(y - gy);
    return std::max(ax, ay) - std::min(ax, ay) + kSqrt2 * std::min(ax, ay);
  };
  AnchorResult r;
  dist[sx + sy * w] = 0;
  pq.push({hfun(sx, sy), sx + sy * w});
  while (!pq.empty()) {
    const int u = pq.top().second;
    pq.pop();
    if (closed[u]) continue;
    closed[u] = true;
    ++r.expanded;
    const int x = u % w, y = u / w;
    if (x == gx && y == gy) {
      r.cost = dist[u] * g.resolution();
      return r;
    }
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy) continue;
        const int nx = x + dx, ny = y + dy;
        if (g.blocked(nx, ny)) continue;
        if (dx && dy && (g.blocked(x + dx, y) || g.blocked(x, y + dy))) continue;
        const double nd = dist[u] + (dx && dy ? kSqrt2 : 1.0) * 0.5 *
                                        (double(g.costFactor(x, y)) + g.costFactor(nx, ny));
        const int v = nx + ny * w;
        if (nd < dist[v]) {
          dist[v] = nd;
          pq.push({nd + hfun(nx, ny), v});
        }
      }
  }
  return r;
}

void runScenario(const char* name, const std::vector<CellClass>& classes, int n, int repeats,
                 const std::string& pngDir) {
  const double res = 0.1;
  CostParams p;
  p.robotRadius = 0.3;
  p.avoidWidth = 0.3;
  p.avoidCost = 2.0;
  p.unknown = UnknownPolicy::Avoid;
  p.unknownCost = 1.0;

  std::printf("\n== %s: %d x %d cells at %.2f m, robot radius %.2f m, avoid zone %.2f m\n", name, n,
              n, res, p.robotRadius, p.avoidWidth);
  CostGrid grid;
  const double tFresh =
      timeIt(repeats, [&] { grid = CostGrid::fromClasses(classes, n, n, res, 0, 0, p); });
  // Re-inflating a grid in place, as a planner does when the map is republished.
  const double tInflate = timeIt(repeats, [&] { grid.update(classes, n, n, res, 0, 0, p); });
  std::size_t stamped = 0;
  const double tStamp = timeIt(std::max(1, repeats / 2), [&] {
    stamped = stampInflation(classes, n, (p.robotRadius + p.avoidWidth) / res + 1e-9);
  });
  const std::size_t ours =
      grid.count(Zone::Obstacle) + grid.count(Zone::Safe) + grid.count(Zone::Avoid);
  std::printf("inflation   anchor (disc stamping)      %8.2f ms\n", tStamp * 1e3);
  std::printf("            ours, new grid              %8.2f ms   ratio %.1fx\n", tFresh * 1e3,
              tStamp / tFresh);
  std::printf(
      "            ours, grid updated in place %8.2f ms   ratio %.1fx   "
      "[cells inflated: %zu vs %zu%s]\n",
      tInflate * 1e3, tStamp / tInflate, stamped, ours,
      stamped == ours ? ", equal" : ", DIFFERENT");

  const Point start(1.05, 1.05), goal((n - 10) * res + 0.05, (n - 10) * res + 0.05);
  int sx, sy, gx, gy;
  grid.cellOf(start.x, start.y, sx, sy);
  grid.cellOf(goal.x, goal.y, gx, gy);
  SearchResult search;
  const double tCold = timeIt(repeats, [&] { search = searchAStar(grid, sx, sy, gx, gy, 60.0); });
  SearchWorkspace workspace;
  const double tOurs =
      timeIt(repeats, [&] { search = searchAStar(grid, sx, sy, gx, gy, 60.0, &workspace); });
  AnchorResult astar, dijkstra;
  const double tAStar =
      timeIt(repeats, [&] { astar = textbookSearch(grid, sx, sy, gx, gy, true); });
  const double tDijkstra = timeIt(std::max(1, repeats / 2),
                                  [&] { dijkstra = textbookSearch(grid, sx, sy, gx, gy, false); });
  if (search.status != SearchStatus::Found) {
    std::printf("A* found no path (status %d)\n", static_cast<int>(search.status));
    return;
  }
  std::printf("search      anchor Dijkstra        %8.2f ms (%zu expanded, cost %.4f m)\n",
              tDijkstra * 1e3, dijkstra.expanded, dijkstra.cost);
  std::printf("            anchor textbook A*     %8.2f ms (%zu expanded, cost %.4f m)\n",
              tAStar * 1e3, astar.expanded, astar.cost);
  std::printf("            ours A*, new workspace %8.2f ms   ratio vs textbook A* %.2fx\n",
              tCold * 1e3, tAStar / tCold);
  std::printf(
      "            ours A*, reused        %8.2f ms (%zu expanded, cost %.4f m)   "
      "ratio vs Dijkstra %.2fx, vs textbook A* %.2fx\n",
      tOurs * 1e3, search.expanded, search.cost, tDijkstra / tOurs, tAStar / tOurs);

  GridPlan plan;
  const double tPlan = timeIt(
      repeats, [&] { plan = planOnGrid(grid, start, goal, 60.0, SmoothingParams{}, &workspace); });
  std::printf(
      "full plan   ours (A* + spline + re-check) %8.2f ms   raw %.2f m -> smoothed %.2f m, "
      "%zu base points, %zu added back, %zu linear stretches\n",
      tPlan * 1e3, plan.rawLength, plan.length, plan.smoothing.basePoints, plan.smoothing.addedBack,
      plan.smoothing.linearSegments);
  std::printf("targets     inflation < 10 ms: %s   A* < 50 ms: %s\n",
              tInflate < 0.010 ? "met" : "MISSED", tOurs < 0.050 ? "met" : "MISSED");
  if (!pngDir.empty()) {
    const std::string file = pngDir + "/bench_" + name + ".png";
    const strata::PlanResult shown = toPlanResult(plan);
    if (!renderPlan(grid, &shown, start, goal, 1, name).saveToFile(file))
      std::fprintf(stderr, "cannot write %s\n", file.c_str());
    else
      std::printf("picture     %s\n", file.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 7;
  unsigned seed = 1;
  std::string pngDir;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc)
      repeats = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc)
      seed = static_cast<unsigned>(std::strtoul(argv[++i], nullptr, 10));
    else if (!std::strcmp(argv[i], "--png") && i + 1 < argc)
      pngDir = argv[++i];
    else if (!std::strcmp(argv[i], "--wall"))
      g_wall = true;
    else {
      std::fprintf(stderr, "usage: %s [--repeats N] [--seed S] [--png DIR] [--wall]\n", argv[0]);
      return 2;
    }
  }
  std::printf("grid_astar benchmark: median of %d runs, %s, seed %u\n", repeats,
              g_wall ? "wall time" : "thread CPU time", seed);
  const int n = 1000;
  std::mt19937 rng(seed);
  runScenario("city", cityMap(n, rng), n, repeats, pngDir);
  runScenario("random_discs", randomMap(n, rng), n, repeats, pngDir);
  return 0;
}
