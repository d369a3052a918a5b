// Unit tests of network_slam: the matchers, the network solver and the plugin on a simulated
// ring corridor with drifting odometry (no data files, no plugin libraries). The wide-basin loop
// closure has its own file (test_network_slam_wide.cpp).
#include "network_slam/cicp_matcher.h"
#include "network_slam/graph_solver.h"
#include "network_slam/idc_matcher.h"
#include "network_slam/lu_milios_solver.h"
#include "network_slam/match_covariance.h"
#include "network_slam/point_alignment.h"
#include "network_slam/reference_scan.h"
#include "ring_run.h"

#include <strata/errors.h>
#include <strata/outputs.h>

#include <mrpt/obs/CObservationOdometry.h>
#include <Eigen/LU>

#include <filesystem>
#include <fstream>
#include <random>

using namespace strata;
using namespace strata::network_slam;
using mrpt::poses::CPose2D;
using namespace strata::network_slam::testring;

namespace {

std::vector<Eigen::Vector2d> wallPoints(double x, double y0, double y1, double step) {
  std::vector<Eigen::Vector2d> pts;
  for (double y = y0; y <= y1 + 1e-9; y += step) pts.emplace_back(x, y);
  return pts;
}

}  // namespace

TEST(Scan, PolylineJoinsNearPointsAndBreaksAtGaps) {
  auto pts = wallPoints(5, -1, 1, 0.1);
  pts.emplace_back(9, 1.2);  // a depth jump
  const Scan2D s = makeScan(pts, defaultFilter());
  ASSERT_EQ(s.size(), pts.size());
  for (std::size_t i = 0; i + 2 < s.size(); ++i) EXPECT_EQ(s.joined[i], 1) << i;
  EXPECT_EQ(s.joined[s.size() - 2], 0);
  EXPECT_EQ(s.joined.back(), 0);
}

TEST(ReferenceScan, ClosestPointIsOnTheSegmentNotAVertex) {
  const ReferenceScan ref(makeScan(wallPoints(5, -2, 2, 0.2), defaultFilter()));
  Eigen::Vector2d out;
  double d = 0;
  bool freeEnd = true;
  ASSERT_TRUE(ref.closestPoint({4.7, 0.05}, 0.5, out, d, freeEnd));
  EXPECT_NEAR(out.x(), 5.0, 1e-12);
  EXPECT_NEAR(out.y(), 0.05, 1e-12);  // between the vertices at 0.0 and 0.2
  EXPECT_NEAR(d, 0.3, 1e-12);
  EXPECT_FALSE(freeEnd);
  EXPECT_FALSE(ref.closestPoint({4.0, 0.0}, 0.5, out, d, freeEnd));  // 1 m away
  ASSERT_TRUE(ref.closestPoint({5.1, 2.3}, 0.5, out, d, freeEnd));   // beyond the end
  EXPECT_TRUE(freeEnd);
}

TEST(ReferenceScan, MatchingRangePointKeepsTheRange) {
  const ReferenceScan ref(makeScan(wallPoints(5, -3, 3, 0.1), defaultFilter()));
  // A point at range 5.2, polar angle 10°: on the wall x = 5 the range 5.2 is at
  // angle ±acos(5/5.2) = ±15.94°; the window of 20° holds +15.94° (and -15.94° is 25.9° away).
  const double r = 5.2, th = mrpt::DEG2RAD(10.0);
  Eigen::Vector2d out;
  ASSERT_TRUE(
      ref.matchingRangePoint({r * std::cos(th), r * std::sin(th)}, mrpt::DEG2RAD(20.0), 10.0, out));
  EXPECT_NEAR(out.norm(), r, 1e-9);
  EXPECT_NEAR(mrpt::RAD2DEG(std::atan2(out.y(), out.x())), mrpt::RAD2DEG(std::acos(5 / r)), 1e-6);
  // With a 3° window no point of the wall has range 5.2: the nearest range is at +13°.
  ASSERT_TRUE(
      ref.matchingRangePoint({r * std::cos(th), r * std::sin(th)}, mrpt::DEG2RAD(3.0), 10.0, out));
  EXPECT_NEAR(mrpt::RAD2DEG(std::atan2(out.y(), out.x())), 13.0, 1e-6);
  EXPECT_LT(out.norm(), r);
}

