// The two Source plugins through strata::testing::Harness (parameters validated as the host
// does): frames, observations, odometry from uos poses, OctoMap NODE poses, config and data errors.
#include "scan_import_test_util.h"

#include "scan_import/frame_conversion.h"
#include "scan_import/plugin.h"

#include <strata/errors.h>
#include <strata/testing.h>

#include <mrpt/maps/CPointsMapXYZI.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/obs/CObservationPointCloud.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace strata::scan_import;
using strata::testing::Harness;

namespace {

constexpr double kDeg = M_PI / 180.0;

// A uos folder with `n` scans of a pitching scanner in a box room (3DTK axes, centimetres),
// 180 beams x 60 raw scans, with max-range returns (3276.7 cm) where a beam looks up through a
// "skylight", and poses moving 100 cm forward and turning 10 deg right per scan.
std::string writeUosFolder(int n, bool poses = true) {
  const std::string dir = scan_test::scratch("uos-folder");
  for (int s = 0; s < n; ++s) {
    std::string text;
    char buf[128];
    for (int k = 0; k < 60; ++k)
      for (int j = 0; j < 180; ++j) {
        const double phi = (-30.0 + 1.0 * k) * kDeg, th = j * kDeg;
        // MRPT direction (forward, left, up), then the room: walls 500 cm away, floor -50 cm.
        const double ux = std::sin(th) * std::cos(phi), uy = -std::cos(th),
                     uz = std::sin(th) * std::sin(phi);
        double t = 1e9;
        if (ux > 1e-9) t = std::min(t, 500 / ux);
        if (std::abs(uy) > 1e-9) t = std::min(t, 400 / std::abs(uy));
        if (uz < -1e-9) t = std::min(t, -50 / uz);
        if (uz > 1e-9) t = std::min(t, 250 / uz);
        if (uz > 0.35 && std::abs(uy) < 0.2) t = 3276.7;  // skylight: no return
        // 3DTK axes: x right = -y, y up = z, z forward = x.
        std::snprintf(buf, sizeof(buf), "%.6g %.6g %.6g\n", -t * uy, t * uz, t * ux);
        text += buf;
      }
    char name[64];
    std::snprintf(name, sizeof(name), "/scan%03d", s);
    scan_test::writeText(dir + name + ".3d", text);
    if (poses) {
      std::snprintf(buf, sizeof(buf), "0 0 %d\n0 %d 0\n", 100 * s, 10 * s);
      scan_test::writeText(dir + name + ".pose", buf);
    }
  }
  return dir;
}

template <class F>
void expectError(F&& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const strata::Error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(UosSource, FramesObservationsAndOdometry) {
  const std::string dir = writeUosFolder(3);
  Harness<UosSourcePlugin> h({{"folder", dir}, {"sensor_label", "LIDAR3D"}, {"previews", "1"}});
  auto& src = h.plugin();
  EXPECT_EQ(src.sizeHint(), 3u);
  std::vector<strata::Frame> frames;
  strata::Frame f;
  while (src.next(f)) {
    frames.push_back(f);
    f = strata::Frame{};
  }
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_DOUBLE_EQ(*src.progress(), 1.0);
  const auto obs = frames[1].find<mrpt::obs::CObservation3DRangeScan>("LIDAR3D");
  ASSERT_TRUE(obs);
  EXPECT_EQ(obs->rangeImage.rows(), 60);  // raw scans are rows (pitching scanner)
  EXPECT_EQ(obs->rangeImage.cols(), 180);
  EXPECT_NE(frames[1].sourceRecord.find("scan001.3d"), std::string::npos);
  EXPECT_DOUBLE_EQ(mrpt::Clock::toDouble(frames[1].timestamp), 2.0);
  // Poses: scan 2 is 2 m forward, turned 20 deg right (negative yaw).
  ASSERT_TRUE(frames[2].odometryAbsolute.has_value());
  EXPECT_NEAR(frames[2].odometryAbsolute->x(), 2.0, 1e-9);
  EXPECT_NEAR(frames[2].odometryAbsolute->yaw(), -20 * kDeg, 1e-9);
  EXPECT_FALSE(frames[0].odometryIncrement.has_value());
  ASSERT_TRUE(frames[2].odometryIncrement.has_value());
  const auto inc = frames[2].odometryIncrement->mean;
  const auto expected = *frames[2].odometryAbsolute - *frames[1].odometryAbsolute;
  EXPECT_NEAR(inc.x(), expected.x(), 1e-9);
  EXPECT_NEAR(inc.yaw(), -10 * kDeg, 1e-9);
  EXPECT_NEAR(frames[2].odometryIncrement->cov(0, 0), 0.05 * 0.05, 1e-12);
  EXPECT_FALSE(frames[2].groundTruth.has_value());
  h.finish();
  const auto r = src.report();
  EXPECT_EQ(r.numbers.at("frames"), 3);
  EXPECT_EQ(r.numbers.at("entries"), 3 * 60 * 180);
  EXPECT_GT(r.numbers.at("no_return_max_range"), 100);
  EXPECT_NEAR(r.numbers.at("no_return_range_m"), 32.767 * 0.999, 1e-3);
  EXPECT_EQ(r.numbers.at("organised_by_profiles"), 3);
  EXPECT_EQ(r.texts.at("raw_scans_are"), "rows");
  EXPECT_TRUE(std::filesystem::exists(h.outputDir() + "/scan_000_top.png"));
  EXPECT_TRUE(std::filesystem::exists(h.outputDir() + "/scan_000_range.png"));
  EXPECT_FALSE(std::filesystem::exists(h.outputDir() + "/scan_001_top.png"));
}

TEST(UosSource, GroundTruthPointCloudAndRange) {
  const std::string dir = writeUosFolder(3);
  Harness<UosSourcePlugin> h({{"folder", dir},
                              {"first_scan", "1"},
                              {"last_scan", "1"},
                              {"pose_as", "ground_truth"},
                              {"output", "both"},
                              {"sensor_pose", "0 0 0.5 0 0 0"}});
  strata::Frame f;
  ASSERT_TRUE(h.plugin().next(f));
  ASSERT_TRUE(f.groundTruth.has_value());
  EXPECT_FALSE(f.odometryAbsolute.has_value());
  // The robot is sensor_pose below the scan frame.
  EXPECT_NEAR(f.groundTruth->z(), -0.5, 1e-9);
  EXPECT_NEAR(f.groundTruth->x(), 1.0, 1e-9);
  EXPECT_TRUE(f.find<mrpt::obs::CObservation3DRangeScan>("scan3d"));
  const auto cloud = f.find<mrpt::obs::CObservationPointCloud>("scan3d_cloud");
  ASSERT_TRUE(cloud);
  EXPECT_NEAR(cloud->sensorPose.z(), 0.5, 1e-12);
  EXPECT_GT(cloud->pointcloud->size(), 9000u);
  EXPECT_FALSE(h.plugin().next(f));
}

TEST(UosSource, ConfigAndDataErrors) {
  const std::string dir = writeUosFolder(2, false);
  expectError(
      [&] {
        Harness<UosSourcePlugin> h({{"folder", dir}, {"first_scan", "3"}, {"last_scan", "1"}});
      },
      "before first_scan");
  expectError([&] { Harness<UosSourcePlugin> h({{"folder", dir + "/nope"}}); }, "no such folder");
  expectError(
      [&] {
        Harness<UosSourcePlugin> h({{"folder", dir}, {"intensity_column", "2"}});
      },
      "x y z");
  expectError(
      [&] {
        Harness<UosSourcePlugin> h({{"folder", dir}, {"organise", "none"}});
      },
      "needs a range image");
  expectError([&] { Harness<UosSourcePlugin> h({{"folder", dir}, {"unit", "km"}}); }, "unit");
  expectError(
      [&] {
        Harness<UosSourcePlugin> h({{"folder", dir}, {"first_scan", "5"}});
      },
      "no scan numbered 5");
  {
    Harness<UosSourcePlugin> h({{"folder", dir}});
    strata::Frame f;
    expectError([&] { h.plugin().next(f); }, "no scan000.pose");
  }
  {
    Harness<UosSourcePlugin> h({{"folder", dir},
                                {"require_pose", "false"},
                                {"output", "point_cloud"},
                                {"organise", "none"}});
    strata::Frame f;
    ASSERT_TRUE(h.plugin().next(f));
    EXPECT_FALSE(f.odometryAbsolute.has_value());
    EXPECT_TRUE(f.find<mrpt::obs::CObservationPointCloud>());
    EXPECT_FALSE(f.find<mrpt::obs::CObservation3DRangeScan>());
  }
  {
    // Centimetre data read as metres: the median range (several hundred m) is implausible.
    Harness<UosSourcePlugin> h({{"folder", dir}, {"unit", "m"}, {"require_pose", "false"}});
    strata::Frame f;
    expectError([&] { h.plugin().next(f); }, "is the unit right?");
  }
  scan_test::writeText(dir + "/scan000.3d", "1 2 3\n4 5\n");
  {
    Harness<UosSourcePlugin> h({{"folder", dir}, {"require_pose", "false"}});
    strata::Frame f;
    expectError([&] { h.plugin().next(f); }, "scan000.3d: line 2: 2 number(s), expected 3");
  }
}

TEST(UosSource, FramesFileAndReflectanceColumn) {
  // A uosr-style scan (x y z reflectance) with slam6D's .frames history (last line wins).
  const std::string dir = scan_test::scratch("uos-frames");
  std::string text;
  char buf[128];
  for (int k = 0; k < 30; ++k)
    for (int j = 0; j < 90; ++j) {
      const double phi = (-20.0 + 1.0 * k) * kDeg, th = 2.0 * j * kDeg;
      const double ux = std::sin(th) * std::cos(phi), uy = -std::cos(th),
                   uz = std::sin(th) * std::sin(phi);
      const double t = 300.0;  // a sphere of 3 m around the scanner
      std::snprintf(buf, sizeof(buf), "%.6g %.6g %.6g %d\n", -t * uy, t * uz, t * ux, -(j % 10));
      text += buf;
    }
  scan_test::writeText(dir + "/scan000.3d", text);
  // Identity, then a 90 deg turn about 3DTK's up axis (ry = +90: to the right) and 2 m ahead.
  scan_test::writeText(dir + "/scan000.frames",
                       "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 2\n"
                       "0 0 -1 0 0 1 0 0 1 0 0 0 0 0 200 1 1\n");
  Harness<UosSourcePlugin> h(
      {{"folder", dir}, {"pose_file", "frames"}, {"intensity_column", "4"}, {"output", "both"}});
  strata::Frame f;
  ASSERT_TRUE(h.plugin().next(f));
  ASSERT_TRUE(f.odometryAbsolute.has_value());
  EXPECT_NEAR(f.odometryAbsolute->x(), 2.0, 1e-9);
  EXPECT_NEAR(f.odometryAbsolute->yaw(), -M_PI / 2, 1e-9);
  const auto cloud = f.find<mrpt::obs::CObservationPointCloud>("scan3d_cloud");
  ASSERT_TRUE(cloud);
  const auto xyzi = std::dynamic_pointer_cast<mrpt::maps::CPointsMapXYZI>(cloud->pointcloud);
  ASSERT_TRUE(xyzi);
  EXPECT_EQ(xyzi->size(), 30u * 90u);
  EXPECT_FLOAT_EQ(xyzi->getPointIntensity(3), -3.0f);
  const auto scan = f.find<mrpt::obs::CObservation3DRangeScan>("scan3d");
  ASSERT_TRUE(scan);
  EXPECT_TRUE(scan->hasIntensityImage);
  EXPECT_EQ(scan->intensityImage.getWidth(), 90u);
  EXPECT_EQ(scan->intensityImage.getHeight(), 30u);
}

TEST(PointCloudSource, PcdPlyAndXyzFiles) {
  const std::string dir = scan_test::scratch("pc-source");
  auto pts = scan_test::samplePoints(200);
  pts[7].x = std::nanf("");
  scan_test::writeBytes(dir + "/a.pcd", scan_test::pcdBytes(pts, "binary"));
  scan_test::writeBytes(dir + "/b.ply", scan_test::plyBytes(pts, "binary_little_endian"));
  scan_test::writeText(dir + "/c.xyz", "1 2 3\n0 0 0\n4 5 6\n");
  Harness<PointCloudSourcePlugin> h({{"file", dir}});
  EXPECT_FALSE(h.plugin().sizeHint().has_value());  // the xyz file may hold NODE scans
  std::vector<strata::Frame> frames;
  strata::Frame f;
  while (h.plugin().next(f)) {
    frames.push_back(f);
    f = strata::Frame{};
  }
  ASSERT_EQ(frames.size(), 3u);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto c = frames[k].find<mrpt::obs::CObservationPointCloud>("scan3d");
    ASSERT_TRUE(c);
    EXPECT_EQ(c->pointcloud->size(), 199u);  // the NaN point is dropped
  }
  const auto c = frames[2].find<mrpt::obs::CObservationPointCloud>("scan3d");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->pointcloud->size(), 2u);  // (0,0,0) is a no-return
  const auto r = h.plugin().report();
  EXPECT_EQ(r.numbers.at("nan_points_dropped"), 2);
  EXPECT_EQ(r.numbers.at("no_return_zero"), 1);
  EXPECT_EQ(r.numbers.at("files"), 3);
}

