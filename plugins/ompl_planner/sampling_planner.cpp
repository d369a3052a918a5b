#include "sampling_planner.h"

#include <strata/grid/segment_check.h>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>

namespace strata::ompl_planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

const char* plannerTypeName(PlannerType t) {
  switch (t) {
    case PlannerType::RrtStar:
      return "rrt_star";
    case PlannerType::PrmStar:
      return "prm_star";
    case PlannerType::RrtConnect:
      return "rrt_connect";
    case PlannerType::BitStar:
      return "bit_star";
    case PlannerType::InformedRrtStar:
      return "informed_rrt_star";
  }
  return "unknown";
}

double polylineCost(const CostGrid& grid, const std::vector<Point>& p) {
  double s = 0;
  for (std::size_t i = 1; i < p.size(); ++i) s += segmentCost(grid, p[i - 1], p[i]);
  return s;
}

namespace {

class QuietHandler : public ompl::msg::OutputHandler {
 public:
  void log(const std::string&, ompl::msg::LogLevel, const char*, int) override {}
};

/// Re-seed OMPL's process-wide seed generator (see planWithOmpl()); its "already started"
/// error is expected and silenced.
void seedOmpl(std::uint32_t seed) {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  QuietHandler quiet;
  ompl::msg::useOutputHandler(&quiet);
  ompl::RNG::setSeed(seed == 0 ? 1 : seed);
  ompl::msg::restorePreviousOutputHandler();
}

ompl::msg::LogLevel toLevel(OmplLog l) {
  switch (l) {
    case OmplLog::None:
      return ompl::msg::LOG_NONE;
    case OmplLog::Error:
      return ompl::msg::LOG_ERROR;
    case OmplLog::Warn:
      return ompl::msg::LOG_WARN;
    case OmplLog::Info:
      return ompl::msg::LOG_INFO;
    case OmplLog::Debug:
      return ompl::msg::LOG_DEBUG;
  }
  return ompl::msg::LOG_WARN;
}

struct LevelGuard {
  explicit LevelGuard(OmplLog l) : previous(ompl::msg::getLogLevel()) {
    ompl::msg::setLogLevel(toLevel(l));
  }
  ~LevelGuard() { ompl::msg::setLogLevel(previous); }
  ompl::msg::LogLevel previous;
};

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

ob::PlannerPtr makePlanner(const ob::SpaceInformationPtr& si, const SamplingParams& p) {
  switch (p.planner) {
    case PlannerType::RrtStar:
    case PlannerType::InformedRrtStar: {
      std::shared_ptr<og::RRTstar> r = p.planner == PlannerType::RrtStar
                                           ? std::make_shared<og::RRTstar>(si)
                                           : std::make_shared<og::InformedRRTstar>(si);
      if (p.range > 0) r->setRange(p.range);
      r->setGoalBias(p.goalBias);
      r->setRewireFactor(p.rewireFactor);
      return r;
    }
    case PlannerType::PrmStar:
      return std::make_shared<og::PRMstar>(si);
    case PlannerType::RrtConnect: {
      auto r = std::make_shared<og::RRTConnect>(si);
      if (p.range > 0) r->setRange(p.range);
      return r;
    }
    case PlannerType::BitStar: {
      auto b = std::make_shared<og::BITstar>(si);
      b->setSamplesPerBatch(p.samplesPerBatch);
      b->setRewireFactor(p.rewireFactor);
      return b;
    }
  }
  return nullptr;
}

std::vector<Point> toPoints(const og::PathGeometric& path) {
  std::vector<Point> out;
  out.reserve(path.getStateCount());
  for (std::size_t i = 0; i < path.getStateCount(); ++i) out.push_back(toPoint(path.getState(i)));
  return out;
}

bool sameEnds(const std::vector<Point>& p, const Point& start, const Point& goal) {
  auto near = [](const Point& a, const Point& b) {
    return std::hypot(a.x - b.x, a.y - b.y) <= 1e-9 * (1 + std::hypot(b.x, b.y));
  };
  return p.size() >= 2 && near(p.front(), start) && near(p.back(), goal);
}

/// The end points' and (with reachability_check) the flood fill's verdicts before any search;
/// false with the plan's status and message set.
bool checkBeforeSearch(const CostGrid& grid, const Point& start, const Point& goal,
                       const SamplingParams& params, Clock::time_point t0, SamplingPlan& plan) {
  const grid::EndpointCheck ends = grid::checkEndpoints(grid, start, goal);
  if (ends.status != PlanStatus::Found) {
    plan.status = ends.status;
    plan.message = ends.message;
    return false;
  }
  if (!params.reachabilityCheck) return true;
  const bool ok = reachable(grid, start, goal, &plan.reachableCells);
  plan.reachabilitySeconds = seconds(t0, Clock::now());
  if (ok) return true;
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "the goal is not reachable: the %zu cells connected to the start do not "
                "include it (lethal cells, safe zone and map borders enclose it)",
                plan.reachableCells);
  plan.status = PlanStatus::NoPath;
  plan.message = buf;
  return false;
}

