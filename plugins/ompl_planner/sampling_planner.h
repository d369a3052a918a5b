/// @file sampling_planner.h
/// Plan between two metric points on strata::grid's CostGrid with one of OMPL 1.5's sampling
/// planners: validate the ends like grid_astar, prove unreachability by a flood fill, solve
/// within the time budget, simplify with OMPL's PathSimplifier and re-check the result with
/// strata::grid's exact segment test ([urban] Sec. III.B and IV.B with OMPL in place of A*).
#pragma once

#include "grid_space.h"

#include <strata/grid/cost_grid.h>
#include <strata/planner.h>

#include <cstdint>
#include <string>
#include <vector>

namespace strata::ompl_planner {

enum class PlannerType { RrtStar, PrmStar, RrtConnect, BitStar, InformedRrtStar };

/// "rrt_star", "prm_star", "rrt_connect", "bit_star", "informed_rrt_star".
const char* plannerTypeName(PlannerType t);

/// What the optimizing planners minimise.
enum class Objective {
  Cost,    ///< segmentCost(): length weighted by grid_astar's avoid / unknown cost factors
  Length,  ///< plain path length (OMPL's PathLengthOptimizationObjective)
};

/// OMPL's console verbosity during a plan (restored afterwards).
enum class OmplLog { None, Error, Warn, Info, Debug };

struct SamplingParams {
  PlannerType planner = PlannerType::RrtStar;
  Objective objective = Objective::Cost;
  /// Longest tree edge of RRT*, informed RRT* and RRT-Connect, metres; 0 = OMPL's default
  /// (0.2 × the diagonal of the grid).
  double range = 0;
  double goalBias = 0.05;          ///< RRT*, informed RRT*: probability of sampling the goal
  double rewireFactor = 1.1;       ///< RRT*, informed RRT*, BIT*: × the minimal rewiring radius
  unsigned samplesPerBatch = 100;  ///< BIT*
  /// Stop after this many evaluations of the termination condition (about one per planner
  /// iteration), 0 = only the time budget. With a limit that ends the search before the budget,
  /// single-threaded planners (all but PRM*) are deterministic for a seed.
  std::uint64_t maxIterations = 0;
  bool simplify = true;           ///< OMPL PathSimplifier::simplifyMax on the solution
  bool reachabilityCheck = true;  ///< flood fill first: unreachable goal -> NoPath at once
  std::uint32_t seed = 1;         ///< OMPL's global seed for this plan (0 is taken as 1)
  OmplLog log = OmplLog::Warn;
};

struct SamplingPlan {
  PlanStatus status = PlanStatus::NoPath;
  std::string message;      ///< why, for anything but Found
  std::string plannerName;  ///< OMPL's name of the planner
  /// The objective the planner minimised: the requested one, except Length for BIT* (with the
  /// grid-cost objective OMPL 1.5.2's BIT* ends its search before the first iteration).
  Objective objectiveUsed = Objective::Cost;
  std::vector<Point> rawPath;        ///< the planner's solution states, start to goal
  std::vector<Point> path;           ///< simplified (when accepted) and re-checked, start to goal
  double rawLength = 0, length = 0;  ///< metres
  double rawCost = 0, cost = 0;      ///< segmentCost() summed over the polyline
  bool simplified = false;           ///< `path` is the simplifier's output
  std::string simplificationNote;    ///< why the simplifier's output was not used, if so
  double reachabilitySeconds = 0, setupSeconds = 0, solveSeconds = 0, simplifySeconds = 0;
  /// Seconds from the start of planWithOmpl() to the first solution; < 0 when none.
  double firstSolutionSeconds = -1;
  std::size_t solutionsReported = 0;  ///< improved solutions the planner reported
  std::size_t iterations = 0;         ///< evaluations of the termination condition
  std::size_t graphVertices = 0;      ///< vertices of the planner's tree or roadmap
  std::size_t motionChecks = 0;       ///< motions checked with segmentFree()
  std::size_t reachableCells = 0;     ///< cells the flood fill visited
};

/// Plan from `start` to `goal` (metres, map frame) within `timeBudget` seconds of search.
///
/// Statuses as grid_astar's planOnGrid(): OutsideMap (start checked first), InvalidStart /
/// InvalidGoal (lethal cell), NoPath when the flood fill proves the goal unreachable (or, with
/// reachabilityCheck off, never: a sampling planner cannot prove it), Timeout when the budget or
/// the iteration limit ends the search without an exact solution. A found path starts at
/// `start`, ends at `goal` and passes grid::polylineFree(); the simplifier's output is
/// used only when it does so and does not raise the objective's cost.
///
/// Seeding: OMPL draws every RNG's seed from one process-wide generator. OMPL documents
/// RNG::setSeed() as effective only before the first RNG exists; in OMPL 1.5.2 a later call
/// still re-seeds that generator (and logs an error, silenced here), so calling it before this
/// plan creates its OMPL objects makes the plan's RNGs depend on `seed` alone. RNGs created
/// elsewhere in the process are not affected.
SamplingPlan planWithOmpl(const CostGrid& grid, const Point& start, const Point& goal,
                          double timeBudget, const SamplingParams& params);

/// segmentCost() summed along a polyline (0 for fewer than two points).
double polylineCost(const CostGrid& grid, const std::vector<Point>& p);

}  // namespace strata::ompl_planner
