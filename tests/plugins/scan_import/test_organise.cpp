// Range-image organisation: profile detection on synthetic yawing (the urban paper's) and
// pitching (3DTK's sample scans) 2D-laser scanners in an analytic room, the angular-grid
// fallback and the MRPT observations built from them.
#include "scan_import/angular_grid.h"
#include "scan_import/observations.h"
#include "scan_import/organise.h"
#include "scan_import/profile_detection.h"
#include "scan_import/return_filter.h"

#include <strata/errors.h>

#include <mrpt/io/CMemoryStream.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/serialization/CArchive.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

using namespace strata::scan_import;

namespace {

constexpr double kDeg = M_PI / 180.0;

// Range from the origin to a closed box room: floor z = -0.5, ceiling z = 2.5, walls at
// x = -3 / 6 and y = -4 / 4.
double roomRange(double ux, double uy, double uz) {
  double t = 1e9;
  auto hit = [&](double u, double lo, double hi) {
    if (u > 1e-12) t = std::min(t, hi / u);
    if (u < -1e-12) t = std::min(t, lo / u);
  };
  hit(ux, -3.0, 6.0);
  hit(uy, -4.0, 4.0);
  hit(uz, -0.5, 2.5);
  return t;
}

void addBeam(ScanData& s, double ux, double uy, double uz) {
  const double r = roomRange(ux, uy, uz);
  s.points.emplace_back(static_cast<float>(r * ux), static_cast<float>(r * uy),
                        static_cast<float>(r * uz));
}

// The urban paper's sensor: a vertical 2D scanner turned about z: 360 raw scans 1 deg apart,
// each 181 beams from -45 to +45 deg elevation (0.5 deg), written bottom up.
ScanData yawingScan() {
  ScanData s;
  s.file = "yawing";
  for (int k = 0; k < 360; ++k)
    for (int j = 0; j <= 180; ++j) {
      const double psi = k * kDeg, eps = (-45.0 + 0.5 * j) * kDeg;
      addBeam(s, std::cos(eps) * std::cos(psi), std::cos(eps) * std::sin(psi), std::sin(eps));
    }
  s.width = s.points.size();
  return s;
}

// 3DTK's sample scanner: a horizontal 2D scanner (180 deg, 0.5 deg, right to left) pitched from
// -40 to +60 deg in 0.5 deg steps about the lateral axis.
ScanData pitchingScan() {
  ScanData s;
  s.file = "pitching";
  for (int k = 0; k <= 200; ++k)
    for (int j = 0; j < 360; ++j) {
      const double phi = (-40.0 + 0.5 * k) * kDeg, th = 0.5 * j * kDeg;
      addBeam(s, std::sin(th) * std::cos(phi), -std::cos(th), std::sin(th) * std::sin(phi));
    }
  s.width = s.points.size();
  return s;
}

std::vector<ReturnKind> classify(const ScanData& s) {
  ReturnCounts c;
  ReturnFilterOptions o;
  o.detectNoReturn = false;
  return classifyReturns(s, o, c);
}

double elevationOf(const mrpt::math::TPoint3Df& p) { return std::atan2(p.z, std::hypot(p.x, p.y)); }
double azimuthOf(const mrpt::math::TPoint3Df& p) { return std::atan2(p.y, p.x); }

}  // namespace

TEST(ScanProfileDetection, YawingScannerColumnsAreRawScans) {
  const ScanData s = yawingScan();
  const auto kinds = classify(s);
  RangeImage im;
  const auto st = detectProfiles(s, kinds, {}, im);
  ASSERT_TRUE(st.ok) << st.failure;
  EXPECT_EQ(st.profiles, 360u);
  EXPECT_EQ(st.beams, 181u);
  EXPECT_NEAR(st.beamStepDeg, 0.5, 1e-6);
  EXPECT_NEAR(st.profileStepDeg, 1.0, 1e-6);
  EXPECT_NEAR(std::abs(st.axis.z), 1.0, 1e-9);
  EXPECT_TRUE(st.columnsAreRawScans);
  ASSERT_EQ(im.rows, 181u);
  ASSERT_EQ(im.cols, 360u);
  EXPECT_DOUBLE_EQ(im.fillRatio(), 1.0);
  // Column c is raw scan k = 359 - c (azimuth decreases left to right); row j is beam j.
  for (std::size_t c = 0; c < 360; c += 37)
    for (std::size_t r = 0; r < 181; r += 19)
      EXPECT_EQ(im.entry[im.index(r, c)], static_cast<std::int32_t>((359 - c) * 181 + r));
  // Bottom up and left to right.
  const auto& p0 = s.points[static_cast<std::size_t>(im.entry[im.index(0, 100)])];
  const auto& p1 = s.points[static_cast<std::size_t>(im.entry[im.index(180, 100)])];
  EXPECT_LT(elevationOf(p0), elevationOf(p1));
  const auto& a0 = s.points[static_cast<std::size_t>(im.entry[im.index(90, 100)])];
  const auto& a1 = s.points[static_cast<std::size_t>(im.entry[im.index(90, 101)])];
  EXPECT_GT(azimuthOf(a0), azimuthOf(a1));
}

