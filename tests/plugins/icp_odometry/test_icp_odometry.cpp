// Unit tests of icp_odometry on simulated scans: the drift of biased odometry is corrected
// against the known path; option checks; scan conversion; the Localizer glue.
#include "icp_odometry/options.h"
#include "icp_odometry/plugin.h"
#include "sim_world.h"

#include <strata/errors.h>
#include <strata/evaluation.h>
#include <strata/testing.h>

#include <gtest/gtest.h>

#include <mrpt/math/wrap2pi.h>
#include <mrpt/poses/CPose3DPDFGaussian.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace {

using mrpt::poses::CPose2D;
using namespace strata::icp_odometry;

double headingError(const CPose2D& a, const CPose2D& b) {
  return std::abs(mrpt::math::wrapToPi(a.phi() - b.phi()));
}

struct SimRun {
  std::vector<CPose2D> truth, odometry, estimate;
  Statistics stats;
};

SimRun runLoop(const Options& options, bool useOdometry = true) {
  static const auto grid = sim::makeRoom();
  sim::seedScanNoise(1);
  SimRun run;
  run.truth = sim::loopPath(0.1);
  const auto increments = sim::noisyOdometry(run.truth);
  Options o = options;
  o.initialPose = run.truth.front();
  IcpOdometry odo(o);
  CPose2D dead = run.truth.front();
  for (std::size_t i = 0; i < run.truth.size(); ++i) {
    std::optional<CPose2D> inc;
    if (i > 0) {
      inc = increments[i - 1];
      dead = dead + *inc;
    }
    const auto scan = sim::simulateScan(grid, run.truth[i]);
    run.estimate.push_back(odo.process(scan, useOdometry ? inc : std::nullopt).pose);
    run.odometry.push_back(dead);
  }
  run.stats = odo.statistics();
  return run;
}

TEST(IcpOdometrySim, CorrectsBiasedOdometryDriftAroundALoop) {
  const SimRun run = runLoop(defaultOptions());
  ASSERT_GT(run.truth.size(), 250u);
  const CPose2D& t = run.truth.back();
  // The odometry alone ends metres and degrees away: the test is meaningful.
  const double odoError =
      std::hypot(run.odometry.back().x() - t.x(), run.odometry.back().y() - t.y());
  EXPECT_GT(odoError, 1.0);
  EXPECT_GT(headingError(run.odometry.back(), t), mrpt::DEG2RAD(20.0));

  double worst = 0, sum = 0, worstHeading = 0;
  for (std::size_t i = 0; i < run.truth.size(); ++i) {
    const double e =
        std::hypot(run.estimate[i].x() - run.truth[i].x(), run.estimate[i].y() - run.truth[i].y());
    worst = std::max(worst, e);
    sum += e;
    worstHeading = std::max(worstHeading, headingError(run.estimate[i], run.truth[i]));
  }
  const double mean = sum / static_cast<double>(run.truth.size());
  const double final = std::hypot(run.estimate.back().x() - t.x(), run.estimate.back().y() - t.y());
  EXPECT_LT(mean, 0.08) << "mean position error along the loop";
  EXPECT_LT(worst, 0.25) << "worst position error along the loop";
  EXPECT_LT(final, 0.15) << "position error at the end of the loop";
  EXPECT_LT(worstHeading, mrpt::DEG2RAD(2.0));
  EXPECT_EQ(run.stats.scans, run.truth.size());
  EXPECT_EQ(run.stats.matches, run.truth.size() - 1);  // all but the first scan
  EXPECT_EQ(run.stats.failed(), 0u);
  EXPECT_GT(run.stats.keyframes, 10u);
  EXPECT_LT(run.stats.keyframes, run.truth.size() / 2);
  EXPECT_GT(run.stats.meanGoodness(), 0.9);
}

TEST(IcpOdometrySim, TracksWithoutOdometryUsingConstantVelocity) {
  // Without odometry the constant-velocity prior is wrong at the start and end of each turn;
  // retries of doubtful matches keep ICP out of the local minima there.
  const SimRun run = runLoop(defaultOptions({{"prediction_without_odometry", "constant_velocity"},
                                             {"retry_below_goodness", "0.9"}}),
                             /*useOdometry=*/false);
  double worst = 0;
  for (std::size_t i = 0; i < run.truth.size(); ++i)
    worst = std::max(worst, std::hypot(run.estimate[i].x() - run.truth[i].x(),
                                       run.estimate[i].y() - run.truth[i].y()));
  EXPECT_LT(worst, 0.3);
}

