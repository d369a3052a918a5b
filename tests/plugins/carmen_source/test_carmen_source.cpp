// Unit tests of the CARMEN reader on logs written by the tests.
#include "carmen_source/carmen_frames.h"
#include "carmen_source/carmen_source_plugin.h"
#include "carmen_test_util.h"

#include <strata/errors.h>
#include <strata/testing.h>

#include <gtest/gtest.h>
#include <mrpt/core/bits_math.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationOdometry.h>

#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;
using namespace strata;
using namespace strata::carmen_source;

namespace {

class CarmenSourceTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = strata::testing::makeTempFolder("carmen_source_test"); }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return dir_ + "/" + name; }
  std::string dir_;
};

/// Direction of ray i in the robot frame (radians, wrapped to [-pi, pi)).
double rayAngle(const mrpt::obs::CObservation2DRangeScan& s, std::size_t i) {
  return mrpt::math::wrapToPi(s.sensorPose.yaw() + s.getScanAngle(i));
}

std::vector<Frame> readAll(CarmenFrameReader& r) {
  std::vector<Frame> out;
  Frame f;
  while (r.next(f)) out.push_back(f);
  return out;
}

}  // namespace

TEST(CarmenBeamGeometry, FollowsCarmensConvention) {
  // 180 and 360 readings: the last reading of 181/361 was dropped; 181/361: both ends kept.
  struct Case {
    std::size_t beams;
    double incrementDeg, lastDeg;
  } cases[] = {{180, 1.0, 89.0}, {181, 1.0, 90.0}, {360, 0.5, 89.5}, {361, 0.5, 90.0}};
  for (const auto& c : cases) {
    LaserData l;
    l.ranges.assign(c.beams, 1.0f);
    const BeamGeometry g = beamGeometry(l, M_PI);
    EXPECT_NEAR(mrpt::RAD2DEG(g.firstAngle), -90.0, 1e-9) << c.beams;
    EXPECT_NEAR(mrpt::RAD2DEG(g.increment), c.incrementDeg, 1e-9) << c.beams;
    EXPECT_NEAR(mrpt::RAD2DEG(g.firstAngle + g.increment * (c.beams - 1)), c.lastDeg, 1e-9);
  }
  LaserData robot;
  robot.robotLaserFormat = true;
  robot.startAngle = -1.2;
  robot.angularResolution = 0.01;
  robot.ranges.assign(10, 1.0f);
  EXPECT_DOUBLE_EQ(beamGeometry(robot, M_PI).firstAngle, -1.2);
  EXPECT_DOUBLE_EQ(beamGeometry(robot, M_PI).increment, 0.01);
}

TEST_F(CarmenSourceTest, ReadsEveryRecordType) {
  test::writeText(file("small.clf"), test::smallLog());
  CarmenReader reader(file("small.clf"));
  std::vector<CarmenRecord> records;
  CarmenRecord r;
  while (reader.next(r)) records.push_back(r);
  ASSERT_EQ(records.size(), 7u);  // 2 PARAM, FLASER, ODOM, RLASER, TRUEPOS, ROBOTLASER1
  EXPECT_EQ(records[0].type, RecordType::Param);
  EXPECT_EQ(records[0].paramValue, "0.1");
  EXPECT_EQ(records[1].paramName, "robot_rearlaser_offset");
  EXPECT_DOUBLE_EQ(records[1].timestamp, 10.0);
  EXPECT_EQ(records[2].type, RecordType::FrontLaser);
  EXPECT_EQ(records[2].name, "FLASER");
  EXPECT_EQ(records[2].line, 6u);
  EXPECT_EQ(records[2].timestamp, 10.000001);  // exactly the double of the text
  EXPECT_EQ(records[2].host, "testhost");
  EXPECT_DOUBLE_EQ(records[2].loggerTimestamp, 0.1);
  ASSERT_EQ(records[2].laser.ranges.size(), 4u);
  EXPECT_FLOAT_EQ(records[2].laser.ranges[3], 90.0f);
  EXPECT_DOUBLE_EQ(records[2].laser.robotPose.x, 0.5);
  EXPECT_EQ(records[3].type, RecordType::Odom);
  EXPECT_DOUBLE_EQ(records[3].tv, 0.3);
  EXPECT_EQ(records[4].type, RecordType::RearLaser);
  EXPECT_EQ(records[5].type, RecordType::TruePos);
  EXPECT_DOUBLE_EQ(records[5].truePose.y, 6.0);
  EXPECT_EQ(records[6].type, RecordType::FrontLaser);
  EXPECT_TRUE(records[6].laser.robotLaserFormat);
  EXPECT_DOUBLE_EQ(records[6].laser.maximumRange, 30.0);
  EXPECT_DOUBLE_EQ(records[6].laser.rv, 0.3);
  EXPECT_DOUBLE_EQ(records[6].timestamp, 10.4);
  EXPECT_EQ(reader.skipped().at("SYNC"), 1u);
  EXPECT_EQ(reader.skipped().at("NMEA-GGA"), 1u);
  EXPECT_EQ(reader.params().at("robot_frontlaser_offset"), "0.1");
}

