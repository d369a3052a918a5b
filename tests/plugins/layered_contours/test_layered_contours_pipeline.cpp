// The indoor paper's pipeline through the host on the simulated office: sim_robot (LRF +
// omnistereo) -> omnistereo_points -> voxel_map and occupancy_grid_2d -> layered_contours,
// scored against the true occupancy of each layer's height band.
#include "layered_contours/contours.h"
#include "office_scene.h"

#include <gtest/gtest.h>

#include <strata/testing.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace strata::layered_contours;
using namespace strata::layered_contours::testing;
namespace fs = std::filesystem;

TEST(LayeredContoursPipeline, SimulatedOfficeThroughTheHost) {
  const std::string dir = strata::testing::makeTempFolder("layered-contours-pipeline");
  const std::string ini = dir + "/indoor.ini";
  {
    std::ofstream f(ini);
    f << "[pipeline]\nsources = robot\nsensors = points\nmappers = grid, voxels, contours\n"
         "pose_source = ground_truth\noutput = "
      << dir << "/run\n"
      << "[robot]\nplugin = sim_robot\nworld = " STRATA_WORLDS_DIR
         "/office.world\n"
         "route = acquisition\n"
         "[points]\nplugin = omnistereo_points\n"
         "[grid]\nplugin = occupancy_grid_2d\nresolution = 0.05\n"
         "[voxels]\nplugin = voxel_map\nwrite_ot = false\n"
         "[contours]\nplugin = layered_contours\nvoxels = voxels.obstacles\ngrid = grid.grid\n";
  }
  const std::string cmd =
      std::string("\"") + STRATA_CLI + "\" run \"" + ini + "\" > \"" + dir + "/log.txt\" 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;

  // The final segments' end points per layer, from contours.csv.
  std::ifstream csv(dir + "/run/contours/contours.csv");
  ASSERT_TRUE(csv) << "no contours.csv";
  std::string line;
  std::getline(csv, line);
  std::array<Chains, kLayers> initial, final;
  const OfficeScene s = makeOfficeScene(STRATA_WORLDS_DIR "/office.world");
  ContourOptions o;
  const TruthBoundary truth = makeTruthBoundary(s, o.layers);
  std::array<double, kLayers> sumI{}, sumF{};
  std::array<int, kLayers> nI{}, nF{};
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string stage, field;
    std::getline(ss, stage, ',');
    std::vector<double> v;
    while (std::getline(ss, field, ',')) v.push_back(std::stod(field));
    ASSERT_EQ(v.size(), 9u) << line;
    const int layer = static_cast<int>(v[0]);
    const double d = truth.at(layer, Point2{v[3], v[4]});  // each segment's first end point
    if (stage == "initial") {
      sumI[layer] += d;
      ++nI[layer];
    } else {
      sumF[layer] += d;
      ++nF[layer];
    }
  }
  double totalI = 0, totalF = 0;
  for (int l = 0; l < kLayers; ++l) {
    ASSERT_GT(nF[l], 30) << "layer " << l;
    const double mi = sumI[l] / nI[l], mf = sumF[l] / nF[l];
    std::printf("pipeline layer %d: %d segments, initial %.3f m, final %.3f m\n", l, nF[l], mi, mf);
    totalI += mi;
    totalF += mf;
    // Issue 5's goal: under 10 cm in every layer. Measured 0.062 / 0.093 / 0.051 / 0.075 m with
    // external_image = visible (0.071 / 0.115 / 0.056 / 0.070 with the faces adjacent to the
    // free space: layer 1 followed the pores of the stereo desk tops behind their edges).
    EXPECT_LT(mf, 0.10) << "layer " << l;
  }
  EXPECT_LT(totalF, totalI * 0.75);
  fs::remove_all(dir);
}
