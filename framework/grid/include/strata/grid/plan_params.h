/// @file plan_params.h
/// The parameters every planner on a grid product shares (grid_astar, ompl_planner, planners
/// written out of tree): the product, start and goal, and the cost grid (classification
/// thresholds, safe and avoid zones, unknown cells) — declared, read and checked once so every
/// planner applies exactly the same validity rule under the same names and defaults; the zone
/// group is also the mapper's that publishes a CostGrid (colored_2d_map). And the glue they
/// share: the product they need, the request, the grid planned on (published, or rebuilt from an
/// occupancy product), the zone counts of report().
#pragma once

#include <strata/grid/cost_grid.h>
#include <strata/param_binding.h>
#include <strata/params.h>
#include <strata/planner.h>
#include <strata/plugin.h>
#include <strata/products.h>

#include <mrpt/poses/CPose2D.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace strata::grid {

struct GridPlanSettings {
  std::string map;  ///< product name
  /// `map` names a published CostGrid (namesCostGrid()): it is planned on as published, and the
  /// planner's own cost parameters are unused (`cost` keeps its defaults).
  bool costGridMap = false;
  mrpt::poses::CPose2D start, goal;  ///< map frame: metres, radians (heading unused)
  CostParams cost;
};

/// The request keys, bound to GridPlanSettings: map, start, goal (all required).
const ParamBinding<GridPlanSettings>& gridRequestBinding();
/// The zones of the robot, bound to CostParams (defaults: `CostParams{}`): robot_radius,
/// avoid_zone, avoid_cost, unknown, unknown_cost (the mapper that publishes a CostGrid, and
/// planners that inflate an occupancy grid).
const ParamBinding<CostParams>& zoneBinding();
/// How an occupancy grid's cells are classified: occupied_threshold, free_threshold.
const ParamBinding<CostParams>& cellClassBinding();
/// Both groups, as a planner declares them: zones, then thresholds.
const ParamBinding<CostParams>& costGridBinding();

/// The bindings' declare() for a planner's schema (in this order: request, cost grid).
void declareGridRequestParams(ParamSchema& schema);
void declareZoneParams(ParamSchema& schema);
void declareCellClassParams(ParamSchema& schema);
void declareCostGridParams(ParamSchema& schema);

/// The zone group read into `cost` (thresholds untouched).
void readZoneParams(const Params& params, CostParams& cost);

/// Reads and checks the request and, unless `map` names a cost grid, the cost grid's parameters;
/// throws ConfigError naming `configFile`, the section and key. With a cost grid as the map, a
/// cost key the section gives is a ConfigError naming the key, whatever its value (the robot
/// and its zones are stated once, at the grid's publisher; Params::given()).
GridPlanSettings readGridPlanParams(const Params& params, const std::string& configFile);

/// The cost keys a planner does not use with these settings (all of them beside a cost grid,
/// else none): what its Plugin::unusedKeys() returns, so config.ini leaves them out.
std::vector<std::string> unusedCostKeys(const GridPlanSettings& settings);

/// The glue every grid planner shares: the product it needs (a CostGrid or a
/// COccupancyGridMap2D), its configured request and the zone counts for report().
std::vector<ProductDecl> gridProductNeeds(const GridPlanSettings& settings);
PlanRequest configuredPlanRequest(const GridPlanSettings& settings, double timeBudget);

/// The cost grid a grid planner plans on, refreshed at every plan() so that a map republished
/// between plans is honoured: the published CostGrid itself when the map names one (shared, not
/// copied), otherwise the planner's own, rebuilt in place from the occupancy product with its
/// cost parameters (no allocation when the size is unchanged).
class PlanningGrid {
 public:
  /// Fetch or rebuild; returns the seconds it took. Throws Error when the product is missing.
  double update(const Products& products, const GridPlanSettings& settings,
                const std::string& consumer);

  /// The grid of the last update(), or nullptr before the first.
  const CostGrid* get() const { return published_ ? published_.get() : own_ ? &*own_ : nullptr; }
  const CostGrid& operator*() const { return *get(); }
  const CostGrid* operator->() const { return get(); }
  explicit operator bool() const { return get() != nullptr; }
  /// True when the last update() took a published CostGrid (no inflation here).
  bool published() const { return published_ != nullptr; }

 private:
  std::shared_ptr<const CostGrid> published_;
  std::optional<CostGrid> own_;
};

/// Zone counts and the inflation time of the grid planned on, and whether this planner inflated
/// it ("inflated") or planned on a published one ("published": its publisher's inflation time).
void reportCostGrid(const PlanningGrid& grid, Report& report);

}  // namespace strata::grid
