// From MRPT observations to the paper's range image layout, and back to 2D scans.
#include "synthetic_scene.h"
#include "virtual_scans/scan_adapter.h"
#include "virtual_scans/scan_output.h"

#include <mrpt/maps/CSimplePointsMap.h>

#include <gtest/gtest.h>

namespace strata::virtual_scans {
namespace {

using synth::SensorConfig;

/// Every pixel of `got` matches `want` (same validity, positions within `tol`).
void expectSameImage(const RangeImage& got, const RangeImage& want, double tol) {
  ASSERT_EQ(got.rows, want.rows);
  ASSERT_EQ(got.cols, want.cols);
  std::size_t mismatches = 0;
  for (std::size_t k = 0; k < want.size(); ++k) {
    if (got.valid(k) != want.valid(k)) {
      ++mismatches;
      continue;
    }
    if (!want.valid(k)) continue;
    if (std::fabs(got.x[k] - want.x[k]) > tol || std::fabs(got.y[k] - want.y[k]) > tol ||
        std::fabs(got.z[k] - want.z[k]) > tol || std::fabs(got.range[k] - want.range[k]) > tol ||
        std::fabs(got.radial[k] - want.radial[k]) > tol)
      ++mismatches;
  }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_EQ(got.fullTurn, want.fullTurn);
  EXPECT_NEAR(got.azimuthStep, want.azimuthStep, 1e-9);
  for (std::size_t i = 0; i < want.cols; ++i)
    EXPECT_NEAR(std::remainder(got.azimuth[i] - want.azimuth[i], 2 * M_PI), 0.0, 1e-4) << i;
}

TEST(ScanAdapter, SphericalLayoutWithoutPoints) {
  const auto scene = synth::urbanScene();
  const SensorConfig cfg;
  const RangeImage want = synth::renderImage(scene, cfg);
  const auto obs = synth::renderObservation(scene, cfg, false, true);
  ScanAdapter adapter;
  RangeImage got;
  AdapterInfo info;
  adapter.convert(*obs, got, info);
  EXPECT_EQ(info.source, "spherical layout");
  EXPECT_FALSE(info.rowsFlipped);
  EXPECT_FALSE(info.columnsReversed);
  EXPECT_LT(info.maxAzimuthDeviation, 1e-4);
  EXPECT_TRUE(got.fullTurn);
  EXPECT_NEAR(got.azimuth0, -M_PI, 1e-6);  // normalised to [-pi, pi)
  expectSameImage(got, want, 2e-3);        // 1 mm range units
}

// scan_import's layout: points3D with pixel indices, columns left to right (decreasing
// azimuth), a dummy pinhole in cameraParams.
TEST(ScanAdapter, PointsLeftToRightAreReversed) {
  const auto scene = synth::urbanScene();
  SensorConfig cfg;
  cfg.yaw = 30.0 * M_PI / 180.0;  // sensor turned and off the robot's centre
  cfg.offsetX = 0.2;
  cfg.offsetY = -0.1;
  const RangeImage want = synth::renderImage(scene, cfg);
  const auto obs = synth::renderObservation(scene, cfg, true, false, true, false);
  ScanAdapter adapter;
  RangeImage got;
  AdapterInfo info;
  adapter.convert(*obs, got, info);
  EXPECT_EQ(info.source, "points3D");
  EXPECT_TRUE(info.columnsReversed);
  EXPECT_FALSE(info.rowsFlipped);
  EXPECT_NEAR(got.sensorX, 0.2, 1e-9);
  EXPECT_NEAR(got.sensorY, -0.1, 1e-9);
  expectSameImage(got, want, 2e-3);
}

TEST(ScanAdapter, TopDownRowsAreFlipped) {
  const auto scene = synth::urbanScene();
  const SensorConfig cfg;
  const RangeImage want = synth::renderImage(scene, cfg);
  for (bool layout : {false, true}) {
    const auto obs = synth::renderObservation(scene, cfg, true, layout, false, true);
    ScanAdapter adapter;
    RangeImage got;
    AdapterInfo info;
    adapter.convert(*obs, got, info);
    EXPECT_TRUE(info.rowsFlipped) << layout;
    expectSameImage(got, want, 2e-3);
  }
}

TEST(ScanAdapter, CrowdedPixelKeepsThePointMatchingItsRange) {
  const auto scene = synth::urbanScene();
  const SensorConfig cfg;
  const auto obs = synth::renderObservation(scene, cfg, true, false);
  ScanAdapter adapter;
  RangeImage ref, got;
  AdapterInfo info;
  adapter.convert(*obs, ref, info);
  // A second entry for the first point's pixel, twice as far; and one with no pixel.
  obs->points3D_x.push_back(2 * obs->points3D_x[0]);
  obs->points3D_y.push_back(2 * obs->points3D_y[0]);
  obs->points3D_z.push_back(2 * obs->points3D_z[0]);
  obs->points3D_idxs_x.push_back(obs->points3D_idxs_x[0]);
  obs->points3D_idxs_y.push_back(obs->points3D_idxs_y[0]);
  obs->points3D_x.push_back(1);
  obs->points3D_y.push_back(1);
  obs->points3D_z.push_back(1);
  obs->points3D_idxs_x.push_back(65535);
  obs->points3D_idxs_y.push_back(65535);
  adapter.convert(*obs, got, info);
  EXPECT_EQ(info.pointsWithoutPixel, 1u);
  expectSameImage(got, ref, 1e-6);
}

TEST(ScanAdapter, RotatingScan) {
  const auto scene = synth::urbanScene();
  const SensorConfig cfg;
  const RangeImage want = synth::renderImage(scene, cfg);
  const auto o3 = synth::renderObservation(scene, cfg, false, true);
  mrpt::obs::CObservationRotatingScan rot;
  rot.rowCount = static_cast<std::uint16_t>(cfg.rows);
  rot.columnCount = static_cast<std::uint16_t>(cfg.cols);
  rot.rangeResolution = 0.001;
  rot.startAzimuth = cfg.az0;
  rot.azimuthSpan = 2 * M_PI;
  rot.maxRange = cfg.maxRange;
  rot.sensorPose = o3->sensorPose;
  // Ring 0 = the highest beam, to check the rows are sorted bottom up.
  rot.rangeImage.setZero(cfg.rows, cfg.cols);
  for (std::size_t r = 0; r < cfg.rows; ++r)
    for (std::size_t c = 0; c < cfg.cols; ++c)
      rot.rangeImage(static_cast<int>(cfg.rows - 1 - r), static_cast<int>(c)) =
          o3->rangeImage(static_cast<int>(r), static_cast<int>(c));
  RangeImage got;
  AdapterInfo info;
  ScanAdapter without;
  EXPECT_THROW(without.convert(rot, got, info), AdapterError);
  AdapterOptions opt;
  opt.rotatingElevationsRad = {45.0 * M_PI / 180.0, -45.0 * M_PI / 180.0};
  ScanAdapter adapter(opt);
  adapter.convert(rot, got, info);
  EXPECT_TRUE(info.rowsFlipped);
  expectSameImage(got, want, 2e-3);
}

TEST(ScanAdapter, RangeLimits) {
  const auto scene = synth::urbanScene();
  const auto obs = synth::renderObservation(scene, SensorConfig{}, true, true);
  AdapterOptions opt;
  opt.minRange = 2.0;
  opt.maxRange = 15.0;
  ScanAdapter adapter(opt);
  RangeImage got;
  AdapterInfo info;
  adapter.convert(*obs, got, info);
  EXPECT_GT(info.droppedByRange, 1000u);
  for (std::size_t k = 0; k < got.size(); ++k)
    if (got.valid(k)) {
      EXPECT_GE(got.range[k], 2.0f);
      EXPECT_LE(got.range[k], 15.0f);
    }
  EXPECT_DOUBLE_EQ(got.maxRange, 15.0);
}

TEST(ScanAdapter, RefusesWhatIsNotOrganised) {
  ScanAdapter adapter;
  RangeImage img;
  AdapterInfo info;
  mrpt::obs::CObservation3DRangeScan none;  // no range image
  try {
    adapter.convert(none, img, info);
    FAIL() << "no error";
  } catch (const AdapterError& e) {
    EXPECT_NE(std::string(e.what()).find("hasRangeImage"), std::string::npos) << e.what();
  }
  // A depth camera: a range image, but no points and no spherical layout.
  auto cam = synth::renderObservation(synth::urbanScene(), SensorConfig{}, false, false);
  EXPECT_THROW(adapter.convert(*cam, img, info), AdapterError);
  // Too few rows for eq. (1).
  mrpt::obs::CObservation3DRangeScan flat;
  flat.hasRangeImage = true;
  flat.rangeImage_setSize(2, 100);
  EXPECT_THROW(adapter.convert(flat, img, info), AdapterError);
}

// The 2D scan's rays sit on the columns: MRPT's ray angle + the scan's yaw is the column's
// azimuth, and the ray's end point is the ground projection of the chosen 3D point.
TEST(ScanOutput, RaysOnTheColumns) {
  SensorConfig cfg;
  cfg.yaw = 0.3;
  cfg.offsetX = 0.25;
  const RangeImage img = synth::renderImage(synth::urbanScene(), cfg);
  VirtualScan scan;
  scan.reset(img.cols);
  for (std::size_t i = 0; i < img.cols; i += 3) {  // some point of every third column
    const std::size_t k = img.index(i, 120);
    if (!img.valid(k)) continue;
    scan.pixel[i] = static_cast<std::int32_t>(k);
    scan.range[i] = img.radial[k];
  }
  ScanOutputOptions o;
  o.label = "LANDMARK_SCAN";
  const auto obs = toRangeScan(img, scan, o);
  ASSERT_EQ(obs->getScanSize(), img.cols);
  EXPECT_NEAR(obs->aperture, 2 * M_PI * 359.0 / 360.0, 1e-5);
  EXPECT_DOUBLE_EQ(obs->sensorPose.z(), 0.0);
  for (std::size_t i = 0; i < img.cols; ++i) {
    EXPECT_NEAR(
        std::remainder(obs->getScanAngle(i) + obs->sensorPose.yaw() - img.azimuth[i], 2 * M_PI),
        0.0, 1e-5);
    EXPECT_EQ(obs->getScanRangeValidity(i), scan.has(i));
  }
  mrpt::maps::CSimplePointsMap map;
  map.insertionOptions.minDistBetweenLaserPoints = 0;
  map.insertObservation(*obs);
  ASSERT_EQ(map.size(), scan.count());
  std::size_t p = 0;
  for (std::size_t i = 0; i < img.cols; ++i) {
    if (!scan.has(i)) continue;
    float x, y;
    map.getPoint(p++, x, y);
    const auto k = static_cast<std::size_t>(scan.pixel[i]);
    EXPECT_NEAR(x, img.x[k], 2e-3) << i;
    EXPECT_NEAR(y, img.y[k], 2e-3) << i;
  }
}

}  // namespace
}  // namespace strata::virtual_scans
