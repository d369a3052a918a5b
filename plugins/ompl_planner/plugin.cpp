#include "plugin.h"

#include <strata/errors.h>
#include <strata/grid/plan_params.h>
#include <strata/grid/render.h>
#include <strata/outputs.h>
#include <strata/param_binding.h>
#include <strata/registry.h>

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <chrono>
#include <cstdio>

namespace strata::ompl_planner {

namespace {

using strata::ParamBinding;
using P = SamplingParams;
using S = OmplSettings;

// The planner and what it minimises (declared before the cost grid's keys).
const ParamBinding<S>& plannerBinding() {
  static const auto b = [] {
    ParamBinding<P>::Choices<PlannerType> planners;
    for (PlannerType t : {PlannerType::RrtStar, PlannerType::PrmStar, PlannerType::RrtConnect,
                          PlannerType::BitStar, PlannerType::InformedRrtStar})
      planners.emplace_back(plannerTypeName(t), t);
    return ParamBinding<S>().group(
        &S::sampling,
        ParamBinding<P>()
            .choice("planner", &P::planner, planners)
            .describe("OMPL planner: RRT*, PRM*, RRT-Connect, BIT* or informed RRT*")
            .choice("objective", &P::objective,
                    {{"cost", Objective::Cost}, {"length", Objective::Length}})
            .describe("Minimise the grid cost (length x avoid/unknown cost factors) or the length "
                      "(BIT*: always the length, see README)"));
  }();
  return b;
}

// The search, its budget and the picture (after the cost grid's keys).
const ParamBinding<S>& searchBinding() {
  static const auto b =
      ParamBinding<S>()
          .real("time_budget", &S::timeBudget)
          .unitIs("s")
          .range(1e-4, 3600)
          .describe("Time for the cost grid, the reachability check and the OMPL search")
          .group(&S::sampling,
                 ParamBinding<P>()
                     .integer("max_iterations", &P::maxIterations)
                     .range(0, 4e9)
                     .describe("Stop the search after this many iterations (0: budget only); "
                               "deterministic for a seed when it ends the search first (not "
                               "PRM*: multithreaded)")
                     .real("range", &P::range)
                     .unitIs("m")
                     .range(0, 1e6)
                     .describe("Longest tree edge of RRT*, informed RRT*, RRT-Connect; 0: OMPL's "
                               "default (0.2 x map diagonal)")
                     .real("goal_bias", &P::goalBias)
                     .range(0, 1)
                     .describe("RRT*, informed RRT*: goal sampling probability")
                     .real("rewire_factor", &P::rewireFactor)
                     .range(1, 10)
                     .describe("RRT*, informed RRT*, BIT*: factor on the minimal asymptotically "
                               "optimal radius")
                     .integer("samples_per_batch", &P::samplesPerBatch)
                     .range(1, 1000000)
                     .describe("BIT*: samples per batch")
                     .choice("simplification", &P::simplify, {{"ompl", true}, {"none", false}})
                     .describe("OMPL PathSimplifier::simplifyMax on the solution (kept only if "
                               "re-checked free and not costlier), or the planner's path")
                     .boolean("reachability_check", &P::reachabilityCheck)
                     .describe("Flood-fill first: an unreachable goal is no_path at once (else "
                               "timeout)"))
          .integer("seed", &S::seed)
          .range(0, 4294967295.0)
          .describe("OMPL seed for every plan; 0: the run's seed ([pipeline] seed)")
          .group(&S::sampling, ParamBinding<P>()
                                   .choice("ompl_log", &P::log,
                                           {{"none", OmplLog::None},
                                            {"error", OmplLog::Error},
                                            {"warn", OmplLog::Warn},
                                            {"info", OmplLog::Info},
                                            {"debug", OmplLog::Debug}})
                                   .describe("OMPL's console messages during a plan"))
          .integer("png_cell_pixels", &S::cellPixels)
          .range(1, 16)
          .describe("Pixels per grid cell in plan.png");
  return b;
}

}  // namespace

ParamSchema OmplPlanner::schema() {
  ParamSchema s;
  grid::declareGridRequestParams(s);
  plannerBinding().declare(s);
  // The cost grid: grid_astar's parameters, names and defaults ([urban] Sec. III.B / IV.B).
  grid::declareCostGridParams(s);
  searchBinding().declare(s);
  return s;
}

void OmplPlanner::configure(const Params& params) {
  settings_ = grid::readGridPlanParams(params, context().configFile);
  options_ = plannerBinding().read(params);
  searchBinding().readInto(params, options_);
}

std::vector<std::string> OmplPlanner::unusedKeys() const { return grid::unusedCostKeys(settings_); }

std::vector<ProductDecl> OmplPlanner::needs() const { return grid::gridProductNeeds(settings_); }

PlanRequest OmplPlanner::configuredRequest() const {
  return grid::configuredPlanRequest(settings_, options_.timeBudget);
}

std::vector<ProductDecl> OmplPlanner::provides() const {
  return {ProductDecl::of<PlanResult>(planProductName(context().instance), "strata::PlanResult")};
}

PlanResult OmplPlanner::plan(const PlanRequest& request) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  costGridSeconds_ = grid_.update(*context().products, settings_, context().instance);
  // Every plan of this instance uses the same seed: the same request on the same map gives the
  // same path (when max_iterations ends the search) however many plans ran before.
  const std::uint64_t seed64 = options_.seed > 0 ? std::uint64_t{options_.seed} : context().seed;
  SamplingParams p = options_.sampling;
  p.seed = static_cast<std::uint32_t>(seed64 ^ (seed64 >> 32));
  if (p.seed == 0) p.seed = 1;
  lastSeed_ = p.seed;
  const double left = std::max(1e-4, request.timeBudget - costGridSeconds_);
  last_ = planWithOmpl(*grid_, Point(request.start.x, request.start.y),
                       Point(request.goal.x, request.goal.y), left, p);
  lastRequest_ = request;
  ++plans_;
  totalSeconds_ = std::chrono::duration<double>(Clock::now() - t0).count();

