// The rendered panoramas have enough texture for real stereo matching: OpenCV's SGBM on the
// transposed pair of the office (the indoor paper's 720 x 100 panoramas, 80-pixel disparity
// range) recovers the true disparity within one pixel on most pixels away from depth edges.
#include "sim_world/omnistereo.h"
#include "sim_world/route.h"
#include "sim_world/world_parser.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

using namespace strata::sim_world;

TEST(StereoMatching, SgbmRecoversTheTrueDisparityOnTheOffice) {
  const Scene scene(loadWorld(std::string(STRATA_WORLDS_DIR) + "/office.world"));
  const auto pos = samplePositions(*scene.world().route("acquisition"));
  OmniStereoConfig cfg;  // 720 x 100, 2 grey levels of noise
  const int W = cfg.rig.camera.width, H = cfg.rig.camera.height, D = 80;
  std::map<ClassId, std::pair<long, long>> perClass;  // (interior pixels, within 1 px)
  long all = 0, allGood = 0;
  for (std::size_t k : {std::size_t(5), std::size_t(45), std::size_t(85)}) {
    const auto pose = robotPoseOnGround(scene.world(), pos[k].x, pos[k].y, pos[k].yaw);
    StereoPair pair = simulateOmniStereo(scene, pose, cfg, k + 1, mrpt::Clock::fromDouble(1.7e9));
    cv::Mat up(H, W, CV_8UC3, pair.upper.rgb.data()), lo(H, W, CV_8UC3, pair.lower.rgb.data());
    cv::Mat gu, gl, pu, pl, disp;
    cv::cvtColor(up, gu, cv::COLOR_RGB2GRAY);
    cv::cvtColor(lo, gl, cv::COLOR_RGB2GRAY);
    // Epipolar lines are columns: transpose, so the upper image is OpenCV's left image; pad
    // by the disparity range so that every row of the panorama can be matched.
    cv::copyMakeBorder(gu.t(), pu, 0, 0, D, 0, cv::BORDER_REPLICATE);
    cv::copyMakeBorder(gl.t(), pl, 0, 0, D, 0, cv::BORDER_REPLICATE);
    auto sgbm = cv::StereoSGBM::create(0, D, 5, 8 * 25, 32 * 25, 1, 0, 10, 100, 2);
    sgbm->compute(pu, pl, disp);
    for (int u = 0; u < W; ++u)
      for (int v = 0; v < H; ++v) {
        const float r = pair.upper.range[static_cast<std::size_t>(v) * W + u];
        if (r <= 0) continue;
        const double t = (cfg.rig.camera.cy() - v) / cfg.rig.camera.focal();
        const double truth = cfg.rig.disparity(r / std::sqrt(1 + t * t));
        if (v - truth < 0) continue;  // not in the lower image
        const short d = disp.at<short>(u, D + v);
        const bool good = d > 0 && std::abs(d / 16.0 - truth) < 1.0;
        ++all;
        allGood += good;
        // Interior: no depth edge within 3 pixels (block matching fails at edges whatever the
        // texture).
        bool interior = true;
        for (int du = -3; du <= 3 && interior; ++du)
          for (int dv = -3; dv <= 3 && interior; ++dv) {
            const float r2 =
                pair.upper.range[static_cast<std::size_t>(std::clamp(v + dv, 0, H - 1)) * W +
                                 static_cast<std::size_t>((u + du + W) % W)];
            interior = r2 > 0 && std::abs(r2 - r) < 0.05 * r;
          }
        if (!interior) continue;
        auto& c = perClass[pair.upper.labels[static_cast<std::size_t>(v) * W + u]];
        ++c.first;
        c.second += good;
      }
  }
  EXPECT_GT(static_cast<double>(allGood) / all, 0.75) << "of all pixels seen by both cameras";
  long interior = 0, interiorGood = 0;
  for (const auto& [cls, c] : perClass) {
    interior += c.first;
    interiorGood += c.second;
    if (c.first > 2000) {
      EXPECT_GT(static_cast<double>(c.second) / c.first, 0.75) << className(cls);
    }
  }
  EXPECT_GT(static_cast<double>(interiorGood) / interior, 0.9);
}
