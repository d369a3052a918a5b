/// @file campus_score.h
/// A grid map scored against a sim_world's true 2D occupancy (occupancy.h), shared by
/// test_colored_2d_map_campus and bench_colored_2d_map. Cells are read as grid_astar reads them
/// by default: p(occupied) > 0.65 obstacle, < 0.4 drivable, unknown between.
#pragma once

#include "sim_world/occupancy.h"

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <cstdio>
#include <stdexcept>
#include <string>

namespace strata::colored_2d_map::scoring {

using namespace strata::sim_world;

/// Figures of a grid against the truth of the column between hMin and robotHeight above the
/// ground (`low`), and of canopies and overhangs above the robot (`high`), cells aligned (both
/// from the grid's corner). Obstacle precision counts a true cell within one cell; recall is
/// over the visible true surface: truly occupied cells beside a truly free cell that the grid
/// calls drivable.
struct Score {
  std::size_t obstacle = 0, obstacleExact = 0, obstacleNear = 0;
  std::size_t visibleTrue = 0, visibleFound = 0;
  std::size_t drivable = 0, drivableOccupied = 0;
  std::size_t drivableOccupiedByClass[256] = {};
  std::size_t unguardedByClass[256] = {};
  std::size_t drivableOccupiedUnguarded = 0;  ///< farther than 4 cells from an obstacle cell
  std::size_t overheadOnly = 0, overheadSwept = 0, overheadObstacle = 0;
  double precisionExact() const { return obstacle ? double(obstacleExact) / obstacle : 0; }
  double precision() const { return obstacle ? double(obstacleNear) / obstacle : 0; }
  double recall() const { return visibleTrue ? double(visibleFound) / visibleTrue : 0; }
};

inline Score score(const mrpt::maps::COccupancyGridMap2D& grid, const World& world, double hMin,
                   double robotHeight) {
  const double res = grid.getResolution();
  const double x0 = grid.getXMin(), y0 = grid.getYMin();
  const int w = static_cast<int>(grid.getSizeX()), h = static_cast<int>(grid.getSizeY());
  const double x1 = x0 + w * res, y1 = y0 + h * res;
  const CellGrid2D low = trueOccupancy2D(world, x0, y0, x1, y1, res, hMin, robotHeight, true);
  ClassMask overheadClasses;
  overheadClasses.include.fill(false);
  overheadClasses.include[kVegetation] = overheadClasses.include[kOverhang] = true;
  const CellGrid2D high =
      trueOccupancy2D(world, x0, y0, x1, y1, res, robotHeight, 20.0, true, overheadClasses);
  if (low.nx != w || low.ny != h) throw std::logic_error("truth and grid cells differ");

  auto pOcc = [&](int cx, int cy) { return 1.0 - grid.getCell(cx, cy); };
  auto isObstacle = [&](int cx, int cy) { return pOcc(cx, cy) > 0.65; };
  auto isDrivable = [&](int cx, int cy) { return pOcc(cx, cy) < 0.4; };
  auto trulyLow = [&](int cx, int cy) {
    return cx >= 0 && cy >= 0 && cx < w && cy < h && low.at(cx, cy) != kNone;
  };
  auto lowWithin = [&](int cx, int cy, int r) {
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (trulyLow(cx + dx, cy + dy)) return true;
    return false;
  };
  auto obstacleWithin = [&](int cx, int cy, int r) {
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const int x = cx + dx, y = cy + dy;
        if (x >= 0 && y >= 0 && x < w && y < h && isObstacle(x, y)) return true;
      }
    return false;
  };

  Score s;
  for (int cy = 0; cy < h; ++cy)
    for (int cx = 0; cx < w; ++cx) {
      const bool obstacle = isObstacle(cx, cy), drivable = isDrivable(cx, cy);
      const bool trueLow = trulyLow(cx, cy);
      if (obstacle) {
        ++s.obstacle;
        s.obstacleExact += trueLow;
        s.obstacleNear += lowWithin(cx, cy, 1);
      }
      if (drivable) {
        ++s.drivable;
        s.drivableOccupied += trueLow;
        if (trueLow) {
          ++s.drivableOccupiedByClass[low.at(cx, cy)];
          if (!obstacleWithin(cx, cy, 4)) {
            ++s.drivableOccupiedUnguarded;
            ++s.unguardedByClass[low.at(cx, cy)];
          }
        }
      }
      // A visible true surface: a truly occupied cell beside (4-neighbour) a truly free cell
      // the robot's rays swept (drivable in our grid).
      if (trueLow) {
        bool visible = false;
        const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (const auto& d : nb) {
          const int x = cx + d[0], y = cy + d[1];
          if (x >= 0 && y >= 0 && x < w && y < h && !trulyLow(x, y) && isDrivable(x, y))
            visible = true;
        }
        if (visible) {
          ++s.visibleTrue;
          s.visibleFound += obstacleWithin(cx, cy, 1);
        }
      }
      // Under a canopy or the cross bar, with nothing lower than the robot within 2 cells.
      if (high.at(cx, cy) != kNone && !lowWithin(cx, cy, 2)) {
        ++s.overheadOnly;
        s.overheadSwept += drivable;
        s.overheadObstacle += obstacle;
      }
    }
  return s;
}

inline void print(const std::string& what, const Score& s) {
  std::printf(
      "%s: %zu obstacle cells; precision %.4f (exact cell %.4f); recall of the visible true "
      "surface %.4f (%zu / %zu); drivable %zu, truly occupied %zu (%.4f %%); overhead-only "
      "cells %zu, swept %zu, obstacle %zu\n",
      what.c_str(), s.obstacle, s.precision(), s.precisionExact(), s.recall(), s.visibleFound,
      s.visibleTrue, s.drivable, s.drivableOccupied,
      s.drivable ? 100.0 * s.drivableOccupied / s.drivable : 0.0, s.overheadOnly, s.overheadSwept,
      s.overheadObstacle);
  std::printf("drivable but truly occupied, by class:");
  for (int c = 0; c < 256; ++c)
    if (s.drivableOccupiedByClass[c])
      std::printf(" %s %zu", className(static_cast<ClassId>(c)), s.drivableOccupiedByClass[c]);
  std::printf("; farther than 4 cells from an obstacle cell: %zu (", s.drivableOccupiedUnguarded);
  for (int c = 0; c < 256; ++c)
    if (s.unguardedByClass[c])
      std::printf(" %s %zu", className(static_cast<ClassId>(c)), s.unguardedByClass[c]);
  std::printf(" )\n");
}

}  // namespace strata::colored_2d_map::scoring