TEST(PointAlignment, ClosedFormRecoversARigidMotion) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-10, 10);
  const double omega = 0.3, tx = 1.5, ty = -0.7;
  std::vector<PointPair> pairs;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector2d p(u(rng), u(rng));
    const Eigen::Vector2d q(std::cos(omega) * p.x() - std::sin(omega) * p.y() + tx,
                            std::sin(omega) * p.x() + std::cos(omega) * p.y() + ty);
    pairs.push_back({p, q});
  }
  RigidMotion m;
  ASSERT_TRUE(solveRigidMotion(pairs, m));
  EXPECT_NEAR(m.omega, omega, 1e-12);
  EXPECT_NEAR(m.tx, tx, 1e-10);
  EXPECT_NEAR(m.ty, ty, 1e-10);
  EXPECT_FALSE(solveRigidMotion({pairs[0]}, m));
}

TEST(MatchCovariance, GrowsWithTheResidualsAndShrinksWithThePairs) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 1);
  auto pairsWith = [&](int n, double sigma) {
    std::vector<PointPair> p;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n;
      const Eigen::Vector2d q(6 * std::cos(a), 4 * std::sin(a));
      p.push_back({q, q + sigma * Eigen::Vector2d(noise(rng), noise(rng))});
    }
    return p;
  };
  Eigen::Matrix3d small, noisy, fewer;
  ASSERT_TRUE(luMiliosCovariance(pairsWith(200, 0.01), CPose2D(), 1e-8, small));
  ASSERT_TRUE(luMiliosCovariance(pairsWith(200, 0.05), CPose2D(), 1e-8, noisy));
  ASSERT_TRUE(luMiliosCovariance(pairsWith(50, 0.01), CPose2D(), 1e-8, fewer));
  EXPECT_GT(noisy(0, 0), 10 * small(0, 0));
  EXPECT_GT(fewer(0, 0), 2 * small(0, 0));
  // s² ≈ σ²: the x variance is about σ²/m.
  EXPECT_NEAR(small(0, 0), 0.01 * 0.01 / 200, 0.5 * 0.01 * 0.01 / 200);
  EXPECT_GT(small.determinant(), 0);
  // Fewer than 3 pairs or all on one point: no covariance.
  EXPECT_FALSE(luMiliosCovariance(pairsWith(2, 0.01), CPose2D(), 1e-8, small));
}

class MatcherTest : public ::testing::TestWithParam<MatcherKind> {};

TEST_P(MatcherTest, RecoversAKnownMotionFromAnOffsetGuess) {
  const auto grid = testworld::makeRing();
  testworld::seedNoise(11);
  const CPose2D a(8.0, 1.6, 0.05);
  const CPose2D motion(0.3, 0.08, mrpt::DEG2RAD(6.0));  // the guess is off by all of it
  const CPose2D b = a + motion;
  const ReferenceScan ref(simulated(grid, a, 0.01));
  const Scan2D scan = simulated(grid, b, 0.01);
  Options o = defaultOptions();
  o.matcher = GetParam();
  const auto matcher = makeMatcher(o);
  const MatchResult r = matcher->match(ref, scan, CPose2D());  // guess: no motion
  ASSERT_TRUE(r.ok);
  EXPECT_LT(translationError(r.pose, motion), 0.03);
  EXPECT_LT(angleErrorDeg(r.pose, motion), 0.3);
  EXPECT_GT(r.inlierFraction, 0.8);
  EXPECT_LT(r.meanResidual, 0.03);
  EXPECT_GT(r.covariance.determinant(), 0);
  EXPECT_LT(std::sqrt(r.covariance(0, 0)), 0.05);
}

TEST_P(MatcherTest, ReportsPoorQualityFromAGuessFarOutsideTheCorridor) {
  // The guess puts the new scan 2 m sideways, its points beyond the corridor walls.
  const auto grid = testworld::makeRing();
  const CPose2D a(8.0, 1.5, 0);
  const ReferenceScan ref(simulated(grid, a));
  const Scan2D scan = simulated(grid, a);
  Options o = defaultOptions();
  o.matcher = GetParam();
  const MatchResult r = makeMatcher(o)->match(ref, scan, CPose2D(0.0, 2.0, 0.0));
  EXPECT_TRUE(!r.ok || r.inlierFraction < 0.5)
      << "ok " << r.ok << " inliers " << r.inlierFraction << " pose " << r.pose;
}

INSTANTIATE_TEST_SUITE_P(Both, MatcherTest, ::testing::Values(MatcherKind::Idc, MatcherKind::Cicp),
                         [](const auto& info) {
                           return info.param == MatcherKind::Idc ? "Idc" : "Cicp";
                         });

