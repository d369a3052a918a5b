/// @file plugin.h
/// `grid_astar`: the Planner glue around the cost grid, A* and spline core.
#pragma once

#include "grid_planner.h"

#include <strata/grid/cost_grid.h>
#include <strata/grid/plan_params.h>
#include <strata/params.h>
#include <strata/planner.h>

#include <optional>
#include <string>
#include <vector>

namespace strata::grid_astar {

/// The planner's own settings (beside grid::GridPlanSettings); the initializers are the defaults.
struct AStarSettings {
  double timeBudget = 1;  ///< s, for the cost grid and the search
  SmoothingParams smoothing;
  int cellPixels = 2;  ///< plan.png pixels per grid cell
};

/// Plans on a grid product: obstacle / drivable / unknown cells, safe and avoid zones,
/// 8-connected A*, centripetal Catmull-Rom spline re-checked against lethal cells. The map is a
/// mapper's published CostGrid (`<instance>.costgrid`, its robot and zones) or a
/// COccupancyGridMap2D this planner classifies and inflates with its own cost parameters.
///
/// The robot is a point on the inflated grid (its heading in start and goal is not used).
/// The grid is fetched or rebuilt from the product at every plan() so that a map republished
/// between plans is honoured. save() plans the configured request if the host has not called
/// plan().
class GridAStarPlanner : public Planner {
 public:
  static ParamSchema schema();

  void configure(const Params& params) override;
  /// The cost keys beside a published cost grid (grid::unusedCostKeys()).
  std::vector<std::string> unusedKeys() const override;
  std::vector<ProductDecl> needs() const override;
  /// The last plan, as planProductName(instance) (strata/planner.h).
  std::vector<ProductDecl> provides() const override;
  PlanResult plan(const PlanRequest& request) override;
  PlanRequest configuredRequest() const override;
  void save() override;
  Report report() const override;

  /// The cost grid of the last plan() (for tests and tools), if any.
  const grid::PlanningGrid& lastGrid() const { return grid_; }
  const std::optional<GridPlan>& lastPlan() const { return last_; }

 private:
  grid::GridPlanSettings settings_;
  AStarSettings options_;

  SearchWorkspace workspace_;
  grid::PlanningGrid grid_;
  std::optional<GridPlan> last_;
  PlanResult lastResult_;  // last_ as the SDK type (for the picture)
  PlanRequest lastRequest_;
  double costGridSeconds_ = 0, totalSeconds_ = 0;
};

}  // namespace strata::grid_astar
