// grid_astar planning on a mapper's published cost grid (`<instance>.costgrid`): the same plan as
// on the occupancy grid it was inflated from, no inflation of its own, and its own cost keys
// refused.
#include "grid_astar/plugin.h"

#include "grid_test_maps.h"

#include <strata/errors.h>
#include <strata/grid/cost_grid.h>
#include <strata/products.h>
#include <strata/testing.h>

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>
#include <typeindex>
#include <vector>

using strata::grid_astar::GridAStarPlanner;
using Values = std::map<std::string, std::string>;

namespace {

Values request(const std::string& map) {
  return {{"map", map}, {"start", "1.5 1.5 0"}, {"goal", "8.5 3 0"}};
}

}  // namespace

TEST(GridAStarOnCostGrid, SamePlanAsOnTheOccupancyGridWithoutInflatingAgain) {
  strata::Products products;
  const auto occupancy = strata::grid::testing::roomOccupancyMap(true);
  strata::grid::CostParams cost;
  cost.robotRadius = 0.45;
  cost.avoidWidth = 0.5;
  cost.unknown = strata::grid::UnknownPolicy::Lethal;
  products.put("m.grid", occupancy, "m");
  products.put("m.costgrid",
               std::make_shared<strata::grid::CostGrid>(
                   strata::grid::CostGrid::fromOccupancy(*occupancy, cost)),
               "m");

  Values own = request("m.grid");
  own["robot_radius"] = "0.45";
  own["avoid_zone"] = "0.5";
  own["unknown"] = "lethal";
  strata::testing::Harness<GridAStarPlanner> inflating(own, &products, "inflating");
  strata::testing::Harness<GridAStarPlanner> onCostGrid(request("m.costgrid"), &products, "shared");

  const auto needs = onCostGrid.plugin().needs();
  ASSERT_EQ(needs.size(), 1u);
  EXPECT_EQ(needs[0].name, "m.costgrid");
  EXPECT_EQ(needs[0].type, std::type_index(typeid(strata::grid::CostGrid)));

  const auto a = inflating.plugin().plan(inflating.plugin().configuredRequest());
  const auto b = onCostGrid.plugin().plan(onCostGrid.plugin().configuredRequest());
  ASSERT_EQ(a.status, strata::PlanStatus::Found) << a.message;
  ASSERT_EQ(b.status, strata::PlanStatus::Found) << b.message;
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    EXPECT_EQ(a.path[i].x, b.path[i].x) << i;
    EXPECT_EQ(a.path[i].y, b.path[i].y) << i;
  }
  // The published grid is planned on as it is: not a copy, not inflated again.
  EXPECT_EQ(onCostGrid.plugin().lastGrid().get(),
            products.find<strata::grid::CostGrid>("m.costgrid").get());
  EXPECT_TRUE(onCostGrid.plugin().lastGrid().published());
  EXPECT_FALSE(inflating.plugin().lastGrid().published());
  const auto rb = onCostGrid.plugin().report();
  EXPECT_EQ(rb.texts.at("cost_grid"), "published");
  EXPECT_EQ(inflating.plugin().report().texts.at("cost_grid"), "inflated");
  EXPECT_EQ(rb.numbers.at("cells_safe_zone"),
            inflating.plugin().report().numbers.at("cells_safe_zone"));
  onCostGrid.finish();  // plan.png from the published grid
  EXPECT_TRUE(std::filesystem::exists(onCostGrid.outputDir() + "/plan.png"));
  std::filesystem::remove_all(inflating.outputDir());
  std::filesystem::remove_all(onCostGrid.outputDir());
}

TEST(GridAStarOnCostGrid, ItsOwnCostKeysGivenAreAConfigErrorNamingTheKeyWhateverTheValue) {
  strata::Products products;
  for (const auto& [key, value] : Values{{"robot_radius", "0.45"},
                                         {"avoid_zone", "0.2"},
                                         {"avoid_cost", "3"},
                                         {"unknown", "lethal"},
                                         {"unknown_cost", "2"},
                                         {"occupied_threshold", "0.7"},
                                         {"free_threshold", "0.3"}}) {
    Values v = request("m.costgrid");
    v[key] = value;
    try {
      strata::testing::Harness<GridAStarPlanner> h(v, &products);
      ADD_FAILURE() << key << " accepted";
      std::filesystem::remove_all(h.outputDir());
    } catch (const strata::ConfigError& e) {
      EXPECT_EQ(e.key(), key);
      EXPECT_NE(std::string(e.what()).find("cost grid"), std::string::npos) << e.what();
    }
  }
  // Given at its default value, a cost key is refused too: the cost grid's settings would win.
  for (const auto& [key, value] : Values{{"robot_radius", "0.3"}, {"unknown", "avoid"}}) {
    Values v = request("m.costgrid");
    v[key] = value;
    try {
      strata::testing::Harness<GridAStarPlanner> h(v, &products);
      ADD_FAILURE() << key << " = " << value << " accepted";
      std::filesystem::remove_all(h.outputDir());
    } catch (const strata::ConfigError& e) {
      EXPECT_EQ(e.key(), key);
      EXPECT_EQ(e.section(), "under_test") << e.what();
    }
  }
  // Not given, they are the planner's unused keys (config.ini leaves them out).
  strata::testing::Harness<GridAStarPlanner> h(request("m.costgrid"), &products);
  std::filesystem::remove_all(h.outputDir());
  EXPECT_EQ(h.plugin().unusedKeys(),
            (std::vector<std::string>{"robot_radius", "avoid_zone", "avoid_cost", "unknown",
                                      "unknown_cost", "occupied_threshold", "free_threshold"}));
  strata::testing::Harness<GridAStarPlanner> onOccupancy(request("m.grid"), &products, "own");
  std::filesystem::remove_all(onOccupancy.outputDir());
  EXPECT_TRUE(onOccupancy.plugin().unusedKeys().empty());
  // Planning before the cost grid is published is a wiring error, not a plan status.
  EXPECT_THROW(h.plugin().plan(h.plugin().configuredRequest()), strata::Error);
}