TEST(IdcMatcher, RejectsInconsistentOptions) {
  IdcOptions o = defaultOptions().idc;
  o.minWindow = o.initialWindow * 2;
  EXPECT_THROW(IdcMatcher{o}, std::invalid_argument);
}

namespace {

/// A square loop of 4 x 10 nodes with biased odometry-like edges and one exact loop edge.
PoseGraph squareLoop(std::vector<CPose2D>& truth) {
  PoseGraph g;
  truth.clear();
  CPose2D p;
  for (int side = 0; side < 4; ++side)
    for (int k = 0; k < 10; ++k) {
      truth.push_back(p);
      p = p + CPose2D(k == 9 ? 0.0 : 1.0, 0, k == 9 ? M_PI / 2 : 0.0);
    }
  Eigen::Matrix3d info = Eigen::Matrix3d::Identity();
  info(0, 0) = info(1, 1) = 1.0 / (0.05 * 0.05);
  info(2, 2) = 1.0 / (0.02 * 0.02);
  // Odometry-like edges with a bias; the nodes start at the dead-reckoned estimate.
  std::vector<CPose2D> z;
  CPose2D estimate;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    g.addNode({estimate, i, 0.0});
    if (i + 1 < truth.size()) {
      z.push_back((truth[i + 1] - truth[i]) + CPose2D(0.02, 0.0, 0.01));
      estimate = estimate + z.back();
    }
  }
  for (std::size_t i = 0; i + 1 < truth.size(); ++i)
    g.addEdge({i, i + 1, z[i], info, EdgeKind::Odometry});
  const Eigen::Matrix3d strong = info * 100;
  g.addEdge({truth.size() - 1, 0, truth[0] - truth.back(), strong, EdgeKind::LoopClosure});
  return g;
}

double maxError(const PoseGraph& g, const std::vector<CPose2D>& truth) {
  double m = 0;
  for (std::size_t i = 0; i < truth.size(); ++i)
    m = std::max(m, translationError(g.nodes()[i].pose, truth[i]));
  return m;
}

}  // namespace

TEST(LuMiliosSolver, ClosesASquareLoop) {
  std::vector<CPose2D> truth;
  PoseGraph g = squareLoop(truth);
  const double before = maxError(g, truth);
  const double chi2 = g.chi2();
  LuMiliosSolver solver({SolverKind::LuMilios, 10, 1e-9});
  const SolveStats s = solver.solve(g, 20);
  EXPECT_GT(before, 1.0);
  EXPECT_LT(maxError(g, truth), 0.3 * before);
  EXPECT_LT(s.finalChi2, 0.05 * chi2);
  EXPECT_TRUE(s.converged);
  EXPECT_EQ(g.nodes()[0].pose.x(), 0.0);  // node 0 is the fixed origin
}

TEST(LuMiliosSolver, AgreesWithMrptGraphSlam) {
  if (!haveMrptGraphSlam()) GTEST_SKIP() << "built without libmrpt-graphslam-dev";
  std::vector<CPose2D> truth;
  PoseGraph a = squareLoop(truth), b = squareLoop(truth);
  makeSolver({SolverKind::LuMilios, 10, 1e-10})->solve(a, 50);
  makeSolver({SolverKind::MrptSpa, 10, 1e-10})->solve(b, 100);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_LT(translationError(a.nodes()[i].pose, b.nodes()[i].pose), 0.01) << i;
    EXPECT_LT(angleErrorDeg(a.nodes()[i].pose, b.nodes()[i].pose), 0.2) << i;
  }
  EXPECT_NEAR(a.chi2(), b.chi2(), 1e-3 * (1 + a.chi2()));
}

