// Texture extraction and mapping time (indoor paper Sec. VI: "The calculation times for
// texture mapping was 30.0 [sec]") for about 60 plane segments from the 100 acquisition
// panoramas of the simulated office. The paper's figure comes from its own machine and model;
// ours is measured here, single-threaded, in one run.
#include "office_fixture.h"

#include <chrono>
#include <cstdio>
#include <thread>

namespace txm = strata::textured_model;
namespace tt = strata::textured_model::testing;

int main() {
  using clock = std::chrono::steady_clock;
  const auto scene = tt::officeScene();
  // 15 wall stretches x 4 layer bands = 60 segments: the corridor walls of the tests and the
  // lab room's walls (north, east, west, and the south wall east of the door).
  auto walls = tt::officeCorridorWalls();
  for (const tt::WallStretch& w : {tt::WallStretch{4.0, 9.4, 7.3, 9.4},
                                   {7.3, 9.4, 10.6, 9.4},
                                   {10.6, 9.4, 14.0, 9.4},
                                   {14.0, 2.52, 14.0, 6.0},
                                   {14.0, 6.0, 14.0, 9.4},
                                   {4.0, 9.4, 4.0, 6.0},
                                   {4.0, 6.0, 4.0, 2.52},
                                   {6.2, 2.52, 10.0, 2.52},
                                   {10.0, 2.52, 14.0, 2.52}})
    walls.push_back(w);
  const auto segments = txm::segmentsFromPolygons(tt::wallQuads(walls), txm::LayerBands{}, "bench");
  const auto t0 = clock::now();
  const auto poses = tt::routePoses(*scene, 0, 99);
  std::vector<txm::View> views;
  for (std::size_t k = 0; k < poses.size(); ++k)
    views.push_back(tt::viewOf(*tt::stereoAt(*scene, poses[k], k), poses[k], k));
  const double render = std::chrono::duration<double>(clock::now() - t0).count();

  const auto r = txm::extractTextures(segments, views, txm::ExtractionOptions{});
  std::size_t textured = 0;
  double coverage = 0, primary = 0;
  for (const auto& s : r.segments)
    if (s.view >= 0) ++textured, coverage += s.coverage, primary += s.primaryCoverage;
  // Split the time: the mapped areas of every segment in every view, then the warps.
  const auto t1 = clock::now();
  for (const auto& v : views) (void)txm::mappedAreas(v, segments);
  const double areas = std::chrono::duration<double>(clock::now() - t1).count();

  std::printf("textured_model benchmark: %zu segments, %zu panoramas (%d x %d), texture %d^2\n",
              segments.size(), views.size(), views[0].camera.width, views[0].camera.height, 256);
  std::printf("  (simulator rendering of the panoramas, not timed below: %.2f s)\n", render);
  std::printf("  textured segments: %zu, mean texel coverage %.3f (from the selected view %.3f)\n",
              textured, textured ? coverage / textured : 0.0, textured ? primary / textured : 0.0);
  std::printf("  of which mapped areas (selection): %.2f s, warps: %.2f s\n", areas,
              r.seconds - areas);
  std::printf("%-34s %10s %10s %8s\n", "", "paper", "ours", "ratio");
  std::printf("%-34s %9.1fs %9.2fs %7.1fx\n", "texture extraction and mapping", 30.0, r.seconds,
              30.0 / r.seconds);
  std::printf("(hardware threads on this machine: %u; ours is single-threaded)\n",
              std::thread::hardware_concurrency());
  return 0;
}