TEST(IcpOdometrySim, LevenbergMarquardtVariantAlsoCorrectsDrift) {
  // LM takes small damped steps: its convergence test needs much smaller step thresholds.
  const SimRun run = runLoop(defaultOptions({{"icp_algorithm", "levenberg_marquardt"},
                                             {"min_abs_step_trans", "1e-6"},
                                             {"min_abs_step_rot", "1e-4"}}));
  const CPose2D& t = run.truth.back();
  EXPECT_LT(std::hypot(run.estimate.back().x() - t.x(), run.estimate.back().y() - t.y()), 0.15);
}

TEST(IcpOdometry, ScansWithTooFewPointsAreDeadReckoned) {
  Options o = defaultOptions({{"min_scan_points", "50"}});
  IcpOdometry odo(o);
  mrpt::obs::CObservation2DRangeScan empty;
  empty.aperture = static_cast<float>(M_PI);
  empty.resizeScan(180);
  for (std::size_t i = 0; i < 180; ++i) empty.setScanRangeValidity(i, false);
  const auto r = odo.process(empty, CPose2D(1, 0, 0));
  EXPECT_FALSE(r.matched);
  EXPECT_FALSE(r.keyframe);
  const auto r2 = odo.process(empty, CPose2D(1, 0, 0.1));
  EXPECT_NEAR(r2.pose.x(), 1.0, 1e-12);  // first frame defines the origin, then dead reckoning
  EXPECT_NEAR(r2.pose.phi(), 0.1, 1e-12);
  EXPECT_EQ(odo.statistics().tooFewPoints, 2u);
  EXPECT_TRUE(odo.localMap().empty());
}

TEST(IcpOdometry, ScanToPointsFollowsMrptAngleConventionAndSensorPose) {
  mrpt::obs::CObservation2DRangeScan scan;
  scan.aperture = static_cast<float>(M_PI);
  scan.rightToLeft = true;
  scan.maxRange = 10;
  scan.resizeScan(181);
  for (std::size_t i = 0; i < 181; ++i) {
    scan.setScanRange(i, 2.0f);
    scan.setScanRangeValidity(i, i == 0 || i == 90 || i == 180);
  }
  scan.sensorPose = mrpt::poses::CPose3D(0.5, 0, 0.2, 0, 0, 0);
  mrpt::maps::CSimplePointsMap pts;
  scanToPoints(scan, 0.1, 30, 0.0, pts);
  ASSERT_EQ(pts.size(), 3u);
  float x, y, z;
  pts.getPoint(0, x, y, z);  // first beam: -90° (to the right)
  EXPECT_NEAR(x, 0.5, 1e-5);
  EXPECT_NEAR(y, -2.0, 1e-5);
  EXPECT_EQ(z, 0.0f);
  pts.getPoint(1, x, y, z);  // middle beam: straight ahead
  EXPECT_NEAR(x, 2.5, 1e-5);
  EXPECT_NEAR(y, 0.0, 1e-5);
  // Range limits: max_range 1.5 m drops all; scan.maxRange also bounds.
  scanToPoints(scan, 0.1, 1.5, 0.0, pts);
  EXPECT_EQ(pts.size(), 0u);
  scan.maxRange = 2.0f;  // returns at maxRange are "no return"
  scanToPoints(scan, 0.1, 30, 0.0, pts);
  EXPECT_EQ(pts.size(), 0u);
}

TEST(IcpOdometry, InconsistentOptionsAreConfigErrors) {
  EXPECT_THROW(defaultOptions({{"threshold_dist", "0.1"}, {"smallest_threshold_dist", "0.2"}}),
               strata::ConfigError);
  EXPECT_THROW(defaultOptions({{"min_range", "5"}, {"max_range", "4"}}), strata::ConfigError);
  EXPECT_THROW(defaultOptions({{"alfa", "1.5"}}), strata::ConfigError);  // schema range
  EXPECT_THROW(defaultOptions({{"icp_algorithm", "svd"}}), strata::ConfigError);
  EXPECT_THROW(defaultOptions({{"treshold_dist", "0.1"}}), strata::ConfigError);  // unknown key
}