TEST(PoseGraph, RejectsBadEdgesAndWritesMrptGraphs) {
  PoseGraph g;
  g.addNode({CPose2D(), 0, 0});
  g.addNode({CPose2D(1, 0, 0), 1, 1});
  EXPECT_THROW(g.addEdge({0, 2, CPose2D(), Eigen::Matrix3d::Identity(), EdgeKind::Scan}),
               std::out_of_range);
  EXPECT_THROW(g.addEdge({0, 0, CPose2D(), Eigen::Matrix3d::Identity(), EdgeKind::Scan}),
               std::invalid_argument);
  EXPECT_THROW(g.addEdge({0, 1, CPose2D(), -Eigen::Matrix3d::Identity(), EdgeKind::Scan}),
               std::invalid_argument);
  g.addEdge({0, 1, CPose2D(1, 0, 0), 4 * Eigen::Matrix3d::Identity(), EdgeKind::Scan});
  const auto m = g.toMrpt();
  EXPECT_EQ(m.nodeCount(), 2u);
  EXPECT_EQ(m.edgeCount(), 1u);
  EXPECT_NEAR(g.chi2(), 0.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// The plugin on the simulated ring: 1.15 laps with odometry that drifts by metres.

/// The default run on the ring (computed once, used by two tests). The path starts at (2.5, 1.5)
/// heading east: the initial pose puts the estimate in the ground-truth frame (the ATE alignment
/// would absorb it anyway).
const RingRun& defaultRing() {
  static const RingRun run = runRing({{"initial_pose", "2.5 1.5 0"}, {"scan_label", "LASER"}});
  return run;
}

TEST(NetworkSlamPlugin, LoopClosureOnASimulatedRingBeatsOdometryByFar) {
  const RingRun& run = defaultRing();
  const auto slam = trajectoryError(run.estimate, run.truth);
  const auto odo = trajectoryError(run.odometry, run.truth);
  RecordProperty("ate_slam_rmse_m", std::to_string(slam.ate.rmse));
  RecordProperty("ate_odometry_rmse_m", std::to_string(odo.ate.rmse));
  std::cout << "ring: ATE RMSE SLAM " << slam.ate.rmse << " m, odometry " << odo.ate.rmse
            << " m; loop closures " << run.report.numbers.at("loop_closures") << ", nodes "
            << run.report.numbers.at("nodes") << ", node update mean "
            << run.report.numbers.at("node_update_time_mean_ms") << " ms\n";
  EXPECT_EQ(slam.matched, run.truth.size());
  EXPECT_GT(odo.ate.rmse, 1.5) << "the odometry must drift for the test to mean anything";
  EXPECT_LT(slam.ate.rmse, 0.10);
  EXPECT_LT(slam.ate.rmse, odo.ate.rmse / 15);
  EXPECT_GT(run.report.numbers.at("loop_closures"), 0);
  EXPECT_GT(run.revision, 0u);
  EXPECT_EQ(run.report.numbers.at("frames"), static_cast<double>(run.truth.size()));

  // Outputs: the TUM trajectory (one line per frame), the MRPT graph, the picture.
  const auto tum = loadTum(strata::joinPath(run.outputDir, "trajectory.tum"));
  EXPECT_EQ(tum.size(), run.truth.size());
  mrpt::graphs::CNetworkOfPoses2DInf g;
  g.loadFromTextFile(strata::joinPath(run.outputDir, "graph.graph"));
  EXPECT_EQ(g.nodeCount(), static_cast<std::size_t>(run.report.numbers.at("nodes")));
  EXPECT_GE(g.edgeCount(), g.nodeCount() - 1);
  EXPECT_GT(std::filesystem::file_size(strata::joinPath(run.outputDir, "graph.png")), 1000u);
}

TEST(NetworkSlamPlugin, WithoutLoopClosureTheRingDrifts) {
  // The same run with loop closure off: the scan-matching chain alone is worse than with loop
  // closures (the test above) — loop closure is what keeps the error bounded.
  const RingRun& closed = defaultRing();
  const RingRun open = runRing({{"initial_pose", "2.5 1.5 0"}, {"loop_closure", "false"}});
  const double eClosed = trajectoryError(closed.estimate, closed.truth).ate.rmse;
  const double eOpen = trajectoryError(open.estimate, open.truth).ate.rmse;
  std::cout << "ring: ATE RMSE with loop closure " << eClosed << " m, without " << eOpen << " m\n";
  EXPECT_LT(eClosed, eOpen);
  EXPECT_EQ(open.report.numbers.at("loop_closures"), 0);
  std::filesystem::remove_all(open.outputDir);
}

TEST(NetworkSlamPlugin, FramesWithoutTheLabelledScanAreDeadReckoned) {
  strata::testing::Harness<NetworkSlamLocalizer> h(
      std::map<std::string, std::string>{{"scan_label", "LANDMARK_SCAN"}});
  const auto grid = testworld::makeRing();
  const auto scan = testworld::simulateScan(grid, CPose2D(5, 1.5, 0), 0.0);  // label LASER
  for (std::size_t i = 0; i < 5; ++i) {
    Frame f = makeFrame(i, 1.0 + i, &scan,
                        i ? std::optional<CPose2D>(CPose2D(0.5, 0, 0.1)) : std::nullopt, CPose2D());
    h.plugin().process(f);
  }
  h.finish();
  const auto& poses = h.plugin().trajectory().poses();
  ASSERT_EQ(poses.size(), 5u);
  const CPose2D expected =
      CPose2D(0.5, 0, 0.1) + CPose2D(0.5, 0, 0.1) + CPose2D(0.5, 0, 0.1) + CPose2D(0.5, 0, 0.1);
  EXPECT_NEAR(poses.back().pose.x(), expected.x(), 1e-9);
  EXPECT_NEAR(poses.back().pose.y(), expected.y(), 1e-9);
  const Report r = h.plugin().report();
  EXPECT_EQ(r.numbers.at("frames_without_scan"), 5);
  EXPECT_EQ(r.numbers.at("nodes"), 0);
  EXPECT_TRUE(h.logged(strata::LogLevel::Warn, "labelled 'LANDMARK_SCAN'"));
  std::filesystem::remove_all(h.outputDir());
}

TEST(NetworkSlamPlugin, EveryScanPolicyMakesEachScanFrameANode) {
  strata::testing::Harness<NetworkSlamLocalizer> h(
      std::map<std::string, std::string>{{"node_policy", "every_scan"}});
  const auto grid = testworld::makeRing();
  const auto path = testworld::ringPath(0.5, 0.05);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const auto scan = testworld::simulateScan(grid, path[i], 0.0);
    Frame f = makeFrame(i, 1.0 + i, &scan,
                        i ? std::optional<CPose2D>(path[i] - path[i - 1]) : std::nullopt, path[i]);
    h.plugin().process(f);
  }
  h.finish();
  EXPECT_EQ(h.plugin().report().numbers.at("nodes"), static_cast<double>(path.size()));
  for (const auto& p : h.plugin().trajectory().poses()) EXPECT_TRUE(p.keyframe);
  std::filesystem::remove_all(h.outputDir());
}

TEST(NetworkSlamPlugin, InconsistentParametersAreConfigErrors) {
  using Params = std::map<std::string, std::string>;
  EXPECT_THROW(strata::testing::Harness<NetworkSlamLocalizer>(
                   Params{{"neighbour_nodes", "9"}, {"loop_min_node_gap", "10"}}),
               ConfigError);
  EXPECT_THROW(strata::testing::Harness<NetworkSlamLocalizer>(
                   Params{{"idc_min_window", "30"}, {"idc_initial_window", "10"}}),
               ConfigError);
  EXPECT_THROW(strata::testing::Harness<NetworkSlamLocalizer>(Params{{"min_range", "50"}}),
               ConfigError);
  EXPECT_THROW(strata::testing::Harness<NetworkSlamLocalizer>(Params{{"matcher", "ndt"}}),
               ConfigError);
  if (!haveMrptGraphSlam()) {
    EXPECT_THROW(strata::testing::Harness<NetworkSlamLocalizer>(Params{{"solver", "mrpt_spa"}}),
                 ConfigError);
  }
}

TEST(NetworkSlamPlugin, IcpMatcherClosesTheRingToo) {
  // MRPT's point-to-point ICP is less accurate than IDC in these long, plain corridors (its
  // pairs snap to the samples of grazing walls), but the network still removes nearly all of
  // the odometry's drift.
  const RingRun run = runRing({{"initial_pose", "2.5 1.5 0"}, {"matcher", "icp"}});
  const double e = trajectoryError(run.estimate, run.truth).ate.rmse;
  const double odo = trajectoryError(run.odometry, run.truth).ate.rmse;
  std::cout << "ring with matcher=icp: ATE RMSE " << e << " m (odometry " << odo << " m)\n";
  EXPECT_LT(e, odo / 5);
  EXPECT_GT(run.report.numbers.at("loop_closures"), 0);
  std::filesystem::remove_all(run.outputDir);
}

TEST(NetworkSlamPlugin, MrptGraphSlamSolverClosesTheRingToo) {
  if (!haveMrptGraphSlam()) GTEST_SKIP() << "built without libmrpt-graphslam-dev";
  const RingRun run = runRing({{"initial_pose", "2.5 1.5 0"}, {"solver", "mrpt_spa"}});
  const double e = trajectoryError(run.estimate, run.truth).ate.rmse;
  std::cout << "ring with solver=mrpt_spa: ATE RMSE " << e << " m\n";
  EXPECT_LT(e, 0.15);
  EXPECT_GT(run.report.numbers.at("loop_closures"), 0);
  std::filesystem::remove_all(run.outputDir);
}
