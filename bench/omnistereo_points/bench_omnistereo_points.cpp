// omnistereo_points speed against its anchor, measured in one run on one machine:
//   anchor: one plain cv::StereoSGBM::compute() on the transposed, padded 720 x 100 pair (the
//           plugin's default knobs: MODE_SGBM_3WAY, 80 disparities, block 5), nothing else;
//   ours:   the whole per-frame work of the plugin: grey conversion of the two CImages,
//           DisparityMatcher::compute() (transposes, padding, SGBM upper -> lower and lower ->
//           upper for the left-right check, validity checks), triangulate() (points and
//           uncertainty) and toRangeScan() (the output observation).
// Single thread: cv::setNumThreads(0) (OpenCV runs its parallel loops sequentially), thread CPU
// time, medians over --repeat runs on --positions office pairs. The accuracy of each matcher
// variant against the simulator's true ranges is printed beside its time.
//
//   bench_omnistereo_points [--repeat N] [--positions K]
#include "omnistereo_points/disparity.h"
#include "omnistereo_points/image_input.h"
#include "omnistereo_points/range_scan_output.h"
#include "omnistereo_points/triangulation.h"

#include "sim_world/omnistereo.h"
#include "sim_world/route.h"
#include "sim_world/world_parser.h"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

using namespace strata::omnistereo_points;
namespace sim = strata::sim_world;