TEST(ScanProfileDetection, PitchingScannerRowsAreRawScans) {
  const ScanData s = pitchingScan();
  const auto kinds = classify(s);
  RangeImage im;
  const auto st = detectProfiles(s, kinds, {}, im);
  ASSERT_TRUE(st.ok) << st.failure;
  EXPECT_EQ(st.profiles, 201u);
  EXPECT_EQ(st.beams, 360u);
  EXPECT_NEAR(st.beamStepDeg, 0.5, 1e-6);
  EXPECT_NEAR(st.profileStepDeg, 0.5, 1e-6);
  EXPECT_NEAR(st.beamSpanDeg, 179.5, 1e-6);
  EXPECT_NEAR(st.profileSpanDeg, 100.0, 1e-4);  // float coordinates
  EXPECT_NEAR(std::abs(st.axis.y), 1.0, 1e-9);
  EXPECT_FALSE(st.columnsAreRawScans);
  ASSERT_EQ(im.rows, 201u);
  ASSERT_EQ(im.cols, 360u);
  // Row k is raw scan k (pitch grows upwards); column c is beam 359 - c (beams sweep right to
  // left, the image runs left to right).
  for (std::size_t r = 0; r < 201; r += 23)
    for (std::size_t c = 0; c < 360; c += 41)
      EXPECT_EQ(im.entry[im.index(r, c)], static_cast<std::int32_t>(r * 360 + (359 - c)));
}

TEST(ScanProfileDetection, MissingAndNoReturnEntriesKeepTheirBeams) {
  ScanData s = pitchingScan();
  // No-return zeros and a NaN inside raw scan 10; raw scan 20 loses every 7th beam entirely.
  s.points[10 * 360 + 100] = {0, 0, 0};
  s.points[10 * 360 + 101] = {0, 0, 0};
  s.points[10 * 360 + 150] = {std::nanf(""), 0, 0};
  ScanData cut = s;
  cut.points.clear();
  std::vector<std::size_t> original;
  std::size_t removed = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    if (i / 360 == 20 && (i % 360) % 7 == 3) {
      ++removed;
      continue;
    }
    cut.points.push_back(s.points[i]);
    original.push_back(i);
  }
  cut.width = cut.points.size();
  const auto kinds = classify(cut);
  RangeImage im;
  const auto st = detectProfiles(cut, kinds, {}, im);
  ASSERT_TRUE(st.ok) << st.failure;
  EXPECT_EQ(st.beams, 360u);
  EXPECT_EQ(removed, 51u);
  EXPECT_EQ(st.shortestProfile, 360u - removed);
  // Zeros are no-return pixels at their beam; the NaN is rejected.
  EXPECT_EQ(im.kind[im.index(10, 359 - 100)], PixelKind::NoReturn);
  EXPECT_EQ(im.kind[im.index(10, 359 - 101)], PixelKind::NoReturn);
  EXPECT_EQ(im.kind[im.index(10, 359 - 150)], PixelKind::Rejected);
  // Removed beams leave empty pixels; the others are exactly where they belong.
  EXPECT_EQ(im.kind[im.index(20, 359 - 10)], PixelKind::Empty);
  for (std::size_t c = 0; c < 360; ++c) {
    const std::int32_t e = im.entry[im.index(20, c)];
    if (e < 0) continue;
    EXPECT_EQ(original[static_cast<std::size_t>(e)], 20 * 360 + (359 - c));
  }
}

