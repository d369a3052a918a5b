#include "grid_planner.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

namespace strata::grid_astar {

const char* statusName(GridPlanStatus s) {
  switch (s) {
    case GridPlanStatus::Found:
      return "found";
    case GridPlanStatus::NoPath:
      return "no_path";
    case GridPlanStatus::Timeout:
      return "timeout";
    case GridPlanStatus::InvalidStart:
      return "invalid_start";
    case GridPlanStatus::InvalidGoal:
      return "invalid_goal";
    case GridPlanStatus::OutsideMap:
      return "outside_map";
  }
  return "unknown";
}

double polylineLength(const std::vector<Point>& p) {
  double s = 0;
  for (std::size_t i = 1; i < p.size(); ++i)
    s += std::hypot(p[i].x - p[i - 1].x, p[i].y - p[i - 1].y);
  return s;
}

namespace {

std::string describeZone(Zone z) {
  switch (z) {
    case Zone::Obstacle:
      return "an obstacle cell";
    case Zone::UnknownLethal:
      return "an unknown cell (unknown cells are lethal)";
    case Zone::Safe:
      return "the safe zone (within the robot radius of an obstacle)";
    default:
      return "a traversable cell";
  }
}

std::string fmtPoint(const Point& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f)", p.x, p.y);
  return buf;
}

std::string fmtBounds(const CostGrid& g) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "x [%.3f, %.3f), y [%.3f, %.3f)", g.xMin(), g.xMax(), g.yMin(),
                g.yMax());
  return buf;
}

}  // namespace

EndpointCheck checkEndpoints(const CostGrid& grid, const Point& start, const Point& goal) {
  EndpointCheck c;
  if (!grid.containsPoint(start.x, start.y)) {
    c.status = GridPlanStatus::OutsideMap;
    c.message = "start " + fmtPoint(start) + " is outside the map, " + fmtBounds(grid);
    return c;
  }
  if (!grid.containsPoint(goal.x, goal.y)) {
    c.status = GridPlanStatus::OutsideMap;
    c.message = "goal " + fmtPoint(goal) + " is outside the map, " + fmtBounds(grid);
    return c;
  }
  grid.cellOf(start.x, start.y, c.sx, c.sy);
  grid.cellOf(goal.x, goal.y, c.gx, c.gy);
  if (grid.blocked(c.sx, c.sy)) {
    c.status = GridPlanStatus::InvalidStart;
    c.message = "start " + fmtPoint(start) + " lies in " + describeZone(grid.zone(c.sx, c.sy));
  } else if (grid.blocked(c.gx, c.gy)) {
    c.status = GridPlanStatus::InvalidGoal;
    c.message = "goal " + fmtPoint(goal) + " lies in " + describeZone(grid.zone(c.gx, c.gy));
  }
  return c;
}

GridPlan planOnGrid(const CostGrid& grid, const Point& start, const Point& goal, double timeBudget,
                    const SmoothingParams& smoothing, SearchWorkspace* workspace) {
  GridPlan plan;
  const EndpointCheck ends = checkEndpoints(grid, start, goal);
  if (ends.status != GridPlanStatus::Found) {
    plan.status = ends.status;
    plan.message = ends.message;
    return plan;
  }
  const int sx = ends.sx, sy = ends.sy, gx = ends.gx, gy = ends.gy;
  if (static_cast<double>(grid.width() + 2) * (grid.height() + 2) >
      static_cast<double>(std::numeric_limits<std::uint32_t>::max())) {
    plan.status = GridPlanStatus::NoPath;
    plan.message = "the grid has more than 2^32 cells; A* indexes cells with 32 bits";
    return plan;
  }

  const SearchResult s = searchAStar(grid, sx, sy, gx, gy, timeBudget, workspace);
  plan.expanded = s.expanded;
  plan.searchSeconds = s.seconds;
  if (s.status == SearchStatus::Timeout) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "A* ran out of its %.3f s budget after %zu expansions",
                  timeBudget, s.expanded);
    plan.status = GridPlanStatus::Timeout;
    plan.message = buf;
    return plan;
  }
  if (s.status == SearchStatus::NoPath) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "the goal is not reachable: all %zu cells reachable from the start were "
                  "expanded (lethal cells, safe zone and map borders enclose it)",
                  s.expanded);
    plan.status = GridPlanStatus::NoPath;
    plan.message = buf;
    return plan;
  }

  plan.cost = s.cost;
  plan.rawPath.reserve(s.cells.size());
  for (const auto& c : s.cells)
    plan.rawPath.emplace_back(grid.centreX(c.first), grid.centreY(c.second));
  // Waypoints: the exact ends replace the centres of their own cells (a segment from anywhere
  // in a cell to the centre of an 8-neighbour stays in cells A* checked).
  std::vector<Point> waypoints = plan.rawPath;
  if (waypoints.size() == 1) {
    waypoints = {start, goal};
  } else {
    waypoints.front() = start;
    waypoints.back() = goal;
  }
  plan.rawLength = polylineLength(waypoints);

  const auto t0 = std::chrono::steady_clock::now();
  plan.smoothing = smoothPath(grid, waypoints, smoothing);
  plan.smoothingSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!plan.smoothing.clean) {
    // Only reachable if the grid changed under the search; never hand out a colliding path.
    plan.status = GridPlanStatus::NoPath;
    plan.message = "internal: the A* waypoint polyline failed the collision re-check";
    plan.rawPath.clear();
    return plan;
  }
  plan.path = std::move(plan.smoothing.path);
  plan.smoothing.path.clear();
  plan.length = polylineLength(plan.path);
  plan.status = GridPlanStatus::Found;
  return plan;
}

}  // namespace strata::grid_astar
