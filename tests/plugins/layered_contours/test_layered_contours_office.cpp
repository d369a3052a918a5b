// Layered contours on the simulated office against the true occupancy of each layer's height
// band (office.world, route `acquisition`).
#include "layered_contours/contours.h"
#include "office_scene.h"
#ifdef STRATA_LC_WITH_GRID_BUILDER
#include "simulated_lrf_grid.h"
#endif

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>

using namespace strata::layered_contours;
using namespace strata::layered_contours::testing;

namespace {

const OfficeScene& scene() {
  static const OfficeScene s = makeOfficeScene(STRATA_WORLDS_DIR "/office.world");
  return s;
}

}  // namespace

TEST(LayeredContoursOffice, FinalControlPointsLieOnTheTrueBoundaryOfTheirLayer) {
  const OfficeScene& s = scene();
  ContourOptions o;
  const auto t0 = std::chrono::steady_clock::now();
  const ContourResult r = computeContours(s.lrf, s.voxels, s.route, o);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const TruthBoundary truth = makeTruthBoundary(s, o.layers);
  std::size_t n = 0;
  for (const auto& c : r.initial) n += c.size();
  std::printf(
      "voxels %zu, control points per layer %zu, rounds %zu + %zu, refine %.3f s, all %.3f s\n",
      s.voxels.size(), n, r.stats.rounds[0], r.stats.rounds[1], r.stats.seconds, secs);
  double sumInit = 0, sumFinal = 0;
  for (int l = 0; l < kLayers; ++l) {
    const double init = meanBoundaryDistance(truth, l, r.maps.raster, r.initial);
    const double fin = meanBoundaryDistance(truth, l, r.maps.raster, r.final[l]);
    std::printf(
        "layer %d: obstacle cells %d, mean distance to the true boundary: initial %.3f m, "
        "final %.3f m\n",
        l, cv::countNonZero(r.maps.obstacle[l]), init, fin);
    sumInit += init;
    sumFinal += fin;
    EXPECT_LT(fin, 0.10) << "layer " << l;
    // Where the initial segments are off (layers 2 and 3: they follow the desks' edges of
    // layer 1), the refinement must bring them closer.
    if (init > 0.10) {
      EXPECT_LT(fin, init / 2) << "layer " << l;
    }
  }
  EXPECT_LT(sumFinal, sumInit / 2);
  EXPECT_GT(n, 40u);
  EXPECT_LT(r.stats.seconds, 5.0);
}

TEST(LayeredContoursOffice, SparseAndNoisyVoxelsStillGiveTheTrueBoundary) {
  // Stereo-like voxels: 30 % of the true surface voxels missing, and 300 lone spurious voxels
  // scattered over the LRF's free space (removed as small clusters in free space, Sec. IV-A).
  const OfficeScene& s = scene();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Point3> voxels;
  for (const auto& v : s.voxels)
    if (u(rng) >= 0.3) voxels.push_back(v);
  std::size_t spurious = 0;
  while (spurious < 300) {
    const double x = s.x0 + u(rng) * (s.x1 - s.x0), y = s.y0 + u(rng) * (s.y1 - s.y0);
    const int ix = s.lrf.x2idx(x), iy = s.lrf.y2idx(y);
    if (s.lrf.getCell(ix, iy) < 0.9f) continue;  // only over free space
    voxels.push_back(Point3{x, y, 0.6 + u(rng) * 1.0});
    ++spurious;
  }
  ContourOptions o;
  const ContourResult r = computeContours(s.lrf, voxels, s.route, o);
  std::size_t removed = 0;
  for (int l = 1; l < kLayers; ++l) removed += r.maps.clustersRemoved[l];
  EXPECT_GE(removed, 250u);
  const TruthBoundary truth = makeTruthBoundary(s, o.layers);
  double sumInit = 0, sumFinal = 0;
  for (int l = 0; l < kLayers; ++l) {
    const double init = meanBoundaryDistance(truth, l, r.maps.raster, r.initial);
    const double fin = meanBoundaryDistance(truth, l, r.maps.raster, r.final[l]);
    std::printf("noisy layer %d: initial %.3f m, final %.3f m\n", l, init, fin);
    sumInit += init;
    sumFinal += fin;
    EXPECT_LT(fin, 0.10) << "layer " << l;
  }
  std::printf("clusters removed: %zu of %zu spurious voxels\n", removed, spurious);
  EXPECT_LT(sumFinal, sumInit);
}

#ifdef STRATA_LC_WITH_GRID_BUILDER
TEST(LayeredContoursOffice, WithTheSimulatedLrfAndTheMrptGrid) {
  // The LRF grid of the pipeline (sim_world LRF + occupancy_grid_2d): a 180 deg front scanner,
  // so the free space is what the robot saw ahead of it.
  OfficeScene s = scene();
  s.lrf = simulatedLrfGrid(s);
  ContourOptions o;
  const ContourResult r = computeContours(s.lrf, s.voxels, s.route, o);
  const TruthBoundary truth = makeTruthBoundary(s, o.layers);
  double sumInit = 0, sumFinal = 0;
  std::size_t n = 0;
  for (const auto& c : r.initial) n += c.size();
  for (int l = 0; l < kLayers; ++l) {
    const double init = meanBoundaryDistance(truth, l, r.maps.raster, r.initial);
    const double fin = meanBoundaryDistance(truth, l, r.maps.raster, r.final[l]);
    std::printf("simulated LRF, layer %d: initial %.3f m, final %.3f m\n", l, init, fin);
    sumInit += init;
    sumFinal += fin;
    EXPECT_LT(fin, 0.10) << "layer " << l;
  }
  std::printf("control points per layer: %zu\n", n);
  EXPECT_GT(n, 40u);
  EXPECT_LT(sumFinal, sumInit);
}
#endif
