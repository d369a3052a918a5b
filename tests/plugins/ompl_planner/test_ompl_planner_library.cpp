// libstrata_ompl_planner.so loaded through the registry like the host does: manifest, schema,
// factory, planning on a published grid product, outputs.
#include <strata/planner.h>
#include <strata/products.h>
#include <strata/registry.h>
#include <strata/testing.h>

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace {

const std::string kPluginDir = std::string(STRATA_BINARY_DIR) + "/lib/strata/plugins";

std::shared_ptr<mrpt::maps::COccupancyGridMap2D> twoRooms() {
  // 12 m x 6 m at 0.05 m, known free, walls round it, a wall at x = 6 m with a door y in [4, 5].
  auto m = std::make_shared<mrpt::maps::COccupancyGridMap2D>(0, 12, 0, 6, 0.05f);
  m->fill(0.9f);
  const unsigned nx = m->getSizeX(), ny = m->getSizeY();
  for (unsigned x = 0; x < nx; ++x) m->setCell(x, 0, 0.05f), m->setCell(x, ny - 1, 0.05f);
  for (unsigned y = 0; y < ny; ++y) {
    m->setCell(0, y, 0.05f);
    m->setCell(nx - 1, y, 0.05f);
    if (y < 80 || y >= 100) m->setCell(120, y, 0.05f), m->setCell(121, y, 0.05f);
  }
  return m;
}

}  // namespace

TEST(OmplPlannerLibrary, LoadsAndPlansThroughTheRegistry) {
  const std::string lib = kPluginDir + "/libstrata_ompl_planner.so";
  if (!std::filesystem::exists(lib)) GTEST_SKIP() << lib << " not built";
  strata::Registry reg;
  reg.loadLibrary(lib);
  const auto& d = reg.find("ompl_planner");
  EXPECT_EQ(d.kind, strata::PluginKind::Planner);
  ASSERT_NE(d.schema.find("planner"), nullptr);
  EXPECT_EQ(d.schema.find("planner")->choices.size(), 5u);
  EXPECT_EQ(*d.schema.find("robot_radius")->defaultValue, "0.3");

  strata::Products products;
  products.put("grid.grid", twoRooms(), "grid");
  for (const char* planner :
       {"rrt_star", "prm_star", "rrt_connect", "bit_star", "informed_rrt_star"}) {
    SCOPED_TRACE(planner);
    strata::PluginPtr p = reg.create("ompl_planner");
    strata::Context ctx;
    ctx.instance = "planner";
    ctx.configFile = "<library test>";
    ctx.outputDir = strata::testing::makeTempFolder("strata-ompl-lib");
    ctx.products = &products;
    ctx.seed = 3;
    p->attach(ctx);
    const strata::Params params = strata::resolveParams(d.schema,
                                                        {{"map", "grid.grid"},
                                                         {"start", "1 1 0"},
                                                         {"goal", "11 1 0"},
                                                         {"planner", planner},
                                                         {"time_budget", "0.3"},
                                                         {"ompl_log", "none"}},
                                                        "planner", "<library test>", "");
    p->configure(params);
    auto* planner_ = dynamic_cast<strata::Planner*>(p.get());
    ASSERT_NE(planner_, nullptr);
    const strata::PlanResult r = planner_->plan(planner_->configuredRequest());
    ASSERT_EQ(r.status, strata::PlanStatus::Found) << r.message;
    // Through the door: up to y >= 4 m + the 0.3 m safe zone, and back.
    double maxY = 0;
    for (const auto& q : r.path) maxY = std::max(maxY, q.y);
    EXPECT_GE(maxY, 4.2);  // MRPT may shift the cell borders by a fraction of a cell
    EXPECT_GT(r.length, 2 * std::hypot(5, 3.3));
    EXPECT_GT(r.firstSolutionTime, 0);
    p->save();
    EXPECT_TRUE(std::filesystem::exists(ctx.outputDir + "/plan.png"));
    EXPECT_TRUE(std::filesystem::exists(ctx.outputDir + "/path.csv"));
    const strata::Report rep = p->report();
    EXPECT_EQ(rep.texts.at("status"), "found");
    std::filesystem::remove_all(ctx.outputDir);
  }
}