TEST(PointCloudSource, OrganisedPcdBecomesARangeScan) {
  const std::string dir = scan_test::scratch("pc-organised");
  std::vector<scan_test::P> pts;
  // A 20 x 10 optical-frame depth image of a wall 2 m ahead; row 0 is the top.
  for (int r = 0; r < 10; ++r)
    for (int c = 0; c < 20; ++c) pts.push_back({0.1f * (c - 10), 0.1f * (r - 5), 2.0f, 1.0f});
  pts[0].x = pts[0].y = pts[0].z = std::nanf("");
  scan_test::writeBytes(dir + "/o.pcd", scan_test::pcdBytes(pts, "binary_compressed", 20, 10));
  Harness<PointCloudSourcePlugin> h({{"file", dir + "/o.pcd"}, {"axes", "optical"}});
  EXPECT_EQ(h.plugin().sizeHint(), 1u);
  strata::Frame f;
  ASSERT_TRUE(h.plugin().next(f));
  const auto obs = f.find<mrpt::obs::CObservation3DRangeScan>();
  ASSERT_TRUE(obs);
  ASSERT_EQ(obs->rangeImage.rows(), 10);
  ASSERT_EQ(obs->rangeImage.cols(), 20);
  // The file's top-left pixel (NaN) is the image's top-left = last row (rows bottom up).
  EXPECT_EQ(obs->rangeImage(9, 0), 0);
  // File row 9 (bottom, y = +0.4 down in optical axes) is image row 0, lowest z.
  EXPECT_NEAR(obs->rangeImage(0, 10) * obs->rangeUnits, std::hypot(2.0, 0.4), 0.001);
  EXPECT_EQ(obs->points3D_x.size(), 199u);
  EXPECT_TRUE(obs->hasIntensityImage);
}

