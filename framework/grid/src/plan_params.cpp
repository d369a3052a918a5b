#include <strata/grid/plan_params.h>

#include <strata/errors.h>

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <chrono>

namespace strata::grid {

const ParamBinding<GridPlanSettings>& gridRequestBinding() {
  using G = GridPlanSettings;
  static const auto b =
      ParamBinding<G>()
          .string("map", &G::map)
          .required()
          .describe(
              "Grid product to plan on: an occupancy grid (COccupancyGridMap2D, e.g. grid.grid), "
              "classified and inflated with this planner's cost keys, or a mapper's cost grid "
              "(<instance>.costgrid, e.g. colored.costgrid), planned on as published (its cost "
              "keys are then the mapper's, and these stay at their defaults)")
          .pose2d("start", &G::start)
          .required()
          .unitIs("m, m, deg")
          .describe("Start pose in the map frame (heading unused)")
          .pose2d("goal", &G::goal)
          .required()
          .unitIs("m, m, deg")
          .describe("Goal pose in the map frame (heading unused)");
  return b;
}

// [urban] Sec. III.B / IV.B: obstacle, drivable and unknown cells, safe and avoid zones.
const ParamBinding<CostParams>& zoneBinding() {
  using C = CostParams;
  static const auto b =
      ParamBinding<C>()
          .real("robot_radius", &C::robotRadius)
          .unitIs("m")
          .range(0, 100)
          .describe("Safe zone: cells whose centre is this close to an obstacle cell are lethal")
          .real("avoid_zone", &C::avoidWidth)
          .unitIs("m")
          .range(0, 100)
          .describe("Width of the avoid band beyond the safe zone (traversable at extra cost)")
          .real("avoid_cost", &C::avoidCost)
          .min(0)
          .describe("Extra cost per metre in the avoid band: its cells cost 1 + avoid_cost")
          .choice("unknown", &C::unknown,
                  {{"lethal", UnknownPolicy::Lethal},
                   {"avoid", UnknownPolicy::Avoid},
                   {"free", UnknownPolicy::Free}})
          .describe("Unknown cells: lethal (and inflated), avoid (extra cost) or free")
          .real("unknown_cost", &C::unknownCost)
          .min(0)
          .describe("With unknown = avoid: extra cost per metre on unknown cells");
  return b;
}

const ParamBinding<CostParams>& cellClassBinding() {
  using C = CostParams;
  static const auto b = ParamBinding<C>()
                            .real("occupied_threshold", &C::occupiedThreshold)
                            .range(0, 1)
                            .describe("Cells with p(occupied) above this are obstacles")
                            .real("free_threshold", &C::freeThreshold)
                            .range(0, 1)
                            .describe(
                                "Cells with p(occupied) below this are drivable; in between: "
                                "unknown");
  return b;
}

const ParamBinding<CostParams>& costGridBinding() {
  static const auto b = ParamBinding<CostParams>().append(zoneBinding()).append(cellClassBinding());
  return b;
}

void declareGridRequestParams(ParamSchema& s) { gridRequestBinding().declare(s); }
void declareZoneParams(ParamSchema& s) { zoneBinding().declare(s); }
void declareCellClassParams(ParamSchema& s) { cellClassBinding().declare(s); }
void declareCostGridParams(ParamSchema& s) { costGridBinding().declare(s); }

void readZoneParams(const Params& params, CostParams& c) { zoneBinding().readInto(params, c); }

namespace {

// The schema's ranges are inclusive; a threshold of 0 or 1 would classify no cell or every cell.
void checkCellClassParams(const Params& params, const std::string& configFile,
                          const CostParams& c) {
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

// A cost grid brings its robot and zones: a cost key given beside it would be silently unused
// (whatever its value, the default's too), so it is refused, naming the key.
void refuseCostParams(const Params& params, const std::string& configFile) {
  for (const std::string& key : costGridBinding().keys())
    if (params.given(key))
      throw ConfigError(configFile, params.instance(), key,
                        "map '" + params.getString("map") +
                            "' is a cost grid, inflated by its publisher with its own robot "
                            "and zones: state " +
                            key + " there (once per pipeline), or plan on an occupancy grid");
}

}  // namespace

GridPlanSettings readGridPlanParams(const Params& params, const std::string& configFile) {
  GridPlanSettings g = gridRequestBinding().read(params);
  if (g.map.empty())
    throw ConfigError(configFile, params.instance(), "map",
                      "name the grid product to plan on, e.g. map = grid.grid");
  g.costGridMap = namesCostGrid(g.map);
  if (g.costGridMap) {
    refuseCostParams(params, configFile);
  } else {
    costGridBinding().readInto(params, g.cost);
    checkCellClassParams(params, configFile, g.cost);
  }
  return g;
}

std::vector<std::string> unusedCostKeys(const GridPlanSettings& s) {
  return s.costGridMap ? costGridBinding().keys() : std::vector<std::string>{};
}

std::vector<ProductDecl> gridProductNeeds(const GridPlanSettings& s) {
  if (s.costGridMap) return {ProductDecl::of<CostGrid>(s.map, "strata::grid::CostGrid")};
  return {ProductDecl::of<mrpt::maps::COccupancyGridMap2D>(s.map, "COccupancyGridMap2D")};
}

PlanRequest configuredPlanRequest(const GridPlanSettings& s, double timeBudget) {
  PlanRequest r;
  r.start = s.start.asTPose();
  r.goal = s.goal.asTPose();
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
