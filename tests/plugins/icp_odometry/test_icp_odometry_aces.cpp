// Integration test: icp_odometry's core on the real ACES log (CARMEN reader: 180° scans, odometry
// and exact timestamps), scored with the relation metric of Kümmerle et al. 2009 against the
// 1,279 manually verified relations of aces.relations.
#include "carmen_source/carmen_frames.h"
#include "icp_odometry/icp_odometry.h"
#include "icp_odometry/options.h"

#include <strata/evaluation.h>

#include <gtest/gtest.h>

#include <mrpt/core/bits_math.h>

#include <filesystem>
#include <iostream>

namespace {

using namespace strata::icp_odometry;

TEST(IcpOdometryAces, MeanTranslationalRelationErrorAtMostSeventeenCentimetres) {
  const std::string dir = std::string(STRATA_SHARED_DATASETS) + "/radish";
  const std::string log = dir + "/aces.clf.bz2", relationsFile = dir + "/aces.relations";
  if (!std::filesystem::exists(log) || !std::filesystem::exists(relationsFile))
    GTEST_SKIP() << "ACES data not found in " << dir << " (../shared/datasets is optional)";

  strata::carmen_source::CarmenFrameOptions fo;
  fo.rearLasers = false;
  fo.odometryLabel.clear();
  strata::carmen_source::CarmenFrameReader reader(log, fo);

  IcpOdometry odo(defaultOptions());
  std::vector<strata::StampedPose> trajectory;
  strata::Frame frame;
  while (reader.next(frame)) {
    auto scan = frame.find<mrpt::obs::CObservation2DRangeScan>();
    ASSERT_TRUE(scan) << frame.sourceRecord;
    std::optional<mrpt::poses::CPose2D> increment;
    if (frame.odometryIncrement) increment = mrpt::poses::CPose2D(frame.odometryIncrement->mean);
    const ScanResult r = odo.process(*scan, increment);
    trajectory.push_back({reader.lastRecord().timestamp, mrpt::poses::CPose3D(r.pose)});
    frame = strata::Frame{};
  }
  ASSERT_GT(trajectory.size(), 7000u);

  const auto relations = strata::loadRelations(relationsFile);
  const auto e = strata::relationError(trajectory, relations, 1e-3);
  const auto& s = odo.statistics();
  std::cout << "ACES icp_odometry: " << trajectory.size() << " scans, relations used " << e.used
            << "/" << relations.size() << "\n  translational error mean " << e.translation.mean
            << " m, std " << e.translation.stddev << " m, rmse " << e.translation.rmse << " m, max "
            << e.translation.max << " m\n  rotational error mean " << mrpt::RAD2DEG(e.rotation.mean)
            << " deg, std " << mrpt::RAD2DEG(e.rotation.stddev) << " deg\n  per-scan time mean "
            << 1e3 * s.meanSeconds() << " ms, max " << 1e3 * s.maxSeconds << " ms; keyframes "
            << s.keyframes << ", failed matches " << s.failed() << ", mean goodness "
            << s.meanGoodness() << "\n";
  RecordProperty("translational_error_mean_m", std::to_string(e.translation.mean));
  RecordProperty("rotational_error_mean_deg", std::to_string(mrpt::RAD2DEG(e.rotation.mean)));

  EXPECT_EQ(e.used, relations.size()) << "every relation's timestamps are laser timestamps";
  EXPECT_LE(e.translation.mean, 0.17);
  EXPECT_LE(mrpt::RAD2DEG(e.rotation.mean), 1.0);
  EXPECT_LT(s.failed(), trajectory.size() / 100);
}

}  // namespace