TEST_F(CarmenSourceTest, FramesCarryScansOdometryAndGroundTruth) {
  test::writeText(file("small.clf"), test::smallLog());
  CarmenFrameReader reader(file("small.clf"), CarmenFrameOptions{});
  const auto frames = readAll(reader);
  ASSERT_EQ(frames.size(), 3u);

  // Front laser, 4 beams over 180 deg: -90, -45, 0, 45 in the robot frame; mounted at x = 0.1.
  auto front = frames[0].find<mrpt::obs::CObservation2DRangeScan>("LASER");
  ASSERT_TRUE(front);
  ASSERT_EQ(front->getScanSize(), 4u);
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_NEAR(mrpt::RAD2DEG(rayAngle(*front, i)), -90.0 + 45.0 * i, 1e-4) << i;
  EXPECT_NEAR(front->sensorPose.x(), 0.1, 1e-12);
  EXPECT_TRUE(front->getScanRangeValidity(2));
  EXPECT_FALSE(front->getScanRangeValidity(3));  // 90 m >= max_range 80 m
  EXPECT_EQ(front->timestamp, mrpt::Clock::fromDouble(10.000001));
  EXPECT_EQ(frames[0].timestamp, mrpt::Clock::fromDouble(10.000001));
  ASSERT_TRUE(frames[0].odometryAbsolute);
  EXPECT_NEAR(frames[0].odometryAbsolute->x(), 0.5, 1e-12);
  EXPECT_FALSE(frames[0].odometryIncrement);
  EXPECT_FALSE(frames[0].actions);
  auto odo0 = frames[0].find<mrpt::obs::CObservationOdometry>("ODOMETRY");
  ASSERT_TRUE(odo0);
  EXPECT_FALSE(odo0->hasVelocities);  // no ODOM line before the first laser line

  // Rear laser, 3 beams (odd) over 180 deg, yawed 180 deg: pointing left, back, right.
  auto rear = frames[1].find<mrpt::obs::CObservation2DRangeScan>("REAR_LASER");
  ASSERT_TRUE(rear);
  EXPECT_NEAR(std::abs(rayAngle(*rear, 0)), M_PI / 2, 1e-4);
  EXPECT_NEAR(std::abs(rayAngle(*rear, 1)), M_PI, 1e-4);
  EXPECT_NEAR(mrpt::RAD2DEG(rayAngle(*rear, 2)), -90.0, 1e-4);
  EXPECT_NEAR(rear->sensorPose.x(), 0.2, 1e-12);
  ASSERT_TRUE(frames[1].odometryIncrement);
  EXPECT_NEAR(frames[1].odometryIncrement->mean.x(), 0.1, 1e-9);
  EXPECT_GT(frames[1].odometryIncrement->cov(0, 0), 0.0);
  ASSERT_TRUE(frames[1].actions);
  auto move = frames[1].actions->getBestMovementEstimation();
  ASSERT_TRUE(move);
  EXPECT_NEAR(move->poseChange->getMeanVal().x(), 0.1, 1e-9);
  auto odo1 = frames[1].find<mrpt::obs::CObservationOdometry>();
  ASSERT_TRUE(odo1);
  EXPECT_TRUE(odo1->hasVelocities);  // from the ODOM line
  EXPECT_DOUBLE_EQ(odo1->velocityLocal.vx, 0.3);
  EXPECT_FALSE(frames[1].groundTruth);

  // ROBOTLASER1: beams from the line's own geometry; its 30 m maximum range applies.
  auto robot = frames[2].find<mrpt::obs::CObservation2DRangeScan>("LASER");
  ASSERT_TRUE(robot);
  ASSERT_EQ(robot->getScanSize(), 5u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(rayAngle(*robot, i), -1.0 + 0.5 * i, 1e-5);
  EXPECT_FLOAT_EQ(robot->maxRange, 30.0f);
  EXPECT_FALSE(robot->getScanRangeValidity(4));
  EXPECT_TRUE(robot->getScanRangeValidity(3));
  ASSERT_TRUE(frames[2].groundTruth);  // the TRUEPOS line before it
  EXPECT_NEAR(frames[2].groundTruth->x(), 5.0, 1e-12);
  EXPECT_NEAR(frames[2].groundTruth->yaw(), 0.5, 1e-12);
  EXPECT_NEAR(frames[2].odometryIncrement->mean.x(), 0.1, 1e-9);
  EXPECT_DOUBLE_EQ(frames[2].find<mrpt::obs::CObservationOdometry>()->velocityLocal.omega, 0.3);
  EXPECT_EQ(reader.lastRecord().line, 11u);

  EXPECT_EQ(reader.stats().odomLines, 1u);
  EXPECT_EQ(reader.stats().truePosLines, 1u);
  EXPECT_EQ(reader.stats().invalidRanges, 2u);
  EXPECT_DOUBLE_EQ(reader.progress(), 1.0);
}

TEST_F(CarmenSourceTest, OptionsChangeGeometryLabelsAndSelection) {
  test::writeText(file("small.clf"), test::smallLog());
  CarmenFrameOptions o;
  o.scan.fov = mrpt::DEG2RAD(90.0);
  o.scan.frontLabel = "FLASER";
  o.scan.frontPose = mrpt::poses::CPose3D(0.3, 0, 0.2, 0, 0, 0);
  o.rearLasers = false;
  o.odometryLabel.clear();
  CarmenFrameReader reader(file("small.clf"), o);
  const auto frames = readAll(reader);
  ASSERT_EQ(frames.size(), 2u);
  auto s = frames[0].find<mrpt::obs::CObservation2DRangeScan>("FLASER");
  ASSERT_TRUE(s);
  EXPECT_NEAR(mrpt::RAD2DEG(rayAngle(*s, 0)), -45.0, 1e-4);
  EXPECT_NEAR(mrpt::RAD2DEG(rayAngle(*s, 3)), 22.5, 1e-4);
  EXPECT_NEAR(s->sensorPose.x(), 0.3, 1e-12);
  EXPECT_NEAR(s->sensorPose.z(), 0.2, 1e-12);
  EXPECT_EQ(frames[0].observations.size(), 1u);  // no odometry observation
  // The increment of the second frame spans the skipped rear-laser line.
  EXPECT_NEAR(frames[1].odometryIncrement->mean.x(), 0.2, 1e-9);
  EXPECT_EQ(reader.stats().ignoredLaserLines, 1u);
}

TEST_F(CarmenSourceTest, GzipAndBzip2GiveTheSameRecords) {
  const std::string text = test::smallLog();
  test::writeText(file("a.clf"), text);
  test::writeGzip(file("a.clf.gz"), text);
  test::writeBzip2(file("a.clf.bz2"), text);
  CarmenReader plain(file("a.clf")), gz(file("a.clf.gz")), bz(file("a.clf.bz2"));
  EXPECT_EQ(plain.compression(), strata::Compression::None);
  EXPECT_EQ(gz.compression(), strata::Compression::Gzip);
  EXPECT_EQ(bz.compression(), strata::Compression::Bzip2);
  CarmenRecord a, b, c;
  std::size_t n = 0;
  while (plain.next(a)) {
    ASSERT_TRUE(gz.next(b));
    ASSERT_TRUE(bz.next(c));
    EXPECT_EQ(a.line, b.line);
    EXPECT_EQ(a.line, c.line);
    if (!std::isnan(a.timestamp)) {
      EXPECT_EQ(a.timestamp, c.timestamp);
    }
    EXPECT_EQ(a.laser.ranges, c.laser.ranges);
    ++n;
  }
  EXPECT_FALSE(gz.next(b));
  EXPECT_FALSE(bz.next(c));
  EXPECT_EQ(n, 7u);
}

TEST_F(CarmenSourceTest, BadLinesNameFileAndLine) {
  struct Case {
    std::string line, expect;
  } cases[] = {
      {"FLASER 180 1.0 2.0 3.0 0 0 0 0 0 0 1.0 host 0.1", "fields, expected 191"},
      {"FLASER 4 1.0 2.0 abc 3.0 0 0 0 0 0 0 1.0 host 0.1", "'abc', not a number"},
      {"FLASER x 1.0", "not an integer"},
      {"FLASER 1 1.0 0 0 0 0 0 0 1.0 host 0.1", "outside [2,"},
      {"ODOM 0 0 0 0 0 1.0 host 0.1", "fields, expected 10"},
      {"ODOM 0 0 nan 0 0 0 1.0 host 0.1", "not finite"},
      {"ROBOTLASER1 0 -1.0 2.0 0.5 30.0 0.01 0 2 1.0 2.0 3 0 0 0 0 0 0 0 0 0 0 0 1.0 host 0.1",
       "fields, expected 29"},
      {"TRUEPOS 1 2 3 1.0 host 0.1", "fields, expected 10"},
      {"FLASER 2 1.0 2.0 0 0 0 0 0 0 now host 0.1", "ipc_timestamp"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.line);
    test::writeText(file("bad.clf"), "# header\nODOM 0 0 0 0 0 0 0.5 host 0.0\n" + c.line + "\n");
    CarmenReader reader(file("bad.clf"));
    CarmenRecord r;
    ASSERT_TRUE(reader.next(r));  // the good line before
    try {
      reader.next(r);
      ADD_FAILURE() << "expected a DataError";
    } catch (const DataError& e) {
      EXPECT_EQ(e.source(), file("bad.clf"));
      EXPECT_EQ(e.record(), 3u);
      const std::string what = e.what();
      EXPECT_NE(what.find("line 3"), std::string::npos) << what;
      EXPECT_NE(what.find(c.expect), std::string::npos) << what;
    }
  }
}

TEST_F(CarmenSourceTest, TruncatedCompressedLogIsADataError) {
  std::string text;
  for (int i = 0; i < 3000; ++i)
    text += "ODOM " + std::to_string(i * 0.01) + " 0 0 0 0 0 " + std::to_string(100 + i * 0.1) +
            " host " + std::to_string(i * 0.1) + "\n";
  test::writeBzip2(file("full.clf.bz2"), text);
  const std::string bytes = [&] {
    std::ifstream in(file("full.clf.bz2"), std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  test::writeText(file("cut.clf.bz2"), bytes.substr(0, bytes.size() * 2 / 3));
  CarmenReader reader(file("cut.clf.bz2"));
  CarmenRecord r;
  std::size_t n = 0;
  try {
    while (reader.next(r)) ++n;
    FAIL() << "expected a DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated bzip2"), std::string::npos) << e.what();
    EXPECT_EQ(e.record(), n + 1);  // the line that could not be read
  }
  EXPECT_LT(n, 3000u);
}

// Rays that all read the largest range look like the logger's no-return value: a warning in the
// log when the source finalizes (once), none when the ranges vary.
TEST_F(CarmenSourceTest, NoReturnValueIsLoggedOnce) {
  test::writeText(file("flat.clf"),
                  "FLASER 4 8.0 8.0 8.0 8.0 0 0 0 0 0 0 1.0 host 0.1\n"
                  "FLASER 4 8.0 8.0 8.0 8.0 0 0 0 0 0 0 2.0 host 1.1\n");
  strata::testing::Harness<CarmenSourcePlugin> h({{"file", file("flat.clf")}, {"fov", "180"}});
  Frame f;
  while (h.plugin().next(f)) {
  }
  h.plugin().finalize();
  ASSERT_EQ(h.log().entries().size(), 1u);
  EXPECT_TRUE(h.logged(strata::LogLevel::Warn, "8 of 8 rays read exactly 8.00 m"))
      << [&] { return h.log().entries()[0].message; }();
  EXPECT_EQ(h.plugin().report().texts.count("warning"), 0u);

  // One ray of 362 at the largest range (fewer than 1 in 200).
  std::string varied;
  for (int line = 0; line < 2; ++line) {
    varied += "FLASER 181";
    for (int i = 0; i < 181; ++i) varied += " " + std::to_string(1.0 + 0.01 * i + line);
    varied += " 0 0 0 0 0 0 " + std::to_string(1.0 + line) + " host 0.1\n";
  }
  test::writeText(file("varied.clf"), varied);
  strata::testing::Harness<CarmenSourcePlugin> v({{"file", file("varied.clf")}, {"fov", "180"}});
  while (v.plugin().next(f)) {
  }
  v.plugin().finalize();
  EXPECT_EQ(v.log().entries().size(), 0u);
}

TEST_F(CarmenSourceTest, PluginThroughHarness) {
  test::writeText(file("small.clf"), test::smallLog());
  strata::testing::Harness<CarmenSourcePlugin> h(
      {{"file", file("small.clf")}, {"lasers", "front"}, {"max_range", "35"}, {"fov", "180"}});
  Frame f;
  std::size_t n = 0;
  while (h.plugin().next(f)) ++n;
  EXPECT_EQ(n, 2u);
  const Report rep = h.plugin().report();
  EXPECT_EQ(rep.numbers.at("frames"), 2.0);
  EXPECT_EQ(rep.numbers.at("ignored_laser_lines"), 1.0);
  EXPECT_EQ(rep.numbers.at("skipped_lines.SYNC"), 1.0);
  EXPECT_EQ(rep.texts.at("compression"), "none");
  ASSERT_TRUE(h.plugin().progress());
  EXPECT_DOUBLE_EQ(*h.plugin().progress(), 1.0);

  EXPECT_THROW(strata::testing::Harness<CarmenSourcePlugin>({{"file", file("nope.clf")}}),
               ConfigError);
  EXPECT_THROW(strata::testing::Harness<CarmenSourcePlugin>(
                   {{"file", file("small.clf")}, {"min_range", "5"}, {"max_range", "2"}}),
               ConfigError);
  EXPECT_THROW(
      strata::testing::Harness<CarmenSourcePlugin>({{"file", file("small.clf")}, {"fov", "400"}}),
      ConfigError);
}
