// The real scans of ../shared/datasets: 3DTK's two uos sample scans and OctoMap's scan.dat.bz2.
// Skipped with a message when the folder is absent. Writes the preview PNGs (top view and range
// image of each scan) into <build>/scan_import_previews for a person to look at.
#include "scan_import/cloud_sequence.h"
#include "scan_import/plugin.h"
#include "scan_import/preview.h"
#include "scan_import/uos_sequence.h"

#include <strata/testing.h>
#include <strata_test_support.h>

#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/obs/CObservation3DRangeScan.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

using namespace strata::scan_import;

namespace {

constexpr double kDeg = M_PI / 180.0;

std::string previewDir() {
  const std::string d = std::string(STRATA_BINARY_DIR) + "/scan_import_previews";
  std::filesystem::create_directories(d);
  return d;
}

/// Height (m) of the most populated 5 cm bin of z among valid points whose horizontal distance
/// is in [r0, r1] and whose z is in [z0, z1].
double dominantHeight(const ScanData& s, const std::vector<ReturnKind>& k, double r0, double r1,
                      double z0, double z1) {
  std::map<int, int> bins;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    if (k[i] != ReturnKind::Valid) continue;
    const auto& p = s.points[i];
    const double r = std::hypot(p.x, p.y);
    if (r < r0 || r > r1 || p.z < z0 || p.z > z1) continue;
    ++bins[static_cast<int>(std::floor(p.z / 0.05))];
  }
  auto best = std::max_element(bins.begin(), bins.end(),
                               [](const auto& a, const auto& b) { return a.second < b.second; });
  return best == bins.end() ? NAN : (best->first + 0.5) * 0.05;
}

/// Median distance (m) from every 20th valid point of `b`, moved by `pose`, to the nearest
/// valid point of `a`.
double medianNearest(const ScanData& a, const std::vector<ReturnKind>& ka, const ScanData& b,
                     const std::vector<ReturnKind>& kb, const mrpt::poses::CPose3D& pose) {
  mrpt::maps::CSimplePointsMap map;
  for (std::size_t i = 0; i < a.points.size(); ++i)
    if (ka[i] == ReturnKind::Valid)
      map.insertPointFast(a.points[i].x, a.points[i].y, a.points[i].z);
  map.mark_as_modified();
  std::vector<double> d;
  for (std::size_t i = 0; i < b.points.size(); i += 20) {
    if (kb[i] != ReturnKind::Valid) continue;
    double gx, gy, gz;
    pose.composePoint(b.points[i].x, b.points[i].y, b.points[i].z, gx, gy, gz);
    float cx, cy, cz, dsq;
    map.kdTreeClosestPoint3D(static_cast<float>(gx), static_cast<float>(gy), static_cast<float>(gz),
                             cx, cy, cz, dsq);
    d.push_back(std::sqrt(dsq));
  }
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

UosSequenceOptions uosDefaults(const std::string& folder) {
  UosSequenceOptions o;  // as uos_source's defaults: cm, min_range 0.25 m, detect max range
  o.folder = folder;
  o.filter.minRange = 0.25;
  return o;
}

}  // namespace