/// What the search's intermediate-solution callback records while it runs.
struct SearchRecord {
  std::atomic<std::size_t> reported{0};
  std::atomic<double> first{-1.0};  ///< seconds from the call's start to the first solution
};

/// The planning problem, set up: space, start and goal, objective, planner.
struct Problem {
  ob::SpaceInformationPtr si;
  std::shared_ptr<ob::ProblemDefinition> pdef;
  ob::OptimizationObjectivePtr objective;
  ob::PlannerPtr planner;
  Clock::time_point solveStart;  ///< when the set-up ended
};

Problem makeProblem(const CostGrid& grid, const Point& start, const Point& goal,
                    const SamplingParams& params, Clock::time_point t0, SearchRecord& record,
                    SamplingPlan& plan) {
  const auto tSetup = Clock::now();
  seedOmpl(params.seed);
  Problem pr;
  pr.si = makeSpaceInformation(grid);
  ob::ScopedState<> s(pr.si->getStateSpace()), g(pr.si->getStateSpace());
  s[0] = start.x;
  s[1] = start.y;
  g[0] = goal.x;
  g[1] = goal.y;
  pr.pdef = std::make_shared<ob::ProblemDefinition>(pr.si);
  pr.pdef->setStartAndGoalStates(s, g, 1e-9);
  // BIT* with GridCostObjective stops at 0 iterations in OMPL 1.5.2 (cause not found: the same
  // objective works with RRT*, informed RRT* and PRM*), so BIT* always minimises the length.
  plan.objectiveUsed =
      params.planner == PlannerType::BitStar ? Objective::Length : params.objective;
  if (plan.objectiveUsed == Objective::Cost)
    pr.objective = std::make_shared<GridCostObjective>(pr.si, grid);
  else
    pr.objective = std::make_shared<ob::PathLengthOptimizationObjective>(pr.si);
  pr.pdef->setOptimizationObjective(pr.objective);
  pr.pdef->setIntermediateSolutionCallback(
      [&record, t0](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost) {
        if (record.first.load() < 0) record.first = seconds(t0, Clock::now());
        ++record.reported;
      });
  pr.planner = makePlanner(pr.si, params);
  plan.plannerName = pr.planner->getName();
  pr.planner->setProblemDefinition(pr.pdef);
  pr.planner->setup();
  pr.solveStart = Clock::now();
  plan.setupSeconds = seconds(tSetup, pr.solveStart);
  return pr;
}

/// The search's solution if it is an exact path from start to goal.
std::shared_ptr<og::PathGeometric> exactPath(const Problem& pr, const Point& start,
                                             const Point& goal) {
  if (!pr.pdef->hasSolution()) return nullptr;
  auto p = std::dynamic_pointer_cast<og::PathGeometric>(pr.pdef->getSolutionPath());
  if (!p || !sameEnds(toPoints(*p), start, goal)) return nullptr;
  return p;
}

/// Runs the planner until the budget (counted from t0) or the iteration limit is spent; fills
/// the plan's search figures. Returns whether the iteration limit ended it.
bool solveWithinBudget(const Problem& pr, const Point& start, const Point& goal, double timeBudget,
                       const SamplingParams& params, Clock::time_point t0, SearchRecord& record,
                       SamplingPlan& plan) {
  // The search gets what is left of the budget (at least a little, so that a tiny budget still
  // reports Timeout from the search).
  const auto deadline = std::max(
      t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeBudget)),
      pr.solveStart + std::chrono::microseconds(100));
  std::atomic<std::uint64_t> evals{0};
  const std::uint64_t maxIter = params.maxIterations;
  std::atomic<bool> iterationLimitHit{false};
  const ob::PlannerTerminationCondition ptc([&] {
    const std::uint64_t n = ++evals;
    if (maxIter && n > maxIter) {
      iterationLimitHit = true;
      return true;
    }
    return Clock::now() >= deadline;
  });
  if (params.planner == PlannerType::PrmStar) {
    // PRM* reports no intermediate solutions: a first solve that stops at any solution (cost
    // threshold +inf) times the first one, a second solve grows the same roadmap for the rest
    // of the budget.
    const ob::Cost threshold = pr.objective->getCostThreshold();
    pr.objective->setCostThreshold(pr.objective->infiniteCost());
    pr.planner->solve(ptc);
    pr.objective->setCostThreshold(threshold);
    if (exactPath(pr, start, goal)) {
      record.first = seconds(t0, Clock::now());
      ++record.reported;
      if (!ptc()) pr.planner->solve(ptc);
    }
  } else {
    pr.planner->solve(ptc);
    if (record.first.load() < 0 && exactPath(pr, start, goal)) {
      record.first = seconds(t0, Clock::now());  // RRT-Connect stops at its first solution
      ++record.reported;
    }
  }
  plan.solveSeconds = seconds(pr.solveStart, Clock::now());
  plan.iterations = evals.load();
  plan.solutionsReported = record.reported.load();
  {
    ob::PlannerData data(pr.si);
    pr.planner->getPlannerData(data);
    plan.graphVertices = data.numVertices();
  }
  plan.motionChecks = pr.si->getMotionValidator()->getCheckedMotionCount();
  return iterationLimitHit;
}

