// The plugin through the test harness on analytic pairs: one CObservation3DRangeScan added per
// stereo pair with the pair's timestamp and the upper camera's pose, ranges near the truth,
// errors naming the frame, pictures in save(), figures in report(), config errors.
#include "omnistereo_points/plugin.h"
#include "omnistereo_points/range_scan_output.h"
#include "synthetic_pair.h"

#include <strata/camera_models.h>
#include <strata/errors.h>
#include <strata/testing.h>

#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservation3DRangeScan.h>

#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include <filesystem>

using namespace strata::omnistereo_points;
using Harness = strata::testing::Harness<OmniStereoPointsSensor>;
using Values = std::map<std::string, std::string>;
namespace fs = std::filesystem;

namespace {

strata::Frame frameWith(mrpt::obs::CObservation::Ptr obs, std::size_t index) {
  strata::Frame f;
  f.index = index;
  f.sourceRecord = "office.rawlog#" + std::to_string(index + 5);
  if (obs) f.observations.insert(obs);
  return f;
}

std::string messageOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const strata::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(OmniStereoPointsPlugin, AddsTheRangeScanOfEachPair) {
  synth::PairConfig c;
  c.radius = [](double az) { return 2.0 + 0.5 * std::cos(az); };  // 1.5 .. 2.5 m
  const synth::Pair p = synth::makePair(c);
  Harness h(Values{{"debug_frames", "1"}});
  strata::Frame f0 = frameWith(synth::toObservation(p, true, 1.7e9), 0);
  strata::Frame f1 = frameWith(synth::toObservation(p, false, 1.7e9 + 1), 1);
  h.plugin().process(f0);
  h.plugin().process(f1);
  for (const strata::Frame* f : {&f0, &f1}) {
    ASSERT_EQ(f->observations.size(), 2u);
    const auto scan = f->find<mrpt::obs::CObservation3DRangeScan>("OMNI_POINTS");
    ASSERT_TRUE(scan);
    const auto stereo = f->find<mrpt::obs::CObservationStereoImages>();
    EXPECT_EQ(scan->timestamp, stereo->timestamp);
    EXPECT_NEAR(scan->sensorPose.z(), 1.30, 1e-9);
    EXPECT_NEAR(scan->sensorPose.x(), 0.0, 1e-12);
    EXPECT_FALSE(scan->range_is_depth);
    ASSERT_EQ(scan->rangeImage.rows(), 100);
    long matched = 0, good = 0, within3 = 0;
    const auto& sr = scan->rangeImageOtherLayers.at(kSigmaRangeLayer);
    for (int v = 0; v < 100; ++v)
      for (int u = 0; u < 720; ++u) {
        if (!scan->rangeImage(v, u)) continue;
        ++matched;
        const double r = scan->rangeImage(v, u) * 0.001;
        const double truth = p.trueRange[static_cast<std::size_t>(v) * 720 + u];
        good += std::abs(r - truth) < 0.02 * truth;
        within3 += std::abs(r - truth) <= 3 * sr(v, u) * 0.001;
      }
    EXPECT_GT(matched, 60000);  // of 72000 (the top rows are not seen by the lower camera)
    EXPECT_GT(static_cast<double>(good) / matched, 0.85);  // 0.89 measured
    EXPECT_GT(static_cast<double>(within3) / matched, 0.99);
    EXPECT_EQ(scan->points3D_x.size(), static_cast<std::size_t>(matched));
  }
  h.finish();
  EXPECT_TRUE(fs::exists(fs::path(h.outputDir()) / "frame_000001_disparity.png"));
  EXPECT_FALSE(fs::exists(fs::path(h.outputDir()) / "frame_000000_disparity.png"));
  const cv::Mat png = cv::imread((fs::path(h.outputDir()) / "frame_000001_disparity.png").string(),
                                 cv::IMREAD_UNCHANGED);
  EXPECT_EQ(png.rows, 200);
  EXPECT_EQ(png.cols, 720);
  const auto rep = h.plugin().report();
  EXPECT_EQ(rep.numbers.at("frames"), 2);
  EXPECT_GT(rep.numbers.at("mean_matched_fraction"), 0.83);
  EXPECT_GT(rep.numbers.at("mean_median_sigma_range_m"), 0.0);
  fs::remove_all(h.outputDir());
}

TEST(OmniStereoPointsPlugin, MissingInputIsSkippedOrAnError) {
  Harness skip;
  strata::Frame f = frameWith(mrpt::obs::CObservation2DRangeScan::Create(), 3);
  skip.plugin().process(f);
  EXPECT_EQ(f.observations.size(), 1u);
  EXPECT_EQ(skip.plugin().report().numbers.at("frames_without_stereo"), 1);
  Harness err(Values{{"missing_input", "error"}, {"input_label", "OMNI"}});
  const auto msg = messageOf([&] { err.plugin().process(f); });
  EXPECT_NE(msg.find("office.rawlog#8"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'OMNI'"), std::string::npos) << msg;
}

TEST(OmniStereoPointsPlugin, BadObservationsAreDataErrorsNamingTheRecord) {
  const synth::Pair p = synth::makePair(synth::PairConfig{});
  Harness h;
  {  // not a panorama rig
    auto obs = synth::toObservation(p, false);
    obs->leftCamera.cameraName = "pinhole";
    strata::Frame f = frameWith(obs, 0);
    const auto msg = messageOf([&] { h.plugin().process(f); });
    EXPECT_NE(msg.find("office.rawlog#5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("cylindrical panoramas"), std::string::npos) << msg;
    EXPECT_THROW(h.plugin().process(f), strata::DataError);
  }
  {  // images of another size than the cameras say
    auto obs = synth::toObservation(p, false);
    obs->imageRight =
        mrpt::img::CImage(cv::Mat(p.lower, cv::Rect(0, 0, 360, 100)).clone(), mrpt::img::DEEP_COPY);
    strata::Frame f = frameWith(obs, 1);
    const auto msg = messageOf([&] { h.plugin().process(f); });
    EXPECT_NE(msg.find("360 x 100 (lower)"), std::string::npos) << msg;
  }
  {  // an empty image
    auto obs = synth::toObservation(p, false);
    obs->imageLeft = mrpt::img::CImage();
    strata::Frame f = frameWith(obs, 2);
    const auto msg = messageOf([&] { h.plugin().process(f); });
    EXPECT_NE(msg.find("office.rawlog#7"), std::string::npos) << msg;
  }
  {  // a non-positive baseline
    auto obs = synth::toObservation(p, false);
    obs->rightCameraPose = mrpt::poses::CPose3DQuat(mrpt::poses::CPose3D(0, 0, 0.1, 0, 0, 0));
    strata::Frame f = frameWith(obs, 3);
    EXPECT_THROW(h.plugin().process(f), strata::DataError);
  }
}

TEST(OmniStereoPointsPlugin, ConfigErrors) {
  EXPECT_THROW(Harness(Values{{"num_disparities", "70"}}), strata::ConfigError);
  EXPECT_THROW(Harness(Values{{"matcher", "bm"}, {"block_size", "3"}}), strata::ConfigError);
  EXPECT_THROW(Harness(Values{{"block_size", "4"}}), strata::ConfigError);
  EXPECT_THROW(Harness(Values{{"output_label", ""}}), strata::ConfigError);
  EXPECT_THROW(Harness(Values{{"max_range", "100"}}), strata::ConfigError);
  EXPECT_THROW(Harness(Values{{"min_range", "5"}, {"max_range", "4"}}), strata::ConfigError);
  EXPECT_THROW(Harness(Values{{"debug_frames", "x"}}), strata::ConfigError);
  EXPECT_THROW(Harness(Values{{"sigma_disparity", "0"}}), strata::ConfigError);
  try {
    Harness(Values{{"num_disparities", "70"}});
  } catch (const strata::ConfigError& e) {
    EXPECT_EQ(e.key(), "num_disparities");
  }
  EXPECT_NO_THROW(Harness(Values{{"matcher", "bm"}, {"block_size", "9"}, {"prefilter_cap", "31"}}));
}
