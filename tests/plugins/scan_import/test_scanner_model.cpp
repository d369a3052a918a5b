// The estimated profile model (scanner_model.h) on synthetic scans of the Hannover campus
// scanner: a vertical 2D fan turned about a vertical axis, its centre 1.1 m above the file's
// origin and 4 cm off the axis, the axis 0.2 m behind the origin, interlaced beams, no-returns
// left out of the file, and a robot that drives (and turns) during the scan, the points
// motion-compensated into the frame of the robot halfway through it.
#include "scan_import/profile_detection.h"
#include "scan_import/return_filter.h"
#include "scan_import/scanner_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace strata::scan_import;

namespace {

constexpr double kDeg = M_PI / 180.0;

struct Truth {
  std::vector<std::size_t> profile, beam;  // per entry of the scan
};

struct ScannerSetup {
  double height = 1.1, offset = 0.04, axisBehind = 0.2;
  double speed = 0;  // m per scan: the robot drives along x
  double turn = 0;   // rad per scan
  bool interlaced = true;
  double noise = 0;  // m, range noise
};

// Range from point o along unit direction u to the scene: a courtyard (the ground z = 0, walls
// x = 14, x = -11, y = -9 and y = 12), a box 2 x 2 m at (5, 6) 1.5 m high, a pole at (-4, -3)
// 0.15 m wide; 0 when none within 30 m (no return: not written).
double sceneRange(const double o[3], const double u[3]) {
  double t = 30;
  auto plane = [&](int axis, double value) {
    if (std::abs(u[axis]) < 1e-12) return;
    const double s = (value - o[axis]) / u[axis];
    if (s > 1e-6 && s < t) t = s;
  };
  plane(2, 0.0);
  plane(0, 14.0);
  plane(0, -11.0);
  plane(1, -9.0);
  plane(1, 12.0);
  auto box = [&](double x0, double x1, double y0, double y1, double z1) {
    double lo = 0, hi = 1e9;
    const double b0[3] = {x0, y0, 0}, b1[3] = {x1, y1, z1};
    for (int a = 0; a < 3; ++a) {
      if (std::abs(u[a]) < 1e-12) {
        if (o[a] < b0[a] || o[a] > b1[a]) return;
        continue;
      }
      double s0 = (b0[a] - o[a]) / u[a], s1 = (b1[a] - o[a]) / u[a];
      if (s0 > s1) std::swap(s0, s1);
      lo = std::max(lo, s0);
      hi = std::min(hi, s1);
    }
    if (lo < hi && lo > 1e-6 && lo < t) t = lo;
  };
  box(4, 6, 5, 7, 1.5);
  box(-4.075, -3.925, -3.075, -2.925, 3.0);
  return t < 30 ? t : 0;
}

// 180 raw scans 2 deg apart over one turn, each 91 beams 1 deg apart from -60 to +30 deg seen
// from the centre (interlaced: odd raw scans half a degree higher), written bottom up.
ScanData hannoverLikeScan(const ScannerSetup& setup, Truth& truth) {
  ScanData s;
  s.file = "hannover_like";
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, setup.noise);
  const std::size_t profiles = 180;
  for (std::size_t k = 0; k < profiles; ++k) {
    const double tau = (static_cast<double>(k) + 0.5) / profiles - 0.5;  // -0.5 .. 0.5 of the scan
    // The robot halfway through the scan is the frame; at tau it stood at (speed tau, 0),
    // turned by turn tau.
    const double heading = setup.turn * tau;
    const double rx = setup.speed * tau, ry = 0.02 * setup.speed * tau * tau;
    const double psi = -M_PI + 2.0 * kDeg * static_cast<double>(k) + heading;  // fan azimuth
    const double ax = rx - setup.axisBehind * std::cos(heading),
                 ay = ry - setup.axisBehind * std::sin(heading);
    const double c[3] = {ax + setup.offset * std::cos(psi), ay + setup.offset * std::sin(psi),
                         setup.height};
    for (std::size_t j = 0; j < 91; ++j) {
      const double beta =
          (-60.0 + static_cast<double>(j) + (setup.interlaced && k % 2 ? 0.5 : 0.0)) * kDeg;
      const double u[3] = {std::cos(beta) * std::cos(psi), std::cos(beta) * std::sin(psi),
                           std::sin(beta)};
      double r = sceneRange(c, u);
      if (!(r > 0)) continue;
      if (setup.noise > 0) r += noise(rng);
      s.points.emplace_back(static_cast<float>(c[0] + r * u[0]),
                            static_cast<float>(c[1] + r * u[1]),
                            static_cast<float>(c[2] + r * u[2]));
      truth.profile.push_back(k);
      truth.beam.push_back(j);
    }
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

// Every entry sits at its true raw scan and beam: pixels of one true profile share a column, and
// row = beam + a constant of the profile's phase class (even or odd raw scans). Which of an
// interlaced scanner's two phases is the lower one the data cannot tell, so the odd raw scans'
// rows may sit one above the even ones' (the image then has one row more).
void expectTrueAddresses(const RangeImage& im, const Truth& truth) {
  std::vector<long> columnOf(180, -1);
  long rowOffset[2] = {-1000, -1000};
  for (std::size_t e = 0; e < truth.profile.size(); ++e) {
    const std::int64_t px = im.pixelOfEntry[e];
    ASSERT_GE(px, 0) << "entry " << e << " has no pixel";
    const long col = static_cast<long>(static_cast<std::size_t>(px) % im.cols);
    const long row = static_cast<long>(static_cast<std::size_t>(px) / im.cols);
    long& c = columnOf[truth.profile[e]];
    if (c < 0) c = col;
    EXPECT_EQ(c, col) << "entry " << e << " of raw scan " << truth.profile[e];
    long& offset = rowOffset[truth.profile[e] % 2];
    if (offset == -1000) offset = row - static_cast<long>(truth.beam[e]);
    EXPECT_EQ(offset, row - static_cast<long>(truth.beam[e])) << "entry " << e;
  }
  EXPECT_LE(std::abs(rowOffset[0] - rowOffset[1]), 1);
}

}  // namespace

TEST(ScannerModel, StillScannerOffTheOrigin) {
  Truth truth;
  const ScanData s = hannoverLikeScan({}, truth);
  const auto kinds = classify(s);
  RangeImage im;
  const auto st = detectProfiles(s, kinds, {}, im);
  ASSERT_TRUE(st.ok) << st.failure;
  EXPECT_EQ(st.model, "estimated");  // the origin model fails: the centre is 1.1 m up
  EXPECT_EQ(st.profiles, 180u);
  EXPECT_GE(st.beams, 91u);
  EXPECT_LE(st.beams, 92u);
  EXPECT_NEAR(st.beamStepDeg, 1.0, 1e-3);
  EXPECT_NEAR(st.profileStepDeg, 2.0, 0.01);
  EXPECT_NEAR(st.centreHeight, 1.1, 0.002);
  EXPECT_NEAR(st.centreOffset, 0.04, 0.002);
  EXPECT_NEAR(st.axisPoint.x, -0.2, 0.002);
  EXPECT_NEAR(st.travel, 0.0, 0.01);
  EXPECT_TRUE(st.interlaced);
  EXPECT_TRUE(st.columnsAreRawScans);
  EXPECT_EQ(st.outliers, 0u);
  EXPECT_LT(st.beamResidualRms, 0.01);
  expectTrueAddresses(im, truth);
  // Ranges are measured from the centre: a ground point straight ahead at 30 deg down.
  for (std::size_t e = 0; e < truth.profile.size(); ++e)
    if (truth.beam[e] == 30 && truth.profile[e] == 90) {
      const float r = im.range[static_cast<std::size_t>(im.pixelOfEntry[e])];
      EXPECT_NEAR(r, 1.1 / std::sin(30 * kDeg), 1e-3);
    }
}

TEST(ScannerModel, ScanTakenWhileDrivingAndTurning) {
  ScannerSetup setup;
  setup.speed = 2.4;       // the Hannover robot's 2.4 m per 4.8 s scan
  setup.turn = 20 * kDeg;  // and a turn
  setup.noise = 0.005;
  Truth truth;
  const ScanData s = hannoverLikeScan(setup, truth);
  const auto kinds = classify(s);
  RangeImage im;
  const auto st = detectProfiles(s, kinds, {}, im);
  ASSERT_TRUE(st.ok) << st.failure;
  EXPECT_EQ(st.model, "estimated");
  EXPECT_GE(st.motionDegree, 1);
  EXPECT_EQ(st.profiles, 180u);
  EXPECT_GE(st.beams, 91u);
  EXPECT_LE(st.beams, 92u);
  EXPECT_NEAR(st.beamStepDeg, 1.0, 0.01);
  EXPECT_NEAR(st.centreHeight, 1.1, 0.02);
  EXPECT_NEAR(st.travel, 2.4, 0.15);
  EXPECT_TRUE(st.interlaced);
  EXPECT_LE(st.outliers, truth.profile.size() / 200);
  if (st.outliers == 0) expectTrueAddresses(im, truth);
}

TEST(ScannerModel, CalibrationFromSeveralScansThenFixed) {
  Truth t1, t2;
  ScannerSetup driving;
  driving.speed = 2.4;
  const ScanData still = hannoverLikeScan({}, t1), moving = hannoverLikeScan(driving, t2);
  const auto k1 = classify(still), k2 = classify(moving);
  const auto c = calibrateScanner({{&still, &k1}, {&moving, &k2}}, {});
  ASSERT_TRUE(c.has_value());
  EXPECT_GE(c->scans, 1u);
  EXPECT_NEAR(c->height, 1.1, 0.005);
  EXPECT_NEAR(c->offset, 0.04, 0.005);
  EXPECT_NEAR(c->beamStepDeg, 1.0, 0.002);
  ProfileOptions o;
  o.calibration = c;
  RangeImage im;
  const auto st = detectProfiles(moving, k2, o, im);
  ASSERT_TRUE(st.ok) << st.failure;
  EXPECT_TRUE(st.calibrated);
  EXPECT_EQ(st.profiles, 180u);
}

TEST(ScannerModel, ShuffledPointsAreNoProfiles) {
  Truth truth;
  ScanData s = hannoverLikeScan({}, truth);
  std::mt19937 rng(7);
  std::shuffle(s.points.begin(), s.points.end(), rng);
  const auto kinds = classify(s);
  RangeImage im;
  ProfileOptions o;
  o.model = ProfileModel::Estimated;
  const auto st = detectProfiles(s, kinds, o, im);
  EXPECT_FALSE(st.ok);
  EXPECT_FALSE(st.failure.empty());
}
