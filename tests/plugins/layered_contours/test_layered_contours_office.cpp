// Layered contours on the simulated office against the true occupancy of each layer's height
// band (office.world, route `acquisition`).
#include "contours.h"
#include "office_scene.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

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
  }
  EXPECT_LT(sumFinal, sumInit);
  EXPECT_GT(n, 40u);
}
