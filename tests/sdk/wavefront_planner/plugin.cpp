// The Planner glue of the out-of-tree wavefront planner: every parameter but the time budget,
// the grid planned on (a mapper's published cost grid, or one built from an occupancy product), the
// start / goal check, the path check and the picture come from the SDK's strata::grid component, so
// it plans under the same names, zones and validity rule as the planners shipped with Strata.
#include "wavefront.h"

#include <strata/errors.h>
#include <strata/grid/plan_params.h>
#include <strata/grid/render.h>
#include <strata/grid/segment_check.h>
#include <strata/outputs.h>
#include <strata/registry.h>

#include <chrono>
#include <cstdio>
#include <optional>

namespace example {

namespace grid = strata::grid;

class WavefrontPlanner : public strata::Planner {
 public:
  static strata::ParamSchema schema() {
    strata::ParamSchema s;
    grid::declareGridRequestParams(s);
    grid::declareCostGridParams(s);
    s.real("time_budget", 1.0).unitIs("s").range(1e-4, 3600).describe("wavefront time budget");
    return s;
  }
  void configure(const strata::Params& p) override {
    settings_ = grid::readGridPlanParams(p, context().configFile);
    timeBudget_ = p.getReal("time_budget");
  }
  std::vector<std::string> unusedKeys() const override { return grid::unusedCostKeys(settings_); }
  std::vector<strata::ProductDecl> needs() const override {
    return grid::gridProductNeeds(settings_);
  }
  strata::PlanRequest configuredRequest() const override {
    return grid::configuredPlanRequest(settings_, timeBudget_);
  }

  strata::PlanResult plan(const strata::PlanRequest& request) override {
    const auto t0 = std::chrono::steady_clock::now();
    const double gridSeconds = grid_.update(*context().products, settings_, context().instance);
    request_ = request;
    const grid::Point start(request.start.x, request.start.y), goal(request.goal.x, request.goal.y);
    strata::PlanResult r;
    const grid::EndpointCheck ends = grid::checkEndpoints(*grid_, start, goal);
    if (ends.status != strata::PlanStatus::Found) {
      r.status = ends.status;
      r.message = ends.message;
    } else {
      const Wave w = wavefront(*grid_, {ends.sx, ends.sy}, {ends.gx, ends.gy},
                               std::max(1e-4, request.timeBudget - gridSeconds));
      r.status = w.status;
      r.expanded = w.reached;
      for (const Cell& c : w.cells) r.rawPath.push_back({grid_->centreX(c.x), grid_->centreY(c.y)});
      if (w.status == strata::PlanStatus::Found) {
        r.path = r.rawPath;
        r.path.front() = start;  // the exact endpoints, inside the first and last cells
        r.path.back() = goal;
        r.length = grid::polylineLength(r.path);
        if (!grid::polylineFree(*grid_, r.path))
          throw strata::Error("wavefront path crosses a lethal cell (a bug in this planner)");
      } else {
        r.message = w.status == strata::PlanStatus::Timeout
                        ? "time budget spent"
                        : "the goal's wave never reached the start";
      }
    }
    r.planningTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.firstSolutionTime = r.status == strata::PlanStatus::Found ? r.planningTime : 0;
    last_ = r;
    return r;
  }

  void save() override {
    if (!last_) plan(configuredRequest());
    const std::string dir = context().outputDir;
    strata::writeTextFile(strata::joinPath(dir, "path.csv"), grid::pathCsv(last_->path));
    char caption[160];
    std::snprintf(caption, sizeof caption, "wavefront: %s   length %.2f m   %zu cells reached",
                  strata::planStatusName(last_->status), last_->length, last_->expanded);
    grid::PlanLegend legend;
    legend.rawPath = "wave cells";
    legend.path = "path";
    const auto img = grid::renderPlan(*grid_, &*last_, {request_.start.x, request_.start.y},
                                      {request_.goal.x, request_.goal.y}, 2, caption, legend);
    const std::string png = strata::joinPath(dir, "plan.png");
    strata::writeAtomically(png, [&](const std::string& tmp) {
      if (!img.saveToFile(tmp)) throw strata::OutputError(png, "cannot write the PNG image");
    });
  }

  strata::Report report() const override {
    strata::Report r;
    r.texts["map"] = settings_.map;
    r.texts["status"] = last_ ? strata::planStatusName(last_->status) : "not_planned";
    if (last_) r.numbers["length_m"] = last_->length;
    grid::reportCostGrid(grid_, r);
    return r;
  }

 private:
  grid::GridPlanSettings settings_;
  double timeBudget_ = 1;
  grid::PlanningGrid grid_;
  std::optional<strata::PlanResult> last_;
  strata::PlanRequest request_;
};

}  // namespace example

STRATA_EXPORT_PLUGINS(strata::pluginEntry<example::WavefrontPlanner>(
    "wavefront_planner", "0.1.0",
    "Wavefront (4-connected breadth-first) planner on a grid product"))
