// Synthetic cell classifications for the tests of strata::grid and of the planners on it
// (grid_astar, ompl_planner): empty grids, rectangles, random obstacle maps, the plugin tests'
// room as an MRPT occupancy grid, and a dense point-sampling check of a polyline that is
// independent of grid::segmentFree().
#pragma once

#include <strata/grid/cost_grid.h>
#include <strata/grid/segment_check.h>

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

namespace strata::grid::testing {

inline std::vector<CellClass> emptyClasses(int w, int h) {
  return std::vector<CellClass>(static_cast<std::size_t>(w) * h, CellClass::Drivable);
}

inline void setRect(std::vector<CellClass>& c, int w, int x0, int y0, int x1, int y1, CellClass v) {
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) c[x + y * w] = v;
}

/// The planners' plugin-test room as an MRPT occupancy grid: 10 m x 8 m at 0.1 m, free inside
/// (p(occupied) 0.05), walls round it and a dividing wall at x in [5.0, 5.1) with a door at y in
/// [5.1, 6.2]; with `unknownPatch`, the cells of [7, 9) x [1, 2) m unknown (0.5).
inline std::shared_ptr<mrpt::maps::COccupancyGridMap2D> roomOccupancyMap(bool unknownPatch) {
  auto m = std::make_shared<mrpt::maps::COccupancyGridMap2D>(0, 10, 0, 8, 0.1f);
  m->fill(0.95f);  // MRPT cells hold p(free)
  for (unsigned x = 0; x < m->getSizeX(); ++x) {
    m->setCell(x, 0, 0.02f);
    m->setCell(x, m->getSizeY() - 1, 0.02f);
  }
  for (unsigned y = 0; y < m->getSizeY(); ++y) {
    m->setCell(0, y, 0.02f);
    m->setCell(m->getSizeX() - 1, y, 0.02f);
    if (y < 50 || y > 62) m->setCell(50, y, 0.02f);
  }
  if (unknownPatch)
    for (unsigned x = 70; x < 90; ++x)
      for (unsigned y = 10; y < 20; ++y) m->setCell(x, y, 0.5f);
  return m;
}

inline CostParams noInflation() {
  CostParams p;
  p.robotRadius = 0;
  p.avoidWidth = 0;
  return p;
}

/// Rectangles and discs of obstacles, with every fourth shape unknown when `unknown`.
inline std::vector<CellClass> randomMap(std::mt19937& rng, int w, int h, int shapes, bool unknown) {
  auto c = emptyClasses(w, h);
  std::uniform_int_distribution<int> ux(0, w - 1), uy(0, h - 1), us(1, std::max(2, w / 8));
  for (int i = 0; i < shapes; ++i) {
    const int x = ux(rng), y = uy(rng), sx = us(rng), sy = us(rng);
    const CellClass v = unknown && (i % 4 == 3) ? CellClass::Unknown : CellClass::Obstacle;
    if (i % 2 == 0) {
      setRect(c, w, x, y, std::min(w - 1, x + sx), std::min(h - 1, y + sy), v);
    } else {
      for (int yy = std::max(0, y - sx); yy <= std::min(h - 1, y + sx); ++yy)
        for (int xx = std::max(0, x - sx); xx <= std::min(w - 1, x + sx); ++xx)
          if ((xx - x) * (xx - x) + (yy - y) * (yy - y) <= sx * sx) c[xx + yy * w] = v;
    }
  }
  return c;
}

/// Every point sampled every res/20 along the polyline lies in a traversable cell.
inline bool denseSampleFree(const CostGrid& g, const std::vector<Point>& path) {
  const double step = g.resolution() / 20;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double len = std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
    const int m = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int k = 0; k <= m; ++k) {
      const double u = double(k) / m;
      int cx, cy;
      g.cellOf(path[i - 1].x + u * (path[i].x - path[i - 1].x),
               path[i - 1].y + u * (path[i].y - path[i - 1].y), cx, cy);
      if (g.blocked(cx, cy)) return false;
    }
  }
  return true;
}

}  // namespace strata::grid::testing
