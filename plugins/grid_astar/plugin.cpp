#include "plugin.h"

#include <strata/errors.h>
#include <strata/grid/plan_params.h>
#include <strata/grid/render.h>
#include <strata/outputs.h>
#include <strata/param_binding.h>
#include <strata/registry.h>

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <chrono>

namespace strata::grid_astar {

namespace {

using strata::ParamBinding;

// The search, the spline and the picture; the grid keys are grid::plan_params'.
const ParamBinding<AStarSettings>& astarBinding() {
  using S = AStarSettings;
  using M = SmoothingParams;
  static const auto b =
      ParamBinding<S>()
          .real("time_budget", &S::timeBudget)
          .unitIs("s")
          .range(1e-4, 3600)
          .describe("A* time budget")
          .group(&S::smoothing,
                 ParamBinding<M>()
                     .choice("smoothing", &M::enabled, {{"catmull_rom", true}, {"none", false}})
                     .describe("Centripetal Catmull-Rom spline through the cell centres, or the "
                               "raw cell path")
                     .real("spline_spacing", &M::spacing)
                     .unitIs("m")
                     .range(1e-3, 1e3)
                     .describe("Path length between consecutive spline base points (downsampled "
                               "cell centres)")
                     .real("sample_step", &M::sampleStep)
                     .unitIs("m")
                     .range(1e-4, 100)
                     .describe("Largest distance between samples of the output spline (at most "
                               "half a cell)"))
          .integer("png_cell_pixels", &S::cellPixels)
          .range(1, 16)
          .describe("Pixels per grid cell in plan.png");
  return b;
}

}  // namespace

ParamSchema GridAStarPlanner::schema() {
  ParamSchema s;
  grid::declareGridRequestParams(s);
  grid::declareCostGridParams(s);
  astarBinding().declare(s);
  return s;
}

void GridAStarPlanner::configure(const Params& params) {
  settings_ = grid::readGridPlanParams(params, context().configFile);
  options_ = astarBinding().read(params);
}

std::vector<std::string> GridAStarPlanner::unusedKeys() const {
  return grid::unusedCostKeys(settings_);
}

std::vector<ProductDecl> GridAStarPlanner::needs() const {
  return grid::gridProductNeeds(settings_);
}

PlanRequest GridAStarPlanner::configuredRequest() const {
  return grid::configuredPlanRequest(settings_, options_.timeBudget);
}

std::vector<ProductDecl> GridAStarPlanner::provides() const {
  return {ProductDecl::of<PlanResult>(planProductName(context().instance), "strata::PlanResult")};
}

PlanResult GridAStarPlanner::plan(const PlanRequest& request) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  costGridSeconds_ = grid_.update(*context().products, settings_, context().instance);
  // The cost grid counts against the budget too; A* gets what is left (at least a little, so
  // that a tiny budget still reports Timeout from the search rather than nothing).
  const double left = std::max(1e-4, request.timeBudget - costGridSeconds_);
  last_ = planOnGrid(*grid_, Point(request.start.x, request.start.y),
                     Point(request.goal.x, request.goal.y), left, options_.smoothing, &workspace_);
  lastRequest_ = request;
  totalSeconds_ = std::chrono::duration<double>(Clock::now() - t0).count();

  PlanResult r = toPlanResult(*last_);
  r.planningTime = totalSeconds_;
  r.firstSolutionTime = r.status == PlanStatus::Found ? totalSeconds_ : 0;
  lastResult_ = r;
  context().products->put(planProductName(context().instance), std::make_shared<PlanResult>(r),
                          context().instance);
  return r;
}

void GridAStarPlanner::save() {
  if (!last_) plan(configuredRequest());
  const std::string dir = context().outputDir;
  writeTextFile(joinPath(dir, "path.csv"), grid::pathCsv(last_->path));
  writeTextFile(joinPath(dir, "path_raw.csv"), grid::pathCsv(last_->rawPath));
  std::string caption = std::string("status: ") + planStatusName(last_->status);
  if (last_->status == PlanStatus::Found) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "   length %.2f m   %zu nodes expanded   %.1f ms", last_->length,
                  last_->expanded, totalSeconds_ * 1e3);
    caption += buf;
  } else {
    caption += "   " + last_->message;
  }
  const auto img = grid::renderPlan(
      *grid_, &lastResult_, Point(lastRequest_.start.x, lastRequest_.start.y),
      Point(lastRequest_.goal.x, lastRequest_.goal.y), options_.cellPixels, caption);
  const std::string png = joinPath(dir, "plan.png");
  writeAtomically(png, [&](const std::string& tmp) {
    if (!img.saveToFile(tmp)) throw OutputError(png, "cannot write the PNG image");
  });
}

Report GridAStarPlanner::report() const {
  Report r;
  r.texts["map"] = settings_.map;
  if (!last_) {
    r.texts["status"] = "not_planned";
    return r;
  }
  const GridPlan& p = *last_;
  r.texts["status"] = planStatusName(p.status);
  if (!p.message.empty()) r.texts["message"] = p.message;
  r.numbers["found"] = p.status == PlanStatus::Found ? 1 : 0;
  r.numbers["length_m"] = p.length;
  r.numbers["raw_length_m"] = p.rawLength;
  r.numbers["cost"] = p.cost;
  r.numbers["expanded"] = static_cast<double>(p.expanded);
  r.numbers["planning_time_s"] = totalSeconds_;
  r.numbers["search_time_s"] = p.searchSeconds;
  r.numbers["smoothing_time_s"] = p.smoothingSeconds;
  r.numbers["cost_grid_time_s"] = costGridSeconds_;
  grid::reportCostGrid(grid_, r);
  r.numbers["spline_base_points"] = static_cast<double>(p.smoothing.basePoints);
  r.numbers["spline_points_added_back"] = static_cast<double>(p.smoothing.addedBack);
  r.numbers["spline_linear_segments"] = static_cast<double>(p.smoothing.linearSegments);
  return r;
}

}  // namespace strata::grid_astar

STRATA_EXPORT_PLUGINS(strata::pluginEntry<strata::grid_astar::GridAStarPlanner>(
    "grid_astar", "1.0.0",
    "A* on an occupancy grid with safe/avoid zones and a collision-checked spline"))