/// OMPL's simplification of the solution, kept when its ends stay, it passes the collision
/// re-check and it is no worse than the planner's path by the objective used.
void simplifyPath(const Problem& pr, const og::PathGeometric& solution, const CostGrid& grid,
                  const Point& start, const Point& goal, SamplingPlan& plan) {
  const auto tSimp = Clock::now();
  og::PathGeometric simplified(solution);
  og::PathSimplifier simplifier(pr.si, ob::GoalPtr(), pr.objective);
  simplifier.simplifyMax(simplified);
  std::vector<Point> pts = toPoints(simplified);
  plan.simplifySeconds = seconds(tSimp, Clock::now());
  const double len = grid::polylineLength(pts);
  const double cost = polylineCost(grid, pts);
  const double tol = 1e-9;
  if (!sameEnds(pts, start, goal)) {
    plan.simplificationNote = "the simplified path moved an end point";
  } else if (!grid::polylineFree(grid, pts)) {
    plan.simplificationNote = "the simplified path failed the collision re-check";
  } else if (plan.objectiveUsed == Objective::Cost && cost > plan.rawCost * (1 + tol)) {
    plan.simplificationNote = "the simplified path costs more than the planner's";
  } else if (plan.objectiveUsed == Objective::Length && len > plan.rawLength * (1 + tol)) {
    plan.simplificationNote = "the simplified path is longer than the planner's";
  } else {
    plan.path = std::move(pts);
    plan.length = len;
    plan.cost = cost;
    plan.simplified = true;
  }
}

}  // namespace

SamplingPlan planWithOmpl(const CostGrid& grid, const Point& start, const Point& goal,
                          double timeBudget, const SamplingParams& params) {
  const auto t0 = Clock::now();
  SamplingPlan plan;
  plan.plannerName = plannerTypeName(params.planner);
  if (!checkBeforeSearch(grid, start, goal, params, t0, plan)) return plan;

  LevelGuard level(params.log);
  SearchRecord record;
  const Problem pr = makeProblem(grid, start, goal, params, t0, record, plan);
  const bool iterationLimitHit =
      solveWithinBudget(pr, start, goal, timeBudget, params, t0, record, plan);

  const auto solution = exactPath(pr, start, goal);
  if (!solution) {
    char buf[256];
    if (iterationLimitHit)
      std::snprintf(buf, sizeof buf,
                    "%s found no path within its limit of %llu iterations (%.3f s, %zu vertices)",
                    plan.plannerName.c_str(), static_cast<unsigned long long>(params.maxIterations),
                    plan.solveSeconds, plan.graphVertices);
    else
      std::snprintf(buf, sizeof buf,
                    "%s found no path within the %.3f s budget (%zu iterations, %zu vertices)",
                    plan.plannerName.c_str(), timeBudget, plan.iterations, plan.graphVertices);
    plan.status = PlanStatus::Timeout;
    plan.message = buf;
    plan.firstSolutionSeconds = -1;
    return plan;
  }
  plan.firstSolutionSeconds = record.first.load();
  plan.rawPath = toPoints(*solution);
  if (!grid::polylineFree(grid, plan.rawPath)) {
    // Every edge went through GridMotionValidator; only reachable if the grid changed.
    plan.status = PlanStatus::NoPath;
    plan.message = "internal: the planner's path failed the collision re-check";
    plan.rawPath.clear();
    return plan;
  }
  plan.rawLength = grid::polylineLength(plan.rawPath);
  plan.rawCost = polylineCost(grid, plan.rawPath);
  plan.path = plan.rawPath;
  plan.length = plan.rawLength;
  plan.cost = plan.rawCost;
  if (params.simplify && plan.rawPath.size() > 2)
    simplifyPath(pr, *solution, grid, start, goal, plan);
  plan.status = PlanStatus::Found;
  return plan;
}

}  // namespace strata::ompl_planner