TEST(RealUosScans, CountsUnitsGeometryAndRangeImages) {
  const std::string folder = strata::test::sharedDataset("3dtk_uos");
  if (folder.empty()) GTEST_SKIP() << "../shared/datasets/3dtk_uos is absent";
  UosSequence seq(uosDefaults(folder));
  ASSERT_EQ(seq.size(), 2u);
  std::vector<UosScan> scans(2);
  ASSERT_TRUE(seq.next(scans[0]));
  ASSERT_TRUE(seq.next(scans[1]));
  const std::size_t valid[2] = {77946, 78296}, maxRange[2] = {1481, 1313}, near[2] = {1933, 1751};
  for (int k = 0; k < 2; ++k) {
    const UosScan& s = scans[static_cast<std::size_t>(k)];
    SCOPED_TRACE(s.files.data);
    EXPECT_EQ(s.counts.entries, 81360u);
    EXPECT_EQ(s.data.columns, 3u);
    EXPECT_FALSE(s.data.headerDims.has_value());
    EXPECT_EQ(s.counts.valid, valid[k]);
    EXPECT_EQ(s.counts.maxRange, maxRange[k]);
    EXPECT_EQ(s.counts.tooNear, near[k]);
    EXPECT_EQ(s.counts.zero, 0u);
    ASSERT_TRUE(s.counts.noReturnRange.has_value());
    EXPECT_NEAR(*s.counts.noReturnRange, 32.767 * 0.999, 0.01);  // SICK's 32767 mm marker
    // Centimetres: an indoor scene with a median range of 1.4-1.9 m, not 140-190 m.
    EXPECT_GT(s.medianRange, 1.0);
    EXPECT_LT(s.medianRange, 2.5);
    // Bounding box in metres: nothing behind the scanner (it pitches from -48.7 to +67.6 deg
    // over the front half), everything within the 32.7 m range.
    float x0 = 1e9f, x1 = -1e9f, y0 = 1e9f, y1 = -1e9f, z0 = 1e9f, z1 = -1e9f;
    for (std::size_t i = 0; i < s.data.points.size(); ++i) {
      if (s.kinds[i] != ReturnKind::Valid) continue;
      const auto& p = s.data.points[i];
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
      z0 = std::min(z0, p.z), z1 = std::max(z1, p.z);
    }
    EXPECT_GE(x0, -0.01f);
    EXPECT_GT(x1, 9.0f);
    EXPECT_LT(x1, 33.0f);
    EXPECT_GT(y1 - y0, 10.0f);
    EXPECT_LT(y1 - y0, 66.0f);
    EXPECT_GT(z0, -3.0f);
    EXPECT_LT(z1, 10.0f);
    // The floor is about 0.4 m below the scanner and the ceiling about 2.05 m above it.
    const double floorZ = dominantHeight(s.data, s.kinds, 0.5, 3.0, -1.0, 0.0);
    EXPECT_GT(floorZ, -0.50);
    EXPECT_LT(floorZ, -0.30);
    const double ceilingZ = dominantHeight(s.data, s.kinds, 0.5, 6.0, 1.0, 3.0);
    EXPECT_GT(ceilingZ, 1.90);
    EXPECT_LT(ceilingZ, 2.15);
    // Raw-scan structure: 226 horizontal profiles of 360 beams, 0.5 deg apart, pitched in
    // 0.517 deg steps over 116.3 deg; exact (no resampling).
    ASSERT_TRUE(s.organised.profiles.has_value());
    const ProfileStructure& p = *s.organised.profiles;
    ASSERT_TRUE(p.ok) << p.failure;
    EXPECT_EQ(p.profiles, 226u);
    EXPECT_EQ(p.beams, 360u);
    EXPECT_EQ(p.shortestProfile, 360u);
    EXPECT_NEAR(p.beamStepDeg, 0.5, 1e-3);
    EXPECT_NEAR(p.profileStepDeg, 0.517, 2e-3);
    EXPECT_NEAR(p.profileSpanDeg, 116.3, 0.1);
    EXPECT_LT(p.planeResidualMaxDeg, 0.01);
    EXPECT_LT(p.beamResidualMax, 0.01);
    EXPECT_NEAR(std::abs(p.axis.y), 1.0, 1e-4);  // the pitch axis is the lateral axis
    EXPECT_FALSE(p.columnsAreRawScans);
    ASSERT_TRUE(s.organised.image.has_value());
    const RangeImage& im = *s.organised.image;
    EXPECT_EQ(im.rows, 226u);
    EXPECT_EQ(im.cols, 360u);
    EXPECT_GT(im.fillRatio(), 0.95);
    EXPECT_EQ(im.validPixels(), valid[k]);
    // Bottom row looks down (the floor), top row up (the ceiling).
    double low = 0, high = 0;
    for (std::size_t c = 0; c < im.cols; ++c) {
      const std::int32_t a = im.entry[im.index(0, c)], b = im.entry[im.index(im.rows - 1, c)];
      if (a >= 0) low += s.data.points[static_cast<std::size_t>(a)].z;
      if (b >= 0) high += s.data.points[static_cast<std::size_t>(b)].z;
    }
    EXPECT_LT(low, 0);
    EXPECT_GT(high, 0);
    const std::string name = "uos_scan" + std::to_string(k);
    writeTopViewPng(previewDir() + "/" + name + "_top.png", s.data, s.kinds,
                    "3dtk_uos " + std::filesystem::path(s.files.data).filename().string());
    writeRangeImagePng(previewDir() + "/" + name + "_range.png", im,
                       "3dtk_uos " + std::filesystem::path(s.files.data).filename().string());
  }
  // Poses (3DTK cm / degrees -> MRPT m / rad): scan001 1.57 m ahead, yaw +0.85 deg.
  ASSERT_TRUE(scans[0].pose && scans[1].pose);
  EXPECT_NEAR(scans[0].pose->norm(), 0.0, 1e-12);
  const auto& p1 = *scans[1].pose;
  EXPECT_NEAR(p1.x(), 1.56917, 1e-5);
  EXPECT_NEAR(p1.y(), 0.0310605, 1e-6);
  EXPECT_NEAR(p1.z(), -0.0750803, 1e-6);
  EXPECT_NEAR(p1.yaw() / kDeg, 0.8526, 0.01);
  EXPECT_NEAR(p1.pitch() / kDeg, 1.3568, 0.01);
  // The pose really registers scan001 onto scan000: its points land closer than without it.
  const double with =
      medianNearest(scans[0].data, scans[0].kinds, scans[1].data, scans[1].kinds, p1);
  const double without =
      medianNearest(scans[0].data, scans[0].kinds, scans[1].data, scans[1].kinds, {});
  const double inverse =
      medianNearest(scans[0].data, scans[0].kinds, scans[1].data, scans[1].kinds, -p1);
  EXPECT_LT(with, 0.04);
  EXPECT_LT(with, 0.75 * without);
  EXPECT_LT(with, 0.5 * inverse);
  RecordProperty("median_nn_with_pose_m", std::to_string(with));
  RecordProperty("median_nn_without_pose_m", std::to_string(without));
}