TEST(ScanProfileDetection, UnorderedCloudFallsBackToTheGrid) {
  ScanData s = yawingScan();
  std::mt19937 rng(3);
  std::shuffle(s.points.begin(), s.points.end(), rng);
  const auto kinds = classify(s);
  RangeImage im;
  EXPECT_FALSE(detectProfiles(s, kinds, {}, im).ok);
  const auto res = organiseScan(s, kinds, Organisation::Auto, {}, {});
  ASSERT_TRUE(res.image.has_value());
  EXPECT_EQ(res.image->method, "grid");
  ASSERT_TRUE(res.profiles.has_value());
  EXPECT_FALSE(res.profiles->failure.empty());
  EXPECT_THROW(organiseScan(s, kinds, Organisation::Profiles, {}, {}), strata::DataError);
}

// Profiles whose beams span a whole turn at a tiny step make a grid far larger than the scan
// (here 8000 profiles x 30003 beams, 2.4e8 pixels, about 3 GB of arrays, for 52,000 points).
// A structure like that is no organisation of the scan: refused, so auto takes the angular
// grid, in memory bounded by the point count.
TEST(ScanProfileDetection, AGridFarLargerThanTheScanIsRefused) {
  ScanData scan;
  const double step = 1e-4;  // rad between beams
  for (int k = 0; k < 4000; ++k) {
    const double yaw = 0.05 * kDeg * k;
    for (const int j0 : {0, 30000})  // ten beams up from the horizon, three near 3 rad
      for (int j = j0; j < j0 + (j0 ? 3 : 10); ++j) {
        const double el = step * j;
        scan.points.emplace_back(static_cast<float>(std::cos(el) * std::cos(yaw)),
                                 static_cast<float>(std::cos(el) * std::sin(yaw)),
                                 static_cast<float>(std::sin(el)));
      }
  }
  const std::vector<ReturnKind> kinds(scan.points.size(), ReturnKind::Valid);
  RangeImage image;
  const ProfileStructure s = detectProfiles(scan, kinds, ProfileOptions{}, image);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.failure.find("pixel image for 52000 points"), std::string::npos) << s.failure;
  const OrganiseResult o =
      organiseScan(scan, kinds, Organisation::Auto, ProfileOptions{}, GridOptions{});
  ASSERT_TRUE(o.image);
  EXPECT_EQ(o.image->method, "grid");
}

