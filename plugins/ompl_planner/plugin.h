/// @file plugin.h
/// `ompl_planner`: the Planner glue around strata::grid's cost grid and OMPL's sampling planners.
#pragma once

#include "sampling_planner.h"

#include <strata/grid/cost_grid.h>
#include <strata/grid/plan_params.h>
#include <strata/params.h>
#include <strata/planner.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace strata::ompl_planner {

/// The planner's own settings (beside grid::GridPlanSettings); the initializers are the defaults.
struct OmplSettings {
  SamplingParams sampling;  ///< its seed is set per plan from `seed`
  double timeBudget = 1;    ///< s, for the cost grid, the reachability check and the search
  std::uint32_t seed = 0;   ///< 0: the run's seed
  int cellPixels = 2;       ///< plan.png pixels per grid cell
};

/// Plans on a grid product with grid_astar's classification, safe and avoid zones and validity
/// rule, through OMPL 1.5 (RRT*, PRM*, RRT-Connect, BIT*, informed RRT*), then OMPL's path
/// simplifier and grid_astar's collision re-check. The map is a mapper's published CostGrid
/// (`<instance>.costgrid`) or a COccupancyGridMap2D inflated here with this planner's cost keys.
///
/// The robot is a point on the inflated grid (headings unused). The grid is fetched or rebuilt
/// from the product at every plan(). save() plans the configured request if the host has not called
/// plan(). The seed is the run's seed unless `seed` is set.
class OmplPlanner : public Planner {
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

  const grid::PlanningGrid& lastGrid() const { return grid_; }
  const std::optional<SamplingPlan>& lastPlan() const { return last_; }
  /// The seed given to OMPL by the last plan().
  std::uint32_t lastSeed() const { return lastSeed_; }

 private:
  grid::GridPlanSettings settings_;
  OmplSettings options_;

  grid::PlanningGrid grid_;
  std::optional<SamplingPlan> last_;
  PlanResult lastResult_;  // last_ as the SDK type (for the picture)
  PlanRequest lastRequest_;
  std::uint32_t lastSeed_ = 0;
  std::size_t plans_ = 0;
  double costGridSeconds_ = 0, totalSeconds_ = 0;
};

}  // namespace strata::ompl_planner