TEST(IcpOdometry, EveryParameterHasADescriptionAndNumbersHaveRanges) {
  const strata::ParamSchema s = schema();
  ASSERT_GT(s.specs().size(), 20u);
  for (const auto& spec : s.specs()) {
    EXPECT_FALSE(spec.description.empty()) << spec.name;
    if (spec.type == strata::ParamType::Real || spec.type == strata::ParamType::Int) {
      EXPECT_TRUE(spec.minValue && spec.maxValue) << spec.name;
    }
  }
}

// ---- the Localizer glue --------------------------------------------------------------------

TEST(IcpOdometryLocalizer, ProcessesFramesWritesTumAndReports) {
  const auto grid = sim::makeRoom();
  const auto truth = sim::loopPath(0.1);
  const auto odo = sim::noisyOdometry(truth);
  strata::testing::Harness<IcpOdometryLocalizer> h(
      std::map<std::string, std::string>{{"scan_label", "LASER"}});
  const double t0 = 1.7e9;  // seconds since the epoch, as real logs have
  const std::size_t n = 120;
  for (std::size_t i = 0; i < n; ++i) {
    strata::Frame f;
    f.index = i;
    f.timestamp = mrpt::Clock::fromDouble(t0 + 0.2 * static_cast<double>(i));
    if (i > 0)
      f.odometryIncrement = mrpt::poses::CPose3DPDFGaussian(mrpt::poses::CPose3D(odo[i - 1]));
    if (i != 60) {  // frame 60 has no scan: dead-reckoned
      auto scan =
          std::make_shared<mrpt::obs::CObservation2DRangeScan>(sim::simulateScan(grid, truth[i]));
      f.observations.insert(scan);
    }
    h.plugin().process(f);
    ASSERT_TRUE(f.pose.has_value());
  }
  h.finish();
  const auto& traj = h.plugin().trajectory();
  ASSERT_EQ(traj.poses().size(), n);

  const std::string tum = h.outputDir() + "/trajectory.tum";
  ASSERT_TRUE(std::filesystem::exists(tum));
  const auto poses = strata::loadTum(tum);
  ASSERT_EQ(poses.size(), n);
  EXPECT_NEAR(poses[10].time, t0 + 2.0, 1e-5);
  // Relative to the first pose (the world frame is the first scan's), the estimate follows
  // the truth.
  const CPose2D rel = CPose2D(traj.poses().back().pose) - CPose2D(traj.poses().front().pose);
  const CPose2D relTrue = truth[n - 1] - truth[0];
  EXPECT_LT(std::hypot(rel.x() - relTrue.x(), rel.y() - relTrue.y()), 0.1);

  const auto report = h.plugin().report();
  EXPECT_EQ(report.numbers.at("scans"), n - 1);
  EXPECT_EQ(report.numbers.at("frames_without_scan"), 1);
  EXPECT_EQ(report.numbers.at("failed_matches"), 0);
  EXPECT_GT(report.numbers.at("keyframes"), 3);
  EXPECT_GT(report.numbers.at("scan_time_mean_ms"), 0);
  EXPECT_GE(report.numbers.at("scan_time_max_ms"), report.numbers.at("scan_time_mean_ms"));
  EXPECT_GT(report.numbers.at("icp_goodness_mean"), 0.9);
  std::filesystem::remove_all(h.outputDir());
}

TEST(IcpOdometryLocalizer, UnknownScanLabelMeansDeadReckoning) {
  const auto grid = sim::makeRoom();
  strata::testing::Harness<IcpOdometryLocalizer> h(
      std::map<std::string, std::string>{{"scan_label", "FRONT"}});
  strata::Frame f;
  f.observations.insert(std::make_shared<mrpt::obs::CObservation2DRangeScan>(
      sim::simulateScan(grid, CPose2D(4, 2, 0))));
  h.plugin().process(f);
  EXPECT_EQ(h.plugin().report().numbers.at("frames_without_scan"), 1);
  std::filesystem::remove_all(h.outputDir());
}

}  // namespace
