/// @file grid_planner.h
/// Plan between two metric points on a CostGrid: validate the ends, run A*, smooth the cell
/// path into a spline and re-check it (paper 001, III.B and IV.B).
#pragma once

#include "astar.h"
#include "cost_grid.h"
#include "smoothing.h"

#include <string>
#include <vector>

namespace strata::grid_astar {

enum class GridPlanStatus { Found, NoPath, Timeout, InvalidStart, InvalidGoal, OutsideMap };

/// "found", "no_path", "timeout", "invalid_start", "invalid_goal", "outside_map".
const char* statusName(GridPlanStatus s);

struct GridPlan {
  GridPlanStatus status = GridPlanStatus::NoPath;
  std::string message;         ///< why, for anything but Found
  std::vector<Point> rawPath;  ///< centres of the A* cells, start cell to goal cell
  std::vector<Point> path;     ///< exact start, smoothed spline samples, exact goal
  double rawLength = 0;        ///< metres, of the polyline start, cell centres, goal
  double length = 0;           ///< metres, of `path`
  double cost = 0;             ///< A* cost (metres weighted by the cost factors)
  std::size_t expanded = 0;
  double searchSeconds = 0;  ///< A* only
  double smoothingSeconds = 0;
  SmoothingResult smoothing;  ///< statistics (its `path` is moved into `path`)
};

/// Length of a polyline, metres.
double polylineLength(const std::vector<Point>& p);

/// Start and goal checked before any search (shared by every planner on a CostGrid): both inside
/// the map and on traversable cells. `status` is Found when they are, with their cells; else the
/// status to report and a message naming the point and what it lies in.
struct EndpointCheck {
  GridPlanStatus status = GridPlanStatus::Found;
  std::string message;
  int sx = 0, sy = 0, gx = 0, gy = 0;
};
EndpointCheck checkEndpoints(const CostGrid& grid, const Point& start, const Point& goal);

/// Plan from `start` to `goal` (metres, map frame). OutsideMap when either is off the grid
/// (start checked first), InvalidStart / InvalidGoal when its cell is lethal (an obstacle, the
/// safe zone, or unknown under UnknownPolicy::Lethal), NoPath when A* exhausts the reachable
/// cells, Timeout when the search exceeds `timeBudget` seconds. Never throws for these.
/// `workspace` (optional) is reused by A* between calls.
GridPlan planOnGrid(const CostGrid& grid, const Point& start, const Point& goal, double timeBudget,
                    const SmoothingParams& smoothing, SearchWorkspace* workspace = nullptr);

}  // namespace strata::grid_astar
