// Checks shared by the bag and MCAP pipeline tests: a rawlog converted to a recording and back
// against the original, and two runs' trajectories.
#pragma once

#include "rawlog_source/rawlog_reader.h"
#include "strata_test_support.h"

#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/obs/CObservationRotatingScan.h>

#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace strata::test {

/// The simulated recordings of datasets/worlds/generate_rawlogs.sh.
inline std::string generated(const std::string& name) {
  return std::string(STRATA_SOURCE_DIR) + "/datasets/worlds/generated/" + name;
}

inline std::vector<Frame> readRawlog(const std::string& path) {
  rawlog_source::RawlogReader reader(path);
  std::vector<Frame> out;
  Frame f;
  while (reader.next(f)) out.push_back(f), f = Frame();
  return out;
}

/// The rows of a TUM trajectory file (t x y z qx qy qz qw).
inline std::vector<std::vector<double>> readTum(const std::string& path) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(readFile(path));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream l(line);
    rows.emplace_back(std::istream_iterator<double>(l), std::istream_iterator<double>());
  }
  return rows;
}

/// The office round trip: every LRF scan (stamp, geometry, every ray), the ground truth and the
/// odometry increments (the first frame's is not carried: recordings hold absolute odometry).
inline void expectSameLaserFrames(const std::vector<Frame>& original,
                                  const std::vector<Frame>& round) {
  ASSERT_EQ(round.size(), original.size());
  for (std::size_t i = 0; i < original.size(); ++i) {
    const auto a = original[i].find<mrpt::obs::CObservation2DRangeScan>("LRF");
    const auto b = round[i].find<mrpt::obs::CObservation2DRangeScan>("LRF");
    ASSERT_TRUE(a && b) << i;
    EXPECT_EQ(a->timestamp, b->timestamp) << i;
    EXPECT_EQ(a->aperture, b->aperture);
    EXPECT_EQ(a->rightToLeft, b->rightToLeft);
    EXPECT_EQ(a->maxRange, b->maxRange);
    EXPECT_NEAR((a->sensorPose - b->sensorPose).norm(), 0, 1e-12);
    ASSERT_EQ(a->getScanSize(), b->getScanSize());
    for (std::size_t k = 0; k < a->getScanSize(); ++k) {
      ASSERT_EQ(a->getScanRangeValidity(k), b->getScanRangeValidity(k)) << i << " " << k;
      ASSERT_EQ(a->getScanRange(k), b->getScanRange(k)) << i << " " << k;
    }
    ASSERT_TRUE(original[i].groundTruth && round[i].groundTruth);
    EXPECT_NEAR((*original[i].groundTruth - *round[i].groundTruth).norm(), 0, 1e-9);
    if (i == 0) continue;
    ASSERT_TRUE(original[i].odometryIncrement && round[i].odometryIncrement) << i;
    EXPECT_NEAR((original[i].odometryIncrement->mean - round[i].odometryIncrement->mean).norm(), 0,
                1e-9);
  }
}

/// The campus round trip: each CObservation3DRangeScan's range image comes back as the range
/// image of a CObservationRotatingScan (read with the simulator's range unit).
inline void expectSameRangeImages(const std::vector<Frame>& original,
                                  const std::vector<Frame>& round) {
  ASSERT_EQ(round.size(), original.size());
  for (std::size_t i = 0; i < original.size(); ++i) {
    const auto a = original[i].find<mrpt::obs::CObservation3DRangeScan>("ROTATING_LASER");
    const auto b = round[i].find<mrpt::obs::CObservationRotatingScan>("ROTATING_LASER");
    ASSERT_TRUE(a && b) << i;
    EXPECT_EQ(a->timestamp, b->timestamp);
    EXPECT_NEAR((a->sensorPose - b->sensorPose).norm(), 0, 1e-12);
    ASSERT_EQ(b->rangeImage.rows(), a->rangeImage.rows());
    ASSERT_EQ(b->rangeImage.cols(), a->rangeImage.cols());
    ASSERT_TRUE(b->rangeImage == a->rangeImage) << "scan " << i;
    // Organised clouds: fitted to 1e-11 rad; returns-only ones: from single-precision azimuths.
    EXPECT_NEAR(b->startAzimuth, -M_PI, 1e-6);
    EXPECT_NEAR(b->azimuthSpan, 359.0 * M_PI / 180.0, 1e-6);
    EXPECT_NEAR(b->sweepDuration, 4.8 * 359.0 / 360.0, 1e-6);
  }
}

/// How close two runs' trajectories must be.
struct TrajectoryTolerance {
  double position = 0;        ///< m; 0: to the last digit of the files
  double orientation = 1e-8;  ///< per quaternion component
};

/// The LRF pipeline: stamps and positions to the last digit of the files, orientations within
/// 1e-8 (odometry goes through a recording as absolute poses, whose differences round
/// differently).
inline constexpr TrajectoryTolerance kSameLaserScans{};
/// The 3D-laser pipeline: a recording carries the rotating laser's range image (1 mm steps), the
/// rawlog also the simulator's exact points; virtual_scans bins each point by its own azimuth, so
/// the two runs may differ by the quantisation's effect on the matches (3.5 mm and 1.1e-4 rad
/// measured on the campus, 2026-12-22).
inline constexpr TrajectoryTolerance kSameRangeImages{0.01, 1e-3};

inline void expectSameTrajectory(const std::string& tumA, const std::string& tumB,
                                 const TrajectoryTolerance& tol) {
  const auto a = readTum(tumA), b = readTum(tumB);
  ASSERT_EQ(a.size(), b.size()) << tumB;
  ASSERT_GT(a.size(), 50u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].size(), 8u);
    EXPECT_EQ(a[i][0], b[i][0]) << tumB << " " << i;
    for (std::size_t k = 1; k < 4; ++k) {
      if (tol.position == 0)
        EXPECT_EQ(a[i][k], b[i][k]) << tumB << " " << i;
      else
        EXPECT_NEAR(a[i][k], b[i][k], tol.position) << tumB << " " << i;
    }
    for (std::size_t k = 4; k < 8; ++k)
      EXPECT_NEAR(a[i][k], b[i][k], tol.orientation) << tumB << " " << i;
  }
}

/// A test on the generated recordings, through the `strata` command, in a temporary folder.
class RecordingPipelineTest : public ::testing::Test {
 protected:
  /// Skips the test unless every generated file named is there; makes the folder.
  void require(std::initializer_list<const char*> files) {
    for (const char* f : files)
      if (!std::filesystem::exists(generated(f)))
        GTEST_SKIP() << "no " << generated(f) << " (datasets/worlds/generate_rawlogs.sh)";
    dir_ = testing::makeTempFolder("strata-recording");
  }
  void TearDown() override {
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }
  CommandResult strata(const std::string& args) { return runStrata(args + " --quiet"); }
  std::string dir_;
};

/// The LRF pipeline of configs/bag_lrf_mapping.ini on the office rawlog, as a config file.
inline std::string lrfRawlogConfig(const std::string& dir) {
  const std::string ini = dir + "/lrf_rawlog.ini";
  writeFile(ini,
            "[pipeline]\nsources = log\nlocalizer = icp\nmappers = grid\n"
            "[log]\nplugin = rawlog_source\nfile = " +
                generated("office_acquisition.rawlog.gz") +
                "\n[icp]\nplugin = icp_odometry\n[grid]\n"
                "plugin = occupancy_grid_2d\nresolution = 0.05\n");
  return ini;
}

}  // namespace strata::test