TEST(PointCloudSource, OctomapGraphPoses) {
  const std::string dir = scan_test::scratch("pc-graph");
  scan_test::writeText(dir + "/g.graph",
                       "# scan graph\nNODE 0 0 0 0 0 0\n1 0 0\n2 0 0\nNODE 1 0 0 0 0 0.5\n1 1 0\n");
  Harness<PointCloudSourcePlugin> h({{"file", dir + "/g.graph"}, {"format", "xyz"}});
  strata::Frame a, b, c;
  ASSERT_TRUE(h.plugin().next(a));
  ASSERT_TRUE(h.plugin().next(b));
  EXPECT_FALSE(h.plugin().next(c));
  ASSERT_TRUE(b.odometryAbsolute.has_value());
  EXPECT_NEAR(b.odometryAbsolute->yaw(), 0.5, 1e-12);
  ASSERT_TRUE(b.odometryIncrement.has_value());
  EXPECT_NEAR(b.odometryIncrement->mean.x(), 1.0, 1e-12);
  EXPECT_NE(b.sourceRecord.find("#node1"), std::string::npos);
  EXPECT_EQ(h.plugin().report().numbers.at("node_scans"), 2);
}

TEST(PointCloudSource, ErrorsNameFileAndLine) {
  const std::string dir = scan_test::scratch("pc-errors");
  scan_test::writeText(dir + "/bad.xyz", "1 2 3\n1 2 three\n");
  {
    Harness<PointCloudSourcePlugin> h({{"file", dir + "/bad.xyz"}});
    strata::Frame f;
    expectError([&] { h.plugin().next(f); }, "bad.xyz: line 2, column 5: 'three' is not a number");
  }
  expectError(
      [&] {
        Harness<PointCloudSourcePlugin> h({{"file", dir + "/*.pcd"}});
      },
      "no file matches");
  scan_test::writeText(dir + "/u.xyz", "1 2 3\n");
  expectError(
      [&] {
        Harness<PointCloudSourcePlugin> h(
            {{"file", dir + "/u.xyz"}, {"output", "range_scan"}, {"organise", "none"}});
      },
      "needs a range image");
  {
    Harness<PointCloudSourcePlugin> h({{"file", dir + "/u.xyz"}, {"output", "range_scan"}});
    strata::Frame f;
    expectError([&] { h.plugin().next(f); }, "no range image");
  }
  expectError(
      [&] {
        Harness<PointCloudSourcePlugin> h(
            {{"file", dir + "/u.xyz"}, {"min_range", "2"}, {"max_range", "1"}});
      },
      "not above min_range");
}