TEST(ScanAngularGrid, ErrorBoundAndNearestWins) {
  ScanData s;
  s.file = "random";
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> az(-M_PI, M_PI), el(-0.6, 0.9);
  for (int k = 0; k < 20000; ++k) {
    const double a = az(rng), e = el(rng);
    addBeam(s, std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
  }
  // Two returns in one direction: the nearer one must hold the pixel.
  s.points.emplace_back(2.0f, 0.0f, 0.0f);
  s.points.emplace_back(1.0f, 0.0f, 0.0f);
  s.width = s.points.size();
  const auto kinds = classify(s);
  RangeImage im;
  GridOptions go;
  go.azimuthStepDeg = 1.0;
  go.elevationStepDeg = 0.5;
  ASSERT_TRUE(binIntoGrid(s, kinds, go, im));
  EXPECT_EQ(im.cols, 360u);  // the whole circle
  const double halfDiagonal = 0.5 * std::hypot(1.0, 0.5);
  EXPECT_LE(im.maxAngularErrorDeg, halfDiagonal + 1e-6);
  EXPECT_GT(im.rmsAngularErrorDeg, 0.1);
  EXPECT_GT(im.collisions, 0u);
  const std::int64_t px = im.pixelOfEntry[s.points.size() - 1];
  ASSERT_GE(px, 0);
  EXPECT_EQ(im.pixelOfEntry[s.points.size() - 2], px);
  EXPECT_FLOAT_EQ(im.range[static_cast<std::size_t>(px)], 1.0f);
  // Rows bottom up: the lowest row holds the lowest elevations.
  for (std::size_t i = 0; i < s.points.size() - 2; i += 97) {
    const auto r = static_cast<std::size_t>(im.pixelOfEntry[i]) / im.cols;
    const double e = elevationOf(s.points[i]) / kDeg;
    EXPECT_NEAR(e, -0.6 / kDeg + (static_cast<double>(r) + 0.5) * 0.5, 0.5 + 1e-6);
  }
}

TEST(ScanObservations, RangeScanMatchesPointsAndLayout) {
  ScanData s = yawingScan();
  s.points[1234] = {0, 0, 0};  // one no-return
  const auto kinds = classify(s);
  const auto res = organiseScan(s, kinds, Organisation::Auto, {}, {});
  ASSERT_TRUE(res.image.has_value());
  ObservationOptions oo;
  oo.label = "LIDAR";
  oo.sensorPose = mrpt::poses::CPose3D(0, 0, 1.2, 0, 0, 0);
  oo.timestamp = mrpt::Clock::fromDouble(10.0);
  RangeScanFigures fig;
  const auto obs = makeRangeScan(s, kinds, *res.image, oo, &fig);
  EXPECT_EQ(obs->sensorLabel, "LIDAR");
  EXPECT_TRUE(obs->hasRangeImage);
  EXPECT_FALSE(obs->range_is_depth);
  EXPECT_EQ(obs->rangeImage.rows(), 181);
  EXPECT_EQ(obs->rangeImage.cols(), 360);
  EXPECT_DOUBLE_EQ(fig.rangeUnits, 0.001);
  EXPECT_EQ(obs->sensorPose.z(), 1.2);
  ASSERT_TRUE(obs->hasPoints3D);
  ASSERT_EQ(obs->points3D_x.size(), s.points.size() - 1);
  for (std::size_t i = 0; i < obs->points3D_x.size(); i += 101) {
    const int c = obs->points3D_idxs_x[i], r = obs->points3D_idxs_y[i];
    const double range = std::sqrt(obs->points3D_x[i] * obs->points3D_x[i] +
                                   obs->points3D_y[i] * obs->points3D_y[i] +
                                   obs->points3D_z[i] * obs->points3D_z[i]);
    EXPECT_NEAR(obs->rangeImage(r, c) * obs->rangeUnits, range, 0.0006);
  }
  // The no-return pixel is 0: entry 1234 = raw scan 6, beam 148 -> row 148, column 353.
  EXPECT_EQ(obs->rangeImage(148, 353), 0);
  const auto cloud = makePointCloud(s, kinds, oo);
  EXPECT_EQ(cloud->pointcloud->size(), s.points.size() - 1);
  EXPECT_EQ(cloud->sensorPose.z(), 1.2);
}

// The intensity image scales the file's intensities to 0..255. Intensities of +-3e38 (a PCD or
// PLY field's extremes) overflowed hi - lo in float, leaving every pixel 0, and a NaN
// intensity was converted to uint8 (undefined behaviour; a finding of fuzz_pcd and fuzz_ply).
TEST(ScanObservations, IntensityImageTakesExtremeAndNanIntensities) {
  ScanData s;
  s.width = 4;
  s.height = 1;
  for (int c = 0; c < 4; ++c) s.points.emplace_back(2.0f, 0.5f * static_cast<float>(c), 0.0f);
  s.intensity = {-3e38f, 0.0f, 3e38f, std::numeric_limits<float>::quiet_NaN()};
  s.height = 2;  // organised 2 x 2, as a PCD with HEIGHT 2
  s.width = 2;
  const std::vector<ReturnKind> kinds(4, ReturnKind::Valid);
  const RangeImage image = imageFromFileOrganisation(s, kinds);
  const auto obs = makeRangeScan(s, kinds, image, ObservationOptions{});
  ASSERT_TRUE(obs->hasIntensityImage);
  std::vector<int> grey;
  for (unsigned r = 0; r < 2; ++r)
    for (unsigned c = 0; c < 2; ++c) grey.push_back(*obs->intensityImage(c, r));
  std::sort(grey.begin(), grey.end());
  EXPECT_EQ(grey, (std::vector<int>{0, 0, 128, 255}));  // NaN and -3e38 black, 0 mid-grey
}

TEST(ScanObservations, RangeResolutionGrowsWithRange) {
  EXPECT_DOUBLE_EQ(chooseRangeResolution(30.0, 0), 0.001);
  EXPECT_DOUBLE_EQ(chooseRangeResolution(80.0, 0), 0.002);
  EXPECT_DOUBLE_EQ(chooseRangeResolution(300.0, 0), 0.005);
  EXPECT_DOUBLE_EQ(chooseRangeResolution(300.0, 0.01), 0.01);
}

TEST(ScanObservations, GridImageCarriesItsSphericalLayout) {
  ScanData s = yawingScan();
  std::mt19937 rng(5);
  std::shuffle(s.points.begin(), s.points.end(), rng);
  const auto kinds = classify(s);
  GridOptions go;
  go.azimuthStepDeg = 1.0;
  go.elevationStepDeg = 0.5;
  const auto res = organiseScan(s, kinds, Organisation::Grid, {}, go);
  ASSERT_TRUE(res.image && res.image->spherical);
  const auto obs = makeRangeScan(s, kinds, *res.image, {});
  const auto& cam = obs->cameraParams;
  EXPECT_EQ(cam.cameraName, kSphericalLayoutCameraName);
  EXPECT_EQ(cam.ncols, res.image->cols);
  const double halfDiagonal = 0.5 * std::hypot(1.0, 0.5) * kDeg;
  for (std::size_t i = 0; i < obs->points3D_x.size(); i += 53) {
    const double az = -cam.cx() / cam.fx() + obs->points3D_idxs_x[i] / cam.fx();
    const double el = -cam.cy() / cam.fy() + obs->points3D_idxs_y[i] / cam.fy();
    const double x = obs->points3D_x[i], y = obs->points3D_y[i], z = obs->points3D_z[i];
    const double n = std::sqrt(x * x + y * y + z * z);
    const double dot =
        (x * std::cos(el) * std::cos(az) + y * std::cos(el) * std::sin(az) + z * std::sin(el)) / n;
    EXPECT_LE(std::acos(std::min(1.0, dot)), halfDiagonal + 1e-6);
  }
}

TEST(ScanObservations, SurviveMrptSerialisation) {
  // What a rawlog stores: both observation classes written and read back by MRPT's archive.
  ScanData s = pitchingScan();
  const auto kinds = classify(s);
  const auto res = organiseScan(s, kinds, Organisation::Auto, {}, {});
  ASSERT_TRUE(res.image.has_value());
  ObservationOptions oo;
  oo.label = "LIDAR3D";
  oo.timestamp = mrpt::Clock::fromDouble(1234.5);
  const auto scan = makeRangeScan(s, kinds, *res.image, oo);
  const auto cloud = makePointCloud(s, kinds, oo);
  mrpt::io::CMemoryStream buf;
  auto out = mrpt::serialization::archiveFrom(buf);
  out << *scan << *cloud;
  buf.Seek(0);
  auto in = mrpt::serialization::archiveFrom(buf);
  mrpt::obs::CObservation3DRangeScan scan2;
  mrpt::obs::CObservationPointCloud cloud2;
  in >> scan2 >> cloud2;
  EXPECT_EQ(scan2.sensorLabel, "LIDAR3D");
  EXPECT_DOUBLE_EQ(mrpt::Clock::toDouble(scan2.timestamp), 1234.5);
  ASSERT_TRUE(scan2.hasRangeImage);
  ASSERT_EQ(scan2.rangeImage.rows(), scan->rangeImage.rows());
  ASSERT_EQ(scan2.rangeImage.cols(), scan->rangeImage.cols());
  EXPECT_EQ(scan2.rangeImage.asEigen(), scan->rangeImage.asEigen());
  EXPECT_FLOAT_EQ(scan2.rangeUnits, scan->rangeUnits);
  EXPECT_FALSE(scan2.range_is_depth);
  ASSERT_EQ(scan2.points3D_x.size(), scan->points3D_x.size());
  EXPECT_EQ(scan2.points3D_idxs_x, scan->points3D_idxs_x);
  EXPECT_EQ(scan2.points3D_idxs_y, scan->points3D_idxs_y);
  EXPECT_EQ(scan2.points3D_z, scan->points3D_z);
  ASSERT_TRUE(cloud2.pointcloud);
  EXPECT_EQ(cloud2.pointcloud->size(), cloud->pointcloud->size());
}
