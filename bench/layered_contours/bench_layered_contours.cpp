// layered_contours benchmark: the simulated office (office.world, route `acquisition`, obstacle
// voxels and an LRF grid from the true occupancy). Prints, side by side, the paper's figures
// (anchor) and ours: the time of one active-contour update (one round over every control point
// of the four layers) against the 100 ms budget, the whole refinement, and the mean distance of
// the control points to the true boundary of their layer (initial and final) against 10 cm.
//
// Usage: bench_layered_contours [key=value ...]   (keys of `strata describe layered_contours`)
#include "layered_contours/active_contour.h"
#include "layered_contours/contours.h"
#include "layered_contours/plugin.h"
#include "office_scene.h"

#include <strata/testing.h>

#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <cstdio>
#include <map>
#include <string>

using namespace strata::layered_contours;
using namespace strata::layered_contours::testing;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  std::map<std::string, std::string> given;
  std::string pictures;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "arguments are key=value (png=DIR writes the pictures)\n");
      return 2;
    }
    if (a.substr(0, eq) == "png")
      pictures = a.substr(eq + 1);
    else
      given[a.substr(0, eq)] = a.substr(eq + 1);
  }
  ContourOptions o;
  try {
    strata::testing::Harness<LayeredContoursMapper> h(given);
    o = h.plugin().options();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  const auto t0 = Clock::now();
  const OfficeScene s = makeOfficeScene(STRATA_LC_OFFICE_WORLD);
  const double sceneSecs = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("office scene: %zu route poses, %zu obstacle voxels, LRF grid %ux%u (%.1f s)\n",
              s.route.size(), s.voxels.size(), s.lrf.getSizeX(), s.lrf.getSizeY(), sceneSecs);

  const auto t1 = Clock::now();
  const ContourResult r = computeContours(s.lrf, s.voxels, s.route, o);
  const double allSecs = std::chrono::duration<double>(Clock::now() - t1).count();

  // One active-contour update: a round of the second minimisation from the initial segments.
  ActiveContours acm(r.maps, o.acm);
  acm.setAll(r.initial);
  const int reps = 20;
  const auto t2 = Clock::now();
  for (int i = 0; i < reps; ++i) {
    acm.setAll(r.initial);
    acm.round(o.acm.second);
  }
  const double roundMs = std::chrono::duration<double>(Clock::now() - t2).count() / reps * 1e3;
  std::size_t points = 0;
  for (const auto& c : r.initial) points += c.size();

  const TruthBoundary truth = makeTruthBoundary(s, o.layers);
  std::printf("\n%-46s %12s %12s %8s\n", "figure", "anchor", "ours", "ratio");
  std::printf("%-46s %9.1f ms %9.2f ms %8.3f\n", "one active-contour update (4 x points)", 100.0,
              roundMs, roundMs / 100.0);
  std::printf("%-46s %12s %9.2f s  (rounds %zu%s + %zu%s)\n",
              "whole refinement (both minimisations)", "-", r.stats.seconds, r.stats.rounds[0],
              r.stats.converged[0] ? "" : (r.stats.cycled[0] ? " cycle" : " not converged"),
              r.stats.rounds[1],
              r.stats.converged[1] ? "" : (r.stats.cycled[1] ? " cycle" : " not converged"));
  std::printf("%-46s %12s %9.2f s\n", "layer maps + segments + refinement", "-", allSecs);
  std::printf("control points per layer: %zu\n", points);
  for (int l = 0; l < kLayers; ++l) {
    const double init = meanBoundaryDistance(truth, l, r.maps.raster, r.initial);
    const double fin = meanBoundaryDistance(truth, l, r.maps.raster, r.final[l]);
    char name[80];
    std::snprintf(name, sizeof name, "layer %d mean distance to true boundary", l);
    std::printf("%-46s %9.3f m  %9.3f m  %8.2f   (initial %.3f m)\n", name, 0.10, fin, fin / 0.10,
                init);
  }
  if (!pictures.empty())
    for (int l = 0; l < kLayers; ++l)
      cv::imwrite(pictures + "/layer" + std::to_string(l) + ".png",
                  layerPicture(r, l, 3, "layer " + std::to_string(l)));
  return 0;
}
