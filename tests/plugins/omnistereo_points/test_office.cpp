// The omnistereo points against the simulator's ground truth on office.world: every pixel of
// the upper panorama has its true range from the upper camera centre (sim_world omnistereo.h).
// Figures: fraction of pixels matched, median / 90th-percentile range error, calibration of the
// range uncertainty (true range within 3 sigma), no-match pixels never become points; and the
// plugin through the harness on a simulated pair (the output contract of README.md).
#include "omnistereo_points/disparity.h"
#include "omnistereo_points/plugin.h"
#include "omnistereo_points/range_scan_output.h"
#include "omnistereo_points/triangulation.h"

#include "omnistereo_points/image_input.h"
#include "sim_world/omnistereo.h"
#include "sim_world/route.h"
#include "sim_world/world_parser.h"

#include <strata/camera_models.h>
#include <strata/testing.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace strata::omnistereo_points;
namespace sim = strata::sim_world;

namespace {

const sim::Scene& office() {
  static const sim::Scene scene(sim::loadWorld(std::string(STRATA_WORLDS_DIR) + "/office.world"));
  return scene;
}

struct Figures {
  long pixels = 0, truthPixels = 0, visible = 0, matchedVisible = 0, matched = 0,
       matchedWithTruth = 0, matchedNoTruth = 0;
  long within3Sigma = 0, within1Sigma = 0;
  std::vector<double> absError, relError;

  double quantile(std::vector<double> v, double q) const {
    if (v.empty()) return NAN;
    auto it = v.begin() + static_cast<std::ptrdiff_t>(q * (v.size() - 1));
    std::nth_element(v.begin(), it, v.end());
    return *it;
  }
};

void score(const TriangulatedImage& tri, const sim::Panorama& truth,
           const strata::OmniStereoRig& rig, Figures& f) {
  for (int v = 0; v < tri.height; ++v)
    for (int u = 0; u < tri.width; ++u) {
      const std::size_t i = tri.index(u, v);
      const double rt = truth.range[i], r = tri.range[i];
      ++f.pixels;
      f.truthPixels += rt > 0;
      // Seen by the lower camera too: the true disparity leaves the match inside its image.
      bool visible = false;
      if (rt > 0) {
        const double t = (rig.camera.cy() - v) / rig.camera.focal();
        visible = v - rig.disparity(rt / std::sqrt(1 + t * t)) >= -0.5;
      }
      f.visible += visible;
      if (!(r > 0)) continue;
      f.matchedVisible += visible;
      ++f.matched;
      if (!(rt > 0)) {
        ++f.matchedNoTruth;
        continue;
      }
      ++f.matchedWithTruth;
      const double e = std::abs(r - rt);
      f.absError.push_back(e);
      f.relError.push_back(e / rt);
      f.within3Sigma += e <= 3.0 * tri.sigmaRange[i];
      f.within1Sigma += e <= tri.sigmaRange[i];
    }
}

}  // namespace

TEST(OmniStereoOffice, RangesAgainstGroundTruth) {
  const auto& scene = office();
  const auto pos = sim::samplePositions(*scene.world().route("acquisition"));
  sim::OmniStereoConfig cfg;                        // 720 x 100, the sim's default rig and noise
  const DisparityMatcher matcher{MatcherParams{}};  // the plugin's defaults
  const TriangulationParams tp;
  Figures f;
  for (std::size_t k = 3; k < pos.size(); k += 12) {
    const auto pose = sim::robotPoseOnGround(scene.world(), pos[k].x, pos[k].y, pos[k].yaw);
    const sim::StereoPair pair =
        sim::simulateOmniStereo(scene, pose, cfg, k + 1, mrpt::Clock::fromDouble(1.7e9));
    MatchStats ms;
    const cv::Mat disp =
        matcher.compute(toGray(pair.obs->imageLeft), toGray(pair.obs->imageRight), &ms);
    const TriangulatedImage tri = triangulate(cfg.rig, disp, tp);
    score(tri, pair.upper, cfg.rig, f);
    // No-match pixels are no points: the point list is exactly the pixels with a range.
    long withRange = 0;
    for (float r : tri.range) withRange += r > 0;
    EXPECT_EQ(static_cast<std::size_t>(withRange), tri.points());
    for (std::size_t j = 0; j < tri.points(); ++j)
      ASSERT_GT(tri.range[tri.index(tri.u[j], tri.v[j])], 0.f);
  }
  const double matchedFrac = static_cast<double>(f.matched) / f.pixels;
  const double medAbs = f.quantile(f.absError, 0.5), p90Abs = f.quantile(f.absError, 0.9);
  const double medRel = f.quantile(f.relError, 0.5), p90Rel = f.quantile(f.relError, 0.9);
  const double calib = static_cast<double>(f.within3Sigma) / f.matchedWithTruth;
  const double visibleFrac = static_cast<double>(f.matchedVisible) / f.visible;
  const double calib1 = static_cast<double>(f.within1Sigma) / f.matchedWithTruth;
  std::printf("office: within 1 sigma %.3f (0.683 for a Gaussian)\n", calib1);
  std::printf(
      "office: %ld pixels, %.3f with truth, %.3f seen by both cameras; matched %.3f of all, "
      "%.3f of those seen by both; matched without truth %ld\n"
      "  range error median %.4f m (%.4f rel), p90 %.4f m (%.4f rel), within 3 sigma %.3f\n",
      f.pixels, static_cast<double>(f.truthPixels) / f.pixels,
      static_cast<double>(f.visible) / f.pixels, matchedFrac, visibleFrac, f.matchedNoTruth, medAbs,
      medRel, p90Abs, p90Rel, calib);
  // Measured (8 positions, seeds k + 1): matched 0.780 of all pixels (0.887 of those seen by
  // both cameras), median 0.052 m (2.0 %), p90 0.32 m (7.7 %), 0.968 within 3 sigma.
  EXPECT_GT(matchedFrac, 0.75);
  EXPECT_GT(visibleFrac, 0.85);
  EXPECT_LT(medAbs, 0.065);
  EXPECT_LT(medRel, 0.025);
  EXPECT_LT(p90Abs, 0.38);
  EXPECT_LT(p90Rel, 0.09);
  EXPECT_GT(calib, 0.95);
  EXPECT_GT(calib1, 0.75);  // 0.830 measured: sigma_disparity 0.5 is wide for the core
  EXPECT_EQ(f.matchedNoTruth, 0);
}

