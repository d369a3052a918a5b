// Integration smoke test on a second real sensor: MRPT's SENA Telecom Faculty rawlog (Debian's
// mrpt-common, actions + sensory frames, 361-beam 180° SICK). It has no ground truth: the test
// checks that every scan is matched and accepted with a high goodness, the odometry increments
// being accumulated over the rawlog's actions as a Source would do.
#include "icp_odometry/icp_odometry.h"
#include "icp_odometry/options.h"

#include <gtest/gtest.h>

#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CRawlog.h>

#include <filesystem>

namespace {

using namespace strata::icp_odometry;

TEST(IcpOdometryRawlog, SenaTelecomLoopIsMatchedThroughout) {
  const std::string file = std::string(STRATA_MRPT_DATASETS) +
                           "/2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " not found (mrpt-common)";
  mrpt::obs::CRawlog log;
  ASSERT_TRUE(log.loadFromRawLogFile(file));

  IcpOdometry odo(defaultOptions());
  std::optional<mrpt::poses::CPose2D> pending;  // odometry since the last scan
  std::size_t scans = 0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    if (log.getType(i) == mrpt::obs::CRawlog::etActionCollection) {
      if (auto m = log.getAsAction(i)->getBestMovementEstimation()) {
        const auto d = m->poseChange->getMeanVal();
        pending = pending ? *pending + d : d;
      }
    } else if (log.getType(i) == mrpt::obs::CRawlog::etSensoryFrame) {
      auto scan =
          log.getAsObservations(i)->getObservationByClass<mrpt::obs::CObservation2DRangeScan>();
      if (!scan) continue;
      odo.process(*scan, pending);
      pending.reset();
      ++scans;
    }
  }
  const Statistics& s = odo.statistics();
  EXPECT_GT(scans, 200u);
  EXPECT_EQ(s.scans, scans);
  EXPECT_EQ(s.matches + s.stationarySkips + 1, scans);  // the first scan only starts the map
  EXPECT_EQ(s.failed(), 0u);
  EXPECT_GT(s.meanGoodness(), 0.85);
  EXPECT_GT(s.keyframes, 50u);
}

}  // namespace
