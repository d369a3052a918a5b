// occupancy_grid_2d on real laser data: the 72 SICK scans and SLAM poses of MRPT's
// localization_demo.simplemap.gz (Debian mrpt-common), run through the plugin, compared with the
// grid MRPT's own insertion builds from the same simplemap.
#include "occupancy_grid_2d/plugin.h"

#include <strata/outputs.h>
#include <strata/products.h>
#include <strata/testing.h>

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/maps/CSimpleMap.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/serialization/CArchive.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

using mrpt::maps::COccupancyGridMap2D;
using strata::occupancy_grid_2d::OccupancyGridMapper;

namespace {

const std::string kSimplemap =
    std::string(STRATA_MRPT_DATASETS) + "/localization_demo.simplemap.gz";

std::set<std::pair<int, int>> occupiedCells(const COccupancyGridMap2D& g, double x0, double y0,
                                            double res) {
  // Cells of a common lattice anchored at (x0, y0), so that two grids can be compared.
  std::set<std::pair<int, int>> cells;
  for (unsigned y = 0; y < g.getSizeY(); ++y)
    for (unsigned x = 0; x < g.getSizeX(); ++x)
      if (1.0 - g.getCell(x, y) > 0.65)
        cells.insert({static_cast<int>(std::floor((g.idx2x(x) - x0) / res)),
                      static_cast<int>(std::floor((g.idx2y(y) - y0) / res))});
  return cells;
}

double agreement(const std::set<std::pair<int, int>>& a, const std::set<std::pair<int, int>>& b) {
  std::size_t near = 0;
  for (const auto& [x, y] : a) {
    bool hit = false;
    for (int dy = -1; dy <= 1 && !hit; ++dy)
      for (int dx = -1; dx <= 1 && !hit; ++dx) hit = b.count({x + dx, y + dy}) > 0;
    near += hit;
  }
  return a.empty() ? 0 : double(near) / a.size();
}

}  // namespace

TEST(OccupancyGridData, LocalizationDemoSimplemapAgreesWithMrptInsertion) {
  if (!std::filesystem::exists(kSimplemap)) GTEST_SKIP() << kSimplemap << " is not installed";
  mrpt::maps::CSimpleMap sm;
  {
    mrpt::io::CFileGZInputStream in(kSimplemap);
    mrpt::serialization::archiveFrom(in) >> sm;
  }
  ASSERT_EQ(sm.size(), 72u);

  const double res = 0.05;
  strata::Products products;
  strata::testing::Harness<OccupancyGridMapper> h(
      {{"resolution", "0.05"}, {"max_range", "30"}, {"png_cell_pixels", "2"}}, &products, "grid");
  COccupancyGridMap2D mrptGrid(-10, 10, -10, 10, static_cast<float>(res));
  mrptGrid.insertionOptions.maxDistanceInsertion = 30;
  strata::Trajectory traj;
  for (std::size_t i = 0; i < sm.size(); ++i) {
    const auto [posePdf, sf] = sm.get(i);
    strata::Frame f;
    f.index = i;
    f.sourceRecord = "localization_demo.simplemap.gz#" + std::to_string(i);
    f.pose = posePdf->getMeanVal();
    f.observations = *sf;
    traj.append({i, {}, *f.pose, true});
    h.plugin().process(f, traj);
    for (const auto& o : *sf) mrptGrid.insertObservation(*o, *f.pose);
  }
  h.finish();
  const auto ours = products.get<COccupancyGridMap2D>("grid.grid", "test");
  const auto rep = h.plugin().report();
  EXPECT_EQ(rep.numbers.at("scans_inserted"), 72);
  EXPECT_EQ(rep.numbers.at("frames_without_scan"), 0);

  const auto a = occupiedCells(*ours, -10, -10, res);
  const auto b = occupiedCells(mrptGrid, -10, -10, res);
  const double oursNearMrpt = agreement(a, b), mrptNearOurs = agreement(b, a);
  std::printf(
      "localization_demo: %zu occupied cells (MRPT's insertion: %zu); %.4f of ours within "
      "a cell of MRPT's, %.4f of MRPT's within a cell of ours\n",
      a.size(), b.size(), oursNearMrpt, mrptNearOurs);
  // The two differ only by MRPT's ray spacing (aperture / N instead of / (N - 1): up to half a
  // degree at the ends of these 361-ray scans), so nearly every wall cell is shared.
  EXPECT_GT(a.size(), 2000u);
  EXPECT_GT(oursNearMrpt, 0.9);
  EXPECT_GT(mrptNearOurs, 0.9);
  EXPECT_NEAR(double(a.size()) / b.size(), 1.0, 0.15);
  for (const char* f : {"map.gridmap.gz", "map.png", "map.pgm", "map.yaml"})
    EXPECT_TRUE(std::filesystem::exists(strata::joinPath(h.outputDir(), f))) << f;
  std::filesystem::remove_all(h.outputDir());
}