TEST(RealUosScans, SourcePluginFrames) {
  const std::string folder = strata::test::sharedDataset("3dtk_uos");
  if (folder.empty()) GTEST_SKIP() << "../shared/datasets/3dtk_uos is absent";
  strata::testing::Harness<UosSourcePlugin> h({{"folder", folder}});
  strata::Frame a, b, c;
  ASSERT_TRUE(h.plugin().next(a));
  ASSERT_TRUE(h.plugin().next(b));
  EXPECT_FALSE(h.plugin().next(c));
  const auto obs = b.find<mrpt::obs::CObservation3DRangeScan>("scan3d");
  ASSERT_TRUE(obs);
  EXPECT_EQ(obs->rangeImage.rows(), 226);
  EXPECT_EQ(obs->rangeImage.cols(), 360);
  EXPECT_EQ(obs->points3D_x.size(), 78296u);
  EXPECT_FLOAT_EQ(obs->rangeUnits, 0.001f);
  ASSERT_TRUE(b.odometryIncrement.has_value());
  EXPECT_NEAR(b.odometryIncrement->mean.x(), 1.56917, 1e-5);
  const auto r = h.plugin().report();
  EXPECT_EQ(r.numbers.at("valid_points"), 77946 + 78296);
  EXPECT_EQ(r.texts.at("unit"), "cm");
}

