/// @file render.h
/// Picture of a plan like the paper's Fig. 8 (right): obstacles black, safe zone red, avoid zone
/// green, the path blue, with a legend, a scale bar and the resolution. And the path CSV text.
#pragma once

#include "grid_planner.h"

#include <mrpt/img/CImage.h>

#include <string>
#include <vector>

namespace strata::grid_astar {

/// Render the grid's zones (one `cellPixels`-square block per cell, north up) and, when `plan`
/// is given, its raw cell path (light blue) and smoothed path (blue), start and goal (all three
/// left out without a plan); a legend
/// panel under the map names the colours and carries a scale bar, the resolution and `caption`.
/// Legend names of the two path lines (other planners draw their own states and paths).
struct PlanLegend {
  std::string rawPath = "A* cells";
  std::string path = "path (spline)";
};
mrpt::img::CImage renderPlan(const CostGrid& grid, const GridPlan* plan, const Point& start,
                             const Point& goal, int cellPixels, const std::string& caption,
                             const PlanLegend& legend = PlanLegend());

/// The grid's zones alone (no plan, start or goal), with the same legend, scale bar and caption.
mrpt::img::CImage renderZones(const CostGrid& grid, int cellPixels, const std::string& caption);

/// "x,y" header and one "x,y" line per point (metres, map frame, 6 decimals).
std::string pathCsv(const std::vector<Point>& points);

}  // namespace strata::grid_astar