  PlanResult r;
  r.status = last_->status;
  r.rawPath = last_->rawPath;
  r.path = last_->path;
  r.length = last_->length;
  r.planningTime = totalSeconds_;
  // Seconds from the start of plan() (cost grid included), like grid_astar's.
  r.firstSolutionTime =
      last_->firstSolutionSeconds >= 0 ? costGridSeconds_ + last_->firstSolutionSeconds : 0;
  r.expanded = last_->graphVertices;
  r.message = last_->message;
  lastResult_ = r;
  context().products->put(planProductName(context().instance), std::make_shared<PlanResult>(r),
                          context().instance);
  return r;
}

void OmplPlanner::save() {
  if (!last_) plan(configuredRequest());
  const std::string dir = context().outputDir;
  writeTextFile(joinPath(dir, "path.csv"), grid::pathCsv(last_->path));
  writeTextFile(joinPath(dir, "path_raw.csv"), grid::pathCsv(last_->rawPath));
  std::string caption = last_->plannerName + "   status: " + planStatusName(last_->status);
  if (last_->status == PlanStatus::Found) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "   length %.2f m   first solution %.1f ms   %.1f ms",
                  last_->length, (costGridSeconds_ + last_->firstSolutionSeconds) * 1e3,
                  totalSeconds_ * 1e3);
    caption += buf;
  } else {
    caption += "   " + last_->message;
  }
  const auto img =
      grid::renderPlan(*grid_, &lastResult_, Point(lastRequest_.start.x, lastRequest_.start.y),
                       Point(lastRequest_.goal.x, lastRequest_.goal.y), options_.cellPixels,
                       caption, grid::PlanLegend{"OMPL solution", "simplified path"});
  const std::string png = joinPath(dir, "plan.png");
  writeAtomically(png, [&](const std::string& tmp) {
    if (!img.saveToFile(tmp)) throw OutputError(png, "cannot write the PNG image");
  });
}

Report OmplPlanner::report() const {
  Report r;
  r.texts["map"] = settings_.map;
  r.texts["planner"] = plannerTypeName(options_.sampling.planner);
  if (!last_) {
    r.texts["status"] = "not_planned";
    return r;
  }
  const SamplingPlan& p = *last_;
  r.texts["status"] = planStatusName(p.status);
  r.texts["ompl_planner"] = p.plannerName;
  r.texts["objective_used"] = p.objectiveUsed == Objective::Cost ? "cost" : "length";
  if (!p.message.empty()) r.texts["message"] = p.message;
  if (!p.simplificationNote.empty()) r.texts["simplification"] = p.simplificationNote;
  r.numbers["found"] = p.status == PlanStatus::Found ? 1 : 0;
  r.numbers["length_m"] = p.length;
  r.numbers["raw_length_m"] = p.rawLength;
  r.numbers["cost"] = p.cost;
  r.numbers["raw_cost"] = p.rawCost;
  r.numbers["simplified"] = p.simplified ? 1 : 0;
  r.numbers["planning_time_s"] = totalSeconds_;
  r.numbers["first_solution_time_s"] =
      p.firstSolutionSeconds >= 0 ? costGridSeconds_ + p.firstSolutionSeconds : -1;
  r.numbers["solve_time_s"] = p.solveSeconds;
  r.numbers["setup_time_s"] = p.setupSeconds;
  r.numbers["simplify_time_s"] = p.simplifySeconds;
  r.numbers["reachability_time_s"] = p.reachabilitySeconds;
  r.numbers["cost_grid_time_s"] = costGridSeconds_;
  r.numbers["solutions_reported"] = static_cast<double>(p.solutionsReported);
  r.numbers["iterations"] = static_cast<double>(p.iterations);
  r.numbers["graph_vertices"] = static_cast<double>(p.graphVertices);
  r.numbers["motion_checks"] = static_cast<double>(p.motionChecks);
  r.numbers["seed"] = static_cast<double>(lastSeed_);
  r.numbers["plans"] = static_cast<double>(plans_);
  grid::reportCostGrid(grid_, r);
  return r;
}

}  // namespace strata::ompl_planner

STRATA_EXPORT_PLUGINS(strata::pluginEntry<strata::ompl_planner::OmplPlanner>(
    "ompl_planner", "1.0.0",
    "OMPL RRT*/PRM*/RRT-Connect/BIT*/informed RRT* on strata::grid's cost grid, simplified and "
    "re-checked"))