TEST(RealOctomapScan, ScanDatBz2) {
  const std::string file = strata::test::sharedDataset("octomap/scan.dat.bz2");
  if (file.empty()) GTEST_SKIP() << "../shared/datasets/octomap/scan.dat.bz2 is absent";
  CloudSequenceOptions o;
  o.input = file;
  o.organisation = Organisation::Auto;
  CloudSequence seq(o);
  CloudScan s;
  ASSERT_TRUE(seq.next(s));
  EXPECT_EQ(s.format, CloudFormat::Xyz);  // ".dat" inside bzip2
  EXPECT_FALSE(s.nodePose.has_value());   // plain x y z: no NODE lines
  EXPECT_EQ(s.counts.entries, 88206u);
  EXPECT_EQ(s.counts.valid, 88206u);
  EXPECT_EQ(s.data.columns, 3u);
  float x0 = 1e9f, x1 = -1e9f, y0 = 1e9f, y1 = -1e9f, z0 = 1e9f, z1 = -1e9f;
  for (const auto& p : s.data.points) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    z0 = std::min(z0, p.z), z1 = std::max(z1, p.z);
  }
  // Metres, z up, the front half-space (a 180 deg scanner tilted over the scene).
  EXPECT_NEAR(x0, -0.08, 0.01);
  EXPECT_NEAR(x1, 27.16, 0.01);
  EXPECT_NEAR(y0, -15.10, 0.01);
  EXPECT_NEAR(y1, 16.46, 0.01);
  EXPECT_NEAR(z0, -1.04, 0.01);
  EXPECT_NEAR(z1, 10.11, 0.01);
  // The ground is the dominant height, just below z = 0.
  const double ground = dominantHeight(s.data, s.kinds, 1.0, 15.0, -1.0, 1.0);
  EXPECT_GT(ground, -0.15);
  EXPECT_LT(ground, 0.0);
  // The profiles are not planes through the origin (the scanner is offset from the cloud's
  // frame), so auto falls back to the angular grid.
  ASSERT_TRUE(s.organised.profiles.has_value());
  EXPECT_FALSE(s.organised.profiles->ok);
  EXPECT_NE(s.organised.profiles->failure.find("off their profile's plane"), std::string::npos)
      << s.organised.profiles->failure;
  ASSERT_TRUE(s.organised.image.has_value());
  const RangeImage& im = *s.organised.image;
  EXPECT_EQ(im.method, "grid");
  EXPECT_LE(im.maxAngularErrorDeg, 0.5 * std::hypot(0.5, 0.5) + 1e-6);
  EXPECT_GT(im.fillRatio(), 0.3);
  writeTopViewPng(previewDir() + "/octomap_scan_top.png", s.data, s.kinds, "octomap scan.dat.bz2");
  writeRangeImagePng(previewDir() + "/octomap_scan_range.png", im,
                     "octomap scan.dat.bz2 (angular grid 0.5 x 0.5 deg)");
  CloudScan none;
  EXPECT_FALSE(seq.next(none));
}

// The urban paper's own data: Hannover1 scans taken while driving, the file's origin on the
// ground. Every scan of 000-046 organises into its ~182 raw scans of 1-deg beams (estimated
// model, the scanner's constants measured on five of them); checked in detail: a still one
// (002) and two of the fastest (030, 046: 2.4 m of travel during the scan).
TEST(RealUosScans, Hannover1RawScansFromTheEstimatedModel) {
  const std::string folder = std::string(STRATA_SHARED_DATASETS) + "/hannover1";
  if (!std::filesystem::exists(folder + "/scan000.3d"))
    GTEST_SKIP() << "../shared/datasets/hannover1 is absent";
  UosSequenceOptions o = uosDefaults(folder);
  o.lastScan = 46;
  UosSequence seq(o);
  UosScan s;
  std::size_t organised = 0, read = 0;
  while (seq.next(s)) {
    ++read;
    ASSERT_TRUE(s.organised.profiles.has_value());
    const ProfileStructure& p = *s.organised.profiles;
    organised += p.ok && s.organised.image && s.organised.image->method == "profiles";
    const long n = s.files.number;
    if (n != 2 && n != 30 && n != 46) continue;
    ASSERT_TRUE(p.ok) << "scan " << n << ": " << p.failure;
    EXPECT_EQ(p.model, "estimated");
    EXPECT_TRUE(p.calibrated);
    EXPECT_GE(p.profiles, 180u);
    EXPECT_LE(p.profiles, 186u);
    EXPECT_NEAR(p.beamStepDeg, 1.0, 0.002);
    EXPECT_NEAR(p.centreHeight, 1.10, 0.01);
    EXPECT_TRUE(p.interlaced);
    EXPECT_LT(p.beamResidualRms, 0.05);  // of a beam step; 0.008-0.036 over the 47
    EXPECT_LE(p.outliers, s.data.points.size() / 500);
    EXPECT_TRUE(p.columnsAreRawScans);
    if (n == 2) {
      EXPECT_LT(p.travel, 0.05);
    }
    if (n != 2) {
      EXPECT_GT(p.travel, 2.0);
    }
    ASSERT_TRUE(s.organised.image.has_value());
    EXPECT_GT(s.organised.image->fillRatio(), 0.5);
    writeRangeImagePng(previewDir() + "/hannover1_scan" + std::to_string(n) + "_range.png",
                       *s.organised.image, s.files.data);
  }
  EXPECT_EQ(read, 47u);
  EXPECT_EQ(organised, read);
  ASSERT_TRUE(seq.calibration().has_value());
  EXPECT_NEAR(seq.calibration()->height, 1.10, 0.005);
  EXPECT_NEAR(seq.calibration()->offset, 0.042, 0.005);
  EXPECT_NEAR(seq.calibration()->beamStepDeg, 1.0, 0.001);
}
