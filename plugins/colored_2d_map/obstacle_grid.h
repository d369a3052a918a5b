/// @file obstacle_grid.h
/// The grid map of the urban paper's path planning ([urban] Sec. III-B and IV-B, Fig. 8
/// right), made from the obstacle points of the Colored 2D map: "We differ between obstacle
/// grids, drivable grids and unknown grids."
///
/// The paper does not say how drivable cells are found. Here: a cell is an obstacle when at
/// least `minHits` obstacle points fall into it; otherwise it is drivable when at least
/// `minPasses` obstacle-scan rays swept it — a ray sweeps the cells from the scan's origin to
/// its obstacle point (that cell excluded), or, without an obstacle, to `maxRange` (a virtual
/// obstacle scan reports the nearest obstacle of its vertical raw scan, so the space before it
/// is free of anything lower than the robot); all other cells are unknown.
#pragma once

#include "colored_map.h"

#include <strata/grid/cost_grid.h>  // CellClass: the planners' vocabulary

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace strata::colored_2d_map {

using grid::CellClass;

struct GridParams {
  double resolution = 0.1;  ///< m per cell
  /// Rays sweep free space up to this distance from the scan origin (m); obstacle points
  /// farther away still mark their cells.
  double maxRange = 20.0;
  bool sweepWithoutHit = true;       ///< rays without an obstacle sweep to maxRange (else nothing)
  int minHits = 1;                   ///< obstacle points needed to make a cell an obstacle
  int minPasses = 1;                 ///< ray passes needed to make a cell drivable
  double margin = 1.0;               ///< unknown border around everything swept or hit (m)
  std::int64_t maxCells = 20000000;  ///< larger grids are refused (std::length_error)

  /// Empty when usable, else what is wrong.
  std::string check() const;
};

/// The classified grid. Cell (cx, cy) covers [xMin + cx res, xMin + (cx + 1) res) and likewise
/// in y (the MRPT convention, y up); xMin = i0 res and yMin = j0 res, so cells of grids with the
/// same resolution line up with each other and with the map frame's origin.
struct ObstacleGrid {
  int width = 0, height = 0;
  int i0 = 0, j0 = 0;
  double resolution = 0.1;
  std::vector<std::uint32_t> hits;    ///< obstacle points per cell, index cx + cy * width
  std::vector<std::uint32_t> passes;  ///< ray passes per cell
  std::vector<CellClass> classes;
  std::size_t obstacleCells = 0, drivableCells = 0, unknownCells = 0;
  std::size_t sweptRays = 0, hitPoints = 0;

  double xMin() const { return i0 * resolution; }
  double yMin() const { return j0 * resolution; }
  double xMax() const { return (i0 + width) * resolution; }
  double yMax() const { return (j0 + height) * resolution; }
  std::size_t index(int cx, int cy) const {
    return static_cast<std::size_t>(cx) + static_cast<std::size_t>(cy) * width;
  }
  CellClass at(int cx, int cy) const { return classes[index(cx, cy)]; }
  /// Cell of a metric point (floor); may be outside the grid.
  void cellOf(double x, double y, int& cx, int& cy) const;
  bool inside(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width && cy < height; }
};

/// The map-frame box (xMin, yMin, xMax, yMax) a node's grid contribution covers: scan origin,
/// obstacle points and swept ray ends.
struct Box {
  double xMin = 0, yMin = 0, xMax = 0, yMax = 0;
  bool empty = true;
  void add(double x, double y);
  void add(const Box& b);
};
Box nodeReach(const NodeScans& node, const GridParams& p);

/// Cells of a box grown by the margin at the given resolution (what buildObstacleGrid allocates).
double cellsFor(const Box& box, const GridParams& p);

/// Classify the grid from the obstacle scans of every node with a pose. An empty map gives a
/// 1 x 1 unknown grid at the origin. Throws std::invalid_argument for unusable parameters and
/// std::length_error when the grid would exceed maxCells.
ObstacleGrid buildObstacleGrid(const ColoredMap& map, const GridParams& p);

/// Visit the cells a segment crosses, from the cell of (u0, v0) to the cell of (u1, v1), both
/// included, in order (coordinates in cells: u = (x - xMin) / resolution). Exact traversal: a
/// cell is visited when the segment passes through its interior (through a corner, one of the
/// two side cells). `visit(cx, cy)` returns false to stop. Returns the cells visited.
template <class Visit>
std::size_t traverseCells(double u0, double v0, double u1, double v1, Visit&& visit);

/// The grid as an MRPT occupancy grid with the same cells: obstacle p(occupied) = 1, drivable
/// 0, unknown 0.5 (so that any planner thresholds with free < 0.5 < occupied read the classes
/// back; grid_astar's defaults are 0.4 and 0.65).
std::shared_ptr<mrpt::maps::COccupancyGridMap2D> toOccupancyGrid(const ObstacleGrid& grid);

// ---------------------------------------------------------------------------------------------

template <class Visit>
std::size_t traverseCells(double u0, double v0, double u1, double v1, Visit&& visit) {
  int cx = static_cast<int>(std::floor(u0)), cy = static_cast<int>(std::floor(v0));
  const int ex = static_cast<int>(std::floor(u1)), ey = static_cast<int>(std::floor(v1));
  const double du = u1 - u0, dv = v1 - v0;
  const int sx = du > 0 ? 1 : (du < 0 ? -1 : 0);
  const int sy = dv > 0 ? 1 : (dv < 0 ? -1 : 0);
  const double inf = std::numeric_limits<double>::infinity();
  // Parameter t in [0, 1] along the segment at which the next x / y cell boundary is crossed.
  double tx = sx > 0 ? (cx + 1 - u0) / du : (sx < 0 ? (u0 - cx) / -du : inf);
  double ty = sy > 0 ? (cy + 1 - v0) / dv : (sy < 0 ? (v0 - cy) / -dv : inf);
  const double dtx = sx != 0 ? 1.0 / std::abs(du) : inf;
  const double dty = sy != 0 ? 1.0 / std::abs(dv) : inf;
  const int steps = std::abs(ex - cx) + std::abs(ey - cy);
  std::size_t visited = 1;
  if (!visit(cx, cy)) return visited;
  for (int i = 0; i < steps; ++i) {
    if (tx < ty) {
      cx += sx;
      tx += dtx;
    } else {
      cy += sy;
      ty += dty;
    }
    ++visited;
    if (!visit(cx, cy)) break;
  }
  return visited;
}

}  // namespace strata::colored_2d_map
