// The virtual_scans plugin through the test harness: frames in, two labelled 2D scans out,
// errors naming the frame, pictures in save(), figures in report().
#include "synthetic_scene.h"
#include "virtual_scans/plugin.h"

#include <strata/errors.h>
#include <strata/testing.h>

#include <mrpt/obs/CObservation2DRangeScan.h>

#include <gtest/gtest.h>

#include <filesystem>

namespace strata::virtual_scans {
namespace {

using Harness = strata::testing::Harness<VirtualScansSensor>;
namespace fs = std::filesystem;
using Values = std::map<std::string, std::string>;

Frame frameWith(mrpt::obs::CObservation::Ptr obs, std::size_t index) {
  Frame f;
  f.index = index;
  f.sourceRecord = "campus.rawlog#" + std::to_string(index + 10);
  if (obs) f.observations.insert(obs);
  return f;
}

mrpt::obs::CObservation3DRangeScan::Ptr urbanObservation() {
  synth::SensorConfig cfg;
  cfg.noiseSigma = 0.01;
  return synth::renderObservation(synth::urbanScene(), cfg, true, true);
}

TEST(VirtualScansPlugin, AddsTwoLabelledScans) {
  Harness h(Values{{"debug_frames", "1"}});
  Frame f0 = frameWith(urbanObservation(), 0), f1 = frameWith(urbanObservation(), 1);
  h.plugin().process(f0);
  h.plugin().process(f1);
  for (const Frame* f : {&f0, &f1}) {
    const auto land = f->find<mrpt::obs::CObservation2DRangeScan>("LANDMARK_SCAN");
    const auto obst = f->find<mrpt::obs::CObservation2DRangeScan>("OBSTACLE_SCAN");
    ASSERT_TRUE(land && obst);
    EXPECT_EQ(land->getScanSize(), 360u);
    EXPECT_EQ(obst->getScanSize(), 360u);
    EXPECT_NEAR(land->aperture, 2 * M_PI * 359 / 360, 1e-5);
    std::size_t nl = 0, no = 0;
    for (std::size_t i = 0; i < 360; ++i) {
      nl += land->getScanRangeValidity(i);
      no += obst->getScanRangeValidity(i);
    }
    EXPECT_GT(nl, 60u);
    EXPECT_GT(no, 200u);
  }
  h.finish();
  const Report rep = h.plugin().report();
  EXPECT_EQ(rep.numbers.at("frames"), 2.0);
  EXPECT_GT(rep.numbers.at("mean_landmark_points"), 60.0);
  EXPECT_GT(rep.numbers.at("mean_obstacle_points"), 200.0);
  EXPECT_GT(rep.numbers.at("mean_segments"), 3.0);
  EXPECT_GT(rep.numbers.at("mean_ms_total"), 0.0);
  EXPECT_EQ(rep.texts.at("input"), "points3D");
  for (const char* fig : {"fig2_edges", "fig3_segments", "fig5_classes", "fig6_scans"}) {
    EXPECT_TRUE(fs::exists(h.outputDir() + "/frame_000001_" + fig + ".png")) << fig;
    EXPECT_FALSE(fs::exists(h.outputDir() + "/frame_000000_" + fig + ".png")) << fig;
  }
  fs::remove_all(h.outputDir());
}

TEST(VirtualScansPlugin, NotOrganisedIsADataErrorNamingTheFrame) {
  Harness h;
  auto obs = mrpt::obs::CObservation3DRangeScan::Create();
  obs->sensorLabel = "KINECT";
  Frame f = frameWith(obs, 3);
  try {
    h.plugin().process(f);
    FAIL() << "no error";
  } catch (const DataError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.source(), "campus.rawlog#13");
    EXPECT_NE(what.find("frame 3"), std::string::npos) << what;
    EXPECT_NE(what.find("KINECT"), std::string::npos) << what;
    EXPECT_NE(what.find("hasRangeImage"), std::string::npos) << what;
  }
  fs::remove_all(h.outputDir());
}

TEST(VirtualScansPlugin, MissingInput) {
  {
    Harness h;
    Frame f = frameWith(nullptr, 0);
    h.plugin().process(f);
    EXPECT_TRUE(f.observations.empty());
    EXPECT_EQ(h.plugin().report().numbers.at("frames_without_scan"), 1.0);
    fs::remove_all(h.outputDir());
  }
  {
    Harness h(Values{{"missing_input", "error"}, {"input_label", "VELODYNE"}});
    Frame f = frameWith(urbanObservation(), 0);  // labelled SCAN3D
    EXPECT_THROW(h.plugin().process(f), DataError);
    fs::remove_all(h.outputDir());
  }
}

TEST(VirtualScansPlugin, RotatingScanNeedsElevations) {
  auto rot = mrpt::obs::CObservationRotatingScan::Create();
  rot->sensorLabel = "LIDAR";
  const auto o3 = urbanObservation();
  rot->rowCount = 181;
  rot->columnCount = 360;
  rot->rangeResolution = o3->rangeUnits;
  rot->rangeImage = o3->rangeImage;
  rot->sensorPose = o3->sensorPose;
  {
    Harness h;
    Frame f = frameWith(rot, 0);
    EXPECT_THROW(h.plugin().process(f), DataError);
    fs::remove_all(h.outputDir());
  }
  Harness h(
      Values{{"rotating_elevations", "-45 45"}, {"landmark_label", "L"}, {"obstacle_label", "O"}});
  Frame f = frameWith(rot, 0);
  h.plugin().process(f);
  EXPECT_TRUE(f.find<mrpt::obs::CObservation2DRangeScan>("L"));
  EXPECT_TRUE(f.find<mrpt::obs::CObservation2DRangeScan>("O"));
  fs::remove_all(h.outputDir());
}

TEST(VirtualScansPlugin, ConfigErrors) {
  EXPECT_THROW(Harness(Values{{"rotating_elevations", "-45 up"}}), ConfigError);
  EXPECT_THROW(Harness(Values{{"landmark_label", "X"}, {"obstacle_label", "X"}}), ConfigError);
  EXPECT_THROW(Harness(Values{{"debug_frames", "first"}}), ConfigError);
  EXPECT_THROW(Harness(Values{{"min_range", "5"}, {"max_range", "2"}}), ConfigError);
  EXPECT_THROW(Harness(Values{{"d_rel_max", "0.5"}}), ConfigError);  // schema range
}

}  // namespace
}  // namespace strata::virtual_scans
