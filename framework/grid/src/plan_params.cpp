#include <strata/grid/plan_params.h>

#include <strata/errors.h>

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <chrono>

namespace strata::grid {

void declareGridRequestParams(ParamSchema& s) {
  s.required("map", ParamType::String)
      .describe(
          "Grid product to plan on: an occupancy grid (COccupancyGridMap2D, e.g. grid.grid), "
          "classified and inflated with this planner's cost keys, or a mapper's cost grid "
          "(<instance>.costgrid, e.g. colored.costgrid), planned on as published (its cost keys "
          "are then the mapper's, and these stay at their defaults)");
  s.required("start", ParamType::Pose2D)
      .unitIs("m, m, deg")
      .describe("Start pose in the map frame (heading unused)");
  s.required("goal", ParamType::Pose2D)
      .unitIs("m, m, deg")
      .describe("Goal pose in the map frame (heading unused)");
}

// [urban] Sec. III.B / IV.B: obstacle, drivable and unknown cells, safe and avoid zones.
void declareZoneParams(ParamSchema& s) {
  const CostParams c;
  s.real("robot_radius", c.robotRadius)
      .unitIs("m")
      .range(0, 100)
      .describe("Safe zone: cells whose centre is this close to an obstacle cell are lethal");
  s.real("avoid_zone", c.avoidWidth)
      .unitIs("m")
      .range(0, 100)
      .describe("Width of the avoid band beyond the safe zone (traversable at extra cost)");
  s.real("avoid_cost", c.avoidCost)
      .min(0)
      .describe("Extra cost per metre in the avoid band: its cells cost 1 + avoid_cost");
  s.choice("unknown", "avoid", {"lethal", "avoid", "free"})
      .describe("Unknown cells: lethal (and inflated), avoid (extra cost) or free");
  s.real("unknown_cost", c.unknownCost)
      .min(0)
      .describe("With unknown = avoid: extra cost per metre on unknown cells");
}

void declareCellClassParams(ParamSchema& s) {
  const CostParams c;
  s.real("occupied_threshold", c.occupiedThreshold)
      .range(0, 1)
      .describe("Cells with p(occupied) above this are obstacles");
  s.real("free_threshold", c.freeThreshold)
      .range(0, 1)
      .describe("Cells with p(occupied) below this are drivable; in between: unknown");
}

void declareCostGridParams(ParamSchema& s) {
  declareZoneParams(s);
  declareCellClassParams(s);
}

void readZoneParams(const Params& params, CostParams& c) {
  c.robotRadius = params.getReal("robot_radius");
  c.avoidWidth = params.getReal("avoid_zone");
  c.avoidCost = params.getReal("avoid_cost");
  const std::string unknown = params.getString("unknown");
  c.unknown = unknown == "lethal" ? UnknownPolicy::Lethal
              : unknown == "free" ? UnknownPolicy::Free
                                  : UnknownPolicy::Avoid;
  c.unknownCost = params.getReal("unknown_cost");
}

namespace {

void readCellClassParams(const Params& params, const std::string& configFile, CostParams& c) {
  c.occupiedThreshold = params.getReal("occupied_threshold");
  c.freeThreshold = params.getReal("free_threshold");
  if (!(c.occupiedThreshold > 0 && c.occupiedThreshold < 1))
    throw ConfigError(configFile, params.instance(), "occupied_threshold",
                      "must be strictly between 0 and 1");
  if (!(c.freeThreshold > 0 && c.freeThreshold < 1))
    throw ConfigError(configFile, params.instance(), "free_threshold",
                      "must be strictly between 0 and 1");
  if (c.freeThreshold > c.occupiedThreshold)
    throw ConfigError(configFile, params.instance(), "free_threshold",
                      "free_threshold (" + params.values().at("free_threshold") +
                          ") must not exceed occupied_threshold (" +
                          params.values().at("occupied_threshold") + ")");
}

// A cost grid brings its robot and zones: a cost key of this planner that differs from its
// default would be silently unused, so it is refused, naming the key.
void refuseCostParams(const Params& params, const std::string& configFile) {
  ParamSchema cost;
  declareCostGridParams(cost);
  for (const ParamSpec& spec : cost.specs()) {
    const bool isDefault = spec.type == ParamType::Real
                               ? params.getReal(spec.name) == *parse::real(*spec.defaultValue)
                               : params.getString(spec.name) == *spec.defaultValue;
    if (!isDefault)
      throw ConfigError(configFile, params.instance(), spec.name,
                        "map '" + params.getString("map") +
                            "' is a cost grid, inflated by its publisher with its own robot "
                            "and zones: state " +
                            spec.name + " there (once per pipeline), or plan on an occupancy grid");
  }
}

}  // namespace

GridPlanSettings readGridPlanParams(const Params& params, const std::string& configFile) {
  GridPlanSettings g;
  g.map = params.getString("map");
  if (g.map.empty())
    throw ConfigError(configFile, params.instance(), "map",
                      "name the grid product to plan on, e.g. map = grid.grid");
  g.costGridMap = namesCostGrid(g.map);
  g.start = params.getPose2D("start").asTPose();
  g.goal = params.getPose2D("goal").asTPose();
  if (g.costGridMap) {
    refuseCostParams(params, configFile);
  } else {
    readZoneParams(params, g.cost);
    readCellClassParams(params, configFile, g.cost);
  }
  return g;
}

std::vector<ProductDecl> gridProductNeeds(const GridPlanSettings& s) {
  if (s.costGridMap) return {ProductDecl::of<CostGrid>(s.map, "strata::grid::CostGrid")};
  return {ProductDecl::of<mrpt::maps::COccupancyGridMap2D>(s.map, "COccupancyGridMap2D")};
}

PlanRequest configuredPlanRequest(const GridPlanSettings& s, double timeBudget) {
  PlanRequest r;
  r.start = s.start;
  r.goal = s.goal;
  r.timeBudget = timeBudget;
  return r;
}

double PlanningGrid::update(const Products& products, const GridPlanSettings& s,
                            const std::string& consumer) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  if (s.costGridMap) {
    published_ = products.get<CostGrid>(s.map, consumer);
    own_.reset();
  } else {
    const auto map = products.get<mrpt::maps::COccupancyGridMap2D>(s.map, consumer);
    published_.reset();
    if (!own_) own_.emplace();
    own_->update(*map, s.cost);  // reuses the previous plan's memory
  }
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void reportCostGrid(const PlanningGrid& grid, Report& r) {
  if (!grid) return;
  r.texts["cost_grid"] = grid.published() ? "published" : "inflated";
  r.numbers["inflation_time_s"] = grid->inflationSeconds();
  r.numbers["cells_obstacle"] = static_cast<double>(grid->count(Zone::Obstacle));
  r.numbers["cells_safe_zone"] = static_cast<double>(grid->count(Zone::Safe));
  r.numbers["cells_avoid_zone"] = static_cast<double>(grid->count(Zone::Avoid));
  r.numbers["cells_unknown"] =
      static_cast<double>(grid->count(Zone::Unknown) + grid->count(Zone::UnknownLethal));
  r.numbers["cells_drivable"] = static_cast<double>(grid->count(Zone::Drivable));
}

}  // namespace strata::grid