namespace {

double cpuMs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

struct Accuracy {
  double matched = 0, medianError = 0, p90Error = 0, within3Sigma = 0;
};

Accuracy accuracy(const std::vector<TriangulatedImage>& tris,
                  const std::vector<sim::StereoPair>& pairs) {
  std::vector<double> err;
  long pixels = 0, within = 0;
  for (std::size_t k = 0; k < tris.size(); ++k) {
    const auto& t = tris[k];
    for (std::size_t i = 0; i < t.range.size(); ++i) {
      ++pixels;
      if (!(t.range[i] > 0)) continue;
      const double e = std::abs(t.range[i] - pairs[k].upper.range[i]);
      err.push_back(e);
      within += e <= 3 * t.sigmaRange[i];
    }
  }
  Accuracy a;
  if (err.empty()) return a;
  a.matched = static_cast<double>(err.size()) / pixels;
  a.within3Sigma = static_cast<double>(within) / err.size();
  a.medianError = median(err);
  std::nth_element(err.begin(), err.begin() + static_cast<std::ptrdiff_t>(0.9 * err.size()),
                   err.end());
  a.p90Error = err[static_cast<std::size_t>(0.9 * err.size())];
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 15, positions = 5;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--repeat")) repeat = std::max(1, std::atoi(argv[i + 1]));
    if (!std::strcmp(argv[i], "--positions")) positions = std::max(1, std::atoi(argv[i + 1]));
  }
  cv::setNumThreads(0);
  const sim::Scene scene(sim::loadWorld(std::string(STRATA_WORLDS_DIR) + "/office.world"));
  const auto pos = sim::samplePositions(*scene.world().route("acquisition"));
  sim::OmniStereoConfig cfg;
  std::vector<sim::StereoPair> pairs;
  for (int k = 0; k < positions; ++k) {
    const std::size_t i = (static_cast<std::size_t>(k) * pos.size()) / positions + 3;
    const auto pose = sim::robotPoseOnGround(scene.world(), pos[i].x, pos[i].y, pos[i].yaw);
    pairs.push_back(
        sim::simulateOmniStereo(scene, pose, cfg, i + 1, mrpt::Clock::fromDouble(1.7e9)));
  }
  std::printf(
      "omnistereo_points bench: %d office pairs of %d x %d, %d repeats, single thread "
      "(cv::setNumThreads(0)), thread CPU time\n",
      positions, cfg.rig.camera.width, cfg.rig.camera.height, repeat);
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    double load = 0;
    if (std::fscanf(f, "%lf", &load) == 1) std::printf("machine load %.2f\n", load);
    std::fclose(f);
  }

  // Anchor: one plain SGBM call on the prepared pair.
  const MatcherParams def;
  const int D = def.numDisparities, bs = def.blockSize;
  auto sgbm = cv::StereoSGBM::create(0, D, bs, 8 * bs * bs, 32 * bs * bs, def.disp12MaxDiff,
                                     def.preFilterCap, def.uniquenessRatio, def.speckleWindowSize,
                                     def.speckleRange, cv::StereoSGBM::MODE_SGBM);
  std::vector<double> anchorMs;
  for (const auto& p : pairs) {
    const cv::Mat gu = toGray(p.obs->imageLeft), gl = toGray(p.obs->imageRight);
    cv::Mat l, r, disp;
    cv::copyMakeBorder(gu.t(), l, 0, 0, D, 0, cv::BORDER_REPLICATE);
    cv::copyMakeBorder(gl.t(), r, 0, 0, D, 0, cv::BORDER_REPLICATE);
    for (int k = 0; k < repeat; ++k) {
      const double t0 = cpuMs();
      sgbm->compute(l, r, disp);
      anchorMs.push_back(cpuMs() - t0);
    }
  }
  const double anchor = median(anchorMs);

  struct Variant {
    const char* name;
    MatcherParams params;
  };
  std::vector<Variant> variants;
  variants.push_back({"default (sgbm 3way, lr check 1)", def});
  MatcherParams five = def;
  five.mode = SgbmMode::Sgbm;
  variants.push_back({"sgbm 5 paths, lr check", five});
  MatcherParams noLr = def;
  noLr.lrCheckTolerance = -1;
  variants.push_back({"sgbm 3way, no explicit lr check", noLr});
  MatcherParams hh = def;
  hh.mode = SgbmMode::Hh;
  variants.push_back({"sgbm hh (8 paths), lr check", hh});
  MatcherParams bm = def;
  bm.kind = MatcherKind::Bm;
  bm.blockSize = 9;
  bm.preFilterCap = 31;
  variants.push_back({"bm 9x9, lr check", bm});

  std::printf("\n%-32s %9s %9s %9s %7s | %7s %8s %8s %7s\n", "variant", "total ms", "match ms",
              "tri+out", "ratio", "matched", "med err", "p90 err", "in 3sd");
  std::printf("%-32s %9.2f %9s %9s %7s | (anchor: one plain StereoSGBM::compute)\n",
              "anchor: plain StereoSGBM", anchor, "", "", "1.00");
  for (const Variant& v : variants) {
    const DisparityMatcher matcher(v.params);
    const TriangulationParams tp;
    std::vector<double> total, match, rest;
    std::vector<TriangulatedImage> tris;
    for (const auto& p : pairs)
      for (int k = 0; k < repeat; ++k) {
        const double t0 = cpuMs();
        const cv::Mat gu = toGray(p.obs->imageLeft), gl = toGray(p.obs->imageRight);
        const cv::Mat disp = matcher.compute(gu, gl);
        const double t1 = cpuMs();
        TriangulatedImage tri = triangulate(cfg.rig, disp, tp);
        RangeScanOptions ro;
        ro.camera = cfg.rig.camera;
        const auto obs = toRangeScan(tri, ro);
        const double t2 = cpuMs();
        total.push_back(t2 - t0);
        match.push_back(t1 - t0);
        rest.push_back(t2 - t1);
        if (k == 0) tris.push_back(std::move(tri));
      }
    const Accuracy a = accuracy(tris, pairs);
    std::printf("%-32s %9.2f %9.2f %9.2f %7.2f | %7.3f %7.3fm %7.3fm %7.3f\n", v.name,
                median(total), median(match), median(rest), median(total) / anchor, a.matched,
                a.medianError, a.p90Error, a.within3Sigma);
  }
  std::printf(
      "\nratio = ours / anchor (thread CPU time, medians); matched = fraction of all "
      "pixels; errors = |range - true range| over matched pixels; in 3sd = fraction "
      "within 3 sigma_range (sigma_disparity 0.5)\n");
  return 0;
}