TEST(OmniStereoOffice, PluginOutputThroughTheHarness) {
  const auto& scene = office();
  const auto pos = sim::samplePositions(*scene.world().route("acquisition"));
  sim::OmniStereoConfig cfg;
  const auto pose = sim::robotPoseOnGround(scene.world(), pos[50].x, pos[50].y, pos[50].yaw);
  const auto stamp = mrpt::Clock::fromDouble(1.7e9 + 50);
  const sim::StereoPair pair = sim::simulateOmniStereo(scene, pose, cfg, 51, stamp);
  strata::testing::Harness<OmniStereoPointsSensor> h(
      std::map<std::string, std::string>{{"output_label", "STEREO_PTS"}});
  strata::Frame frame;
  frame.index = 50;
  frame.sourceRecord = "sim_omnistereo#50";
  frame.observations.insert(pair.obs);
  h.plugin().process(frame);
  const auto scan = frame.find<mrpt::obs::CObservation3DRangeScan>("STEREO_PTS");
  ASSERT_TRUE(scan);
  EXPECT_EQ(scan->timestamp, stamp);
  EXPECT_NEAR(scan->sensorPose.z(), cfg.rig.upperCenter().z, 1e-9);
  const auto cam = strata::decodePanorama(scan->cameraParams, strata::kCylindricalRangeImageName);
  ASSERT_TRUE(cam);
  ASSERT_EQ(cam->width, cfg.rig.camera.width);
  const auto& sr = scan->rangeImageOtherLayers.at(kSigmaRangeLayer);
  const auto& sd = scan->rangeImageOtherLayers.at(kSigmaDirectionLayer);
  std::vector<double> err;
  long within = 0, matched = 0;
  for (int v = 0; v < cam->height; ++v)
    for (int u = 0; u < cam->width; ++u) {
      const auto q = scan->rangeImage(v, u);
      ASSERT_EQ(q == 0, sr(v, u) == 0);
      ASSERT_EQ(q == 0, sd(v, u) == 0);
      if (!q) continue;
      ++matched;
      const double r = q * scan->rangeUnits;
      const double rt = pair.upper.range[static_cast<std::size_t>(v) * cam->width + u];
      err.push_back(std::abs(r - rt));
      within += std::abs(r - rt) <= 3 * sr(v, u) * scan->rangeUnits;
    }
  ASSERT_EQ(scan->points3D_x.size(), static_cast<std::size_t>(matched));
  std::nth_element(err.begin(), err.begin() + err.size() / 2, err.end());
  const double median = err[err.size() / 2];
  std::printf(
      "plugin, office position 50: matched %.3f, median error %.4f m, within 3 sigma %.3f\n",
      static_cast<double>(matched) / (cam->width * cam->height), median,
      static_cast<double>(within) / matched);
  EXPECT_GT(static_cast<double>(matched) / (cam->width * cam->height), 0.65);  // 0.696 measured
  EXPECT_LT(median, 0.09);                                                     // 0.074 m measured
  EXPECT_GT(static_cast<double>(within) / matched, 0.92);                      // 0.951 measured
  // The points sit where the range image says, in the upper camera's frame.
  for (std::size_t j = 0; j < scan->points3D_x.size(); j += 97) {
    const double r = std::sqrt(scan->points3D_x[j] * scan->points3D_x[j] +
                               scan->points3D_y[j] * scan->points3D_y[j] +
                               scan->points3D_z[j] * scan->points3D_z[j]);
    EXPECT_NEAR(r, scan->rangeImage(scan->points3D_idxs_y[j], scan->points3D_idxs_x[j]) * 0.001,
                0.0006);
  }
  EXPECT_NEAR(scan->stdError, h.plugin().report().numbers.at("mean_median_sigma_range_m"), 1e-6);
}
