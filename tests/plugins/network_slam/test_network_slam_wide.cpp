// Unit tests of network_slam's wide-basin loop closure: the correlative search (a revisit whose
// prediction is metres and degrees off, outside the basin of IDC; corridors whose repeating doors
// make false peaks), the ridges of the poses it cannot resolve (a corridor seen without
// features along it), and the plugin closing loops with both on the simulated ring.
#include "network_slam/correlative_matcher.h"
#include "network_slam/graph_solver.h"
#include "network_slam/reference_scan.h"
#include "network_slam/ridge.h"
#include "ring_run.h"

#include <strata/errors.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <filesystem>
#include <random>

using namespace strata;
using namespace strata::network_slam;
using namespace strata::network_slam::testring;
using mrpt::poses::CPose2D;

namespace {

/// The ring without its irregular features: doors every 3 m in every outer wall, no pillars,
/// niches or cabinets, so that straight corridor stretches repeat with a 3 m period.
mrpt::maps::COccupancyGridMap2D makePeriodicRing() {
  mrpt::maps::COccupancyGridMap2D grid;
  grid.setSize(-3.0f, 37.0f, -3.0f, 27.0f, 0.05f, 1.0f);
  auto box = [&](double x0, double y0, double x1, double y1) {
    for (int cx = grid.x2idx(x0); cx <= grid.x2idx(x1); ++cx)
      for (int cy = grid.y2idx(y0); cy <= grid.y2idx(y1); ++cy) grid.setCell(cx, cy, 0.0f);
  };
  box(3.0, 3.0, 31.0, 21.0);                   // inner block
  for (double x = -0.2; x < 34.2; x += 3.0) {  // 2 m of wall, a 1 m deep and wide door
    box(x, -0.2, x + 2.0, 0.0);
    box(x + 2.0, -1.0, x + 3.0, -0.8);
    box(x, 24.0, x + 2.0, 24.2);
    box(x + 2.0, 24.8, x + 3.0, 25.0);
  }
  for (double y = -0.2; y < 24.2; y += 3.0) {
    box(-0.2, y, 0.0, y + 2.0);
    box(-1.0, y + 2.0, -0.8, y + 3.0);
    box(34.0, y, 34.2, y + 2.0);
    box(34.8, y + 2.0, 35.0, y + 3.0);
  }
  return grid;
}

/// Sequential matches off (the chain of nodes is the odometry), loop closures only with the
/// first lap: the revisit is predicted from 100 m of odometry. `start`: the path's first pose.
std::map<std::string, std::string> odometryChain(bool wide, const char* start = "2.5 1.5 0") {
  return {{"initial_pose", start},
          {"scan_label", "LASER"},
          {"max_mean_residual", "0"},
          {"loop_min_travel", "60"},
          {"wide_loop_closure", wide ? "true" : "false"}};
}

/// odometryChain(true, start) (ridge closures are on by default); `unrefined`: the scan matcher
/// cannot refine any peak (it pairs points only within 1 mm of the reference, where the 1 cm
/// noise of the simulated scans leaves it too few pairs), so every ridge closure is the search's
/// own pose.
std::map<std::string, std::string> ridgeChain(const char* start, bool unrefined = false) {
  auto p = odometryChain(true, start);
  if (unrefined) {
    p["wide_ridge_unrefined"] = "true";
    p["idc_initial_pair_distance"] = p["idc_min_pair_distance"] = "0.001";
  }
  return p;
}

/// The submap of the scans 1 m before, at and 1 m after `base` along x, in its frame.
std::vector<Eigen::Vector2d> corridorSubmap(const mrpt::maps::COccupancyGridMap2D& grid,
                                            const CPose2D& base, double step) {
  std::vector<Eigen::Vector2d> submap;
  for (double dx : {-1.0, 0.0, 1.0}) {
    const CPose2D p = base + CPose2D(dx, 0.0, 0.0);
    sampleScan(simulated(grid, p, 0.01), p - base, step, submap);
  }
  return submap;
}

/// 2.5 % too long and 0.08° per metre of heading bias: 3 m and 8° off after one lap.
const strata::testing::OdometryErrors kLapDrift{1.015, 0.001, 0.004, 0.0014};
constexpr double kStep = 0.3;  // m between frames

}  // namespace

TEST(Ridge, PosesAlongOneDirectionMakeALongNarrowRidge) {
  // 26 poses 0.2 m apart from -2 to 3 m along 30 degrees, alternately 3 cm to either side,
  // turned by -0.5, 0 or 0.5 degrees.
  const Eigen::Vector2d along(std::cos(M_PI / 6), std::sin(M_PI / 6)),
      across(-along.y(), along.x());
  std::vector<Eigen::Vector3d> plausible;
  for (int i = -10; i <= 15; ++i) {
    const Eigen::Vector2d t = 0.2 * i * along + (i % 2 ? 0.03 : -0.03) * across;
    plausible.emplace_back(t.x(), t.y(), mrpt::DEG2RAD(0.5 * ((i + 30) % 3 - 1)));
  }
  const Ridge r = ridgeOf(plausible);
  EXPECT_EQ(r.poses, plausible.size());
  EXPECT_NEAR(std::abs(r.direction.dot(along)), 1.0, 1e-4);
  EXPECT_NEAR(r.length, 3.0, 1e-3);
  EXPECT_NEAR(r.width, 0.03, 2e-3);
  EXPECT_NEAR(r.angle, mrpt::DEG2RAD(0.5) * std::sqrt(18.0 / 26.0), 1e-9);
  EXPECT_NEAR(across.dot(r.spread.topLeftCorner<2, 2>() * across), 0.03 * 0.03, 1e-4);
}

TEST(Ridge, PosesAllAroundAreWideAsTheyAreLong) {
  std::vector<Eigen::Vector3d> plausible;
  for (int i = 0; i < 36; ++i)
    plausible.emplace_back(std::cos(i * M_PI / 18), std::sin(i * M_PI / 18), 0);
  const Ridge r = ridgeOf(plausible);
  EXPECT_NEAR(r.width, std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(r.length, 1.0, 0.02);
  EXPECT_EQ(ridgeOf({}).length, 0.0);
}

TEST(Ridge, AClosureWithoutADirectionCostsNothingAlongIt) {
  Eigen::Matrix3d c;
  c << 0.04, 0.01, 0.001, 0.01, 0.02, -0.002, 0.001, -0.002, 0.0004;
  const Eigen::Vector2d u(std::cos(0.3), std::sin(0.3));
  const Eigen::Matrix3d info = informationWithout(c, u);
  EXPECT_EQ(Eigen::LLT<Eigen::Matrix3d>(info).info(), Eigen::Success);
  EXPECT_LT((info * Eigen::Vector3d(u.x(), u.y(), 0)).norm(), 1e-6 * info.norm());
  // Across u and in heading it is the information of the covariance there (u marginalised).
  Eigen::Matrix<double, 3, 2> rest;
  rest << -u.y(), 0, u.x(), 0, 0, 1;
  const Eigen::Matrix2d expected = (rest.transpose() * c * rest).inverse();
  EXPECT_LT((rest.transpose() * info * rest - expected).norm(), 1e-6 * expected.norm());
  // A covariance along x of frame A is one along -y of a frame turned by +90 degrees.
  const Eigen::Matrix3d turned = turnCovariance(Eigen::Vector3d(1, 0, 0).asDiagonal(), M_PI / 2);
  EXPECT_NEAR(turned(1, 1), 1.0, 1e-12);
  EXPECT_NEAR(turned(0, 0), 0.0, 1e-12);
}

TEST(CorrelativeMatcher, FindsARevisitFarOutsideTheBasinOfIdc) {
  const auto grid = testworld::makeRing();
  testworld::seedNoise(5);
  const Options o = defaultOptions();
  // The candidate's submap: the scans at 9, 10, 11 m along the bottom corridor, in its frame.
  const CPose2D base(10.0, 1.5, 0.0);
  const auto submap = corridorSubmap(grid, base, o.slam.wide.sampleStep);
  const ReferenceScan ref(simulated(grid, base, 0.01));
  const CPose2D truth(0.6, 0.15, mrpt::DEG2RAD(4.0));
  const Scan2D scan = simulated(grid, base + truth, 0.01);
  // The prediction is 2.8 m, 0.4 m and 11° off.
  const CPose2D guess(truth.x() + 2.8, truth.y() - 0.4, truth.phi() - mrpt::DEG2RAD(11.0));

  const MatchResult idc = makeMatcher(o)->match(ref, scan, guess);
  EXPECT_TRUE(!idc.ok || translationError(idc.pose, truth) > 0.5)
      << "IDC alone must miss it for the test to mean anything: " << idc.pose;

  const CorrelativeMatcher wide(o.slam.wide.search);
  const CorrelativeResult peak = wide.match(submap, scan, guess);
  ASSERT_TRUE(peak.ok);
  EXPECT_TRUE(peak.complete);
  std::cout << "correlative: score " << peak.score << ", second " << peak.secondScore << ", "
            << peak.blocks << " blocks, " << peak.points << " points, peak " << peak.pose << "\n";
  EXPECT_LT(translationError(peak.pose, truth), 0.1);
  EXPECT_LT(angleErrorDeg(peak.pose, truth), 0.6);
  EXPECT_GT(peak.score, o.slam.wide.minScore);
  EXPECT_LT(peak.secondScore, o.slam.wide.maxPeakRatio * peak.score);
  const MatchResult refined = makeMatcher(o)->match(ref, scan, peak.pose);
  ASSERT_TRUE(refined.ok);
  EXPECT_LT(translationError(refined.pose, truth), 0.03);
  EXPECT_LT(angleErrorDeg(refined.pose, truth), 0.3);
}

// A corridor whose doors repeat every 3 m, and one without any: within ±4 m the scan fits at
// many places along it almost equally well, so the peak is not distinct; the poses it cannot
// tell apart lie along the corridor, at its true heading and across-corridor offset.
class CorridorRidgeTest : public ::testing::TestWithParam<bool> {};

TEST_P(CorridorRidgeTest, TheCorridorHasNoDistinctPeakButARidgeAlongIt) {
  const bool periodic = GetParam();
  const auto grid = periodic ? makePeriodicRing() : testworld::makeRing(true);
  testworld::seedNoise(6);
  const Options o = defaultOptions();
  const CPose2D base(12.0, 1.5, 0.0);
  const auto submap = corridorSubmap(grid, base, o.slam.wide.sampleStep);
  const CPose2D truth(1.0, 0.1, mrpt::DEG2RAD(2.0));
  const Scan2D scan = simulated(grid, base + truth, 0.01);
  const CorrelativeResult peak =
      CorrelativeMatcher(o.slam.wide.search).match(submap, scan, CPose2D(2.5, 0.0, 0.0));
  ASSERT_TRUE(peak.ok);
  ASSERT_TRUE(peak.complete);
  const Ridge ridge = ridgeOf(peak.plausible);
  std::cout << (periodic ? "periodic" : "plain") << " corridor: score " << peak.score << ", second "
            << peak.secondScore << ", peak " << peak.pose << "; ridge of " << ridge.poses
            << " poses along (" << ridge.direction.transpose() << "), length " << ridge.length
            << " m, width " << ridge.width << " m, angle " << mrpt::RAD2DEG(ridge.angle)
            << " deg\n";
  EXPECT_GT(peak.secondScore, o.slam.wide.maxPeakRatio * peak.score);
  EXPECT_GT(std::abs(ridge.direction.x()), 0.99);
  EXPECT_GT(ridge.length, o.slam.wide.search.peakSeparation);
  EXPECT_LT(ridge.width, o.slam.wide.ridgeMaxWidth);
  EXPECT_LT(ridge.angle, o.slam.wide.ridgeMaxAngle);
  EXPECT_LT(std::abs(peak.pose.y() - truth.y()), 0.06);
  EXPECT_LT(angleErrorDeg(peak.pose, truth), 0.6);
}

INSTANTIATE_TEST_SUITE_P(Corridors, CorridorRidgeTest, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "Periodic" : "Plain"; });

TEST(CorrelativeMatcher, RejectsBadOptions) {
  CorrelativeOptions o = defaultOptions().slam.wide.search;
  o.coarseStep = o.resolution / 2;
  EXPECT_THROW(CorrelativeMatcher{o}, std::invalid_argument);
  o = defaultOptions().slam.wide.search;
  o.sigma = 0;
  EXPECT_THROW(CorrelativeMatcher{o}, std::invalid_argument);
  EXPECT_THROW(strata::testing::Harness<NetworkSlamLocalizer>(std::map<std::string, std::string>{
                   {"wide_resolution", "0.5"}, {"wide_coarse_step", "0.1"}}),
               ConfigError);
}

TEST(NetworkSlamPlugin, WideSearchClosesALoopTheLocalMatcherMisses) {
  const RingRun narrow = runRing(odometryChain(false), 1.15, &kLapDrift, nullptr, 0, kStep);
  const RingRun wide = runRing(odometryChain(true), 1.15, &kLapDrift, nullptr, 0, kStep);
  const auto eNarrow = trajectoryError(narrow.estimate, narrow.truth);
  const auto eWide = trajectoryError(wide.estimate, wide.truth);
  const auto eOdo = trajectoryError(wide.odometry, wide.truth);
  std::cout << "ring, odometry chain: ATE RMSE odometry " << eOdo.ate.rmse << " m, local loop "
            << "matcher " << eNarrow.ate.rmse << " m (" << narrow.report.numbers.at("loop_closures")
            << " closures), wide search " << eWide.ate.rmse << " m ("
            << wide.report.numbers.at("loop_closures") << " closures, "
            << wide.report.numbers.at("wide_loop_closures") << " by "
            << wide.report.numbers.at("wide_searches") << " wide searches, mean "
            << wide.report.numbers.at("wide_search_time_mean_ms") << " ms, max "
            << wide.report.numbers.at("wide_search_time_max_ms") << " ms); worst closure error "
            << wide.worstLoopError << " m\n";
  EXPECT_GT(eOdo.ate.rmse, 0.5) << "the odometry must drift for the test to mean anything";
  // From this far off the local matcher finds no closure or false ones (shifted along the
  // corridor, see the closure error).
  EXPECT_TRUE(narrow.report.numbers.at("loop_closures") == 0 || narrow.worstLoopError > 1.0)
      << "the local matcher must miss the loop: worst closure error " << narrow.worstLoopError;
  EXPECT_GE(wide.report.numbers.at("wide_loop_closures"), 1);
  EXPECT_GT(wide.report.numbers.at("loop_closures"), 10);  // once closed, the local ones follow
  EXPECT_LT(wide.worstLoopError, 0.1);
  EXPECT_LT(eWide.ate.rmse, eNarrow.ate.rmse / 3);
  std::filesystem::remove_all(narrow.outputDir);
  std::filesystem::remove_all(wide.outputDir);
}

TEST(NetworkSlamPlugin, WideSearchClosesNoFalseLoopInARepeatingCorridor) {
  // The same drift on the periodic ring: the revisit is predicted metres off in corridors that
  // repeat every 3 m, so the window holds several equally good alignments along the corridor.
  // Without ridge closures the distinctness test rejects them; with them they are closed as
  // ridge closures, true across the corridor and in heading. No closure may be false in what it
  // claims.
  const auto grid = makePeriodicRing();
  // Ridge closures off, on, and on at the search's own poses (the scan matcher refines none).
  for (const char* variant : {"off", "on", "unrefined"}) {
    const bool ridges = variant != std::string("off");
    auto params =
        ridges ? ridgeChain("2.5 1.5 0", variant == std::string("unrefined")) : odometryChain(true);
    if (!ridges) params["wide_ridge_closures"] = "false";
    const RingRun run = runRing(params, 1.15, &kLapDrift, &grid, 0, kStep);
    const auto& n = run.report.numbers;
    std::cout << "periodic ring, ridge closures " << variant << ": " << n.at("wide_searches")
              << " wide searches, " << n.at("wide_searches_ambiguous")
              << " not distinct and no ridge, " << n.at("wide_searches_ridge") << " ridges; "
              << n.at("wide_loop_closures") << " closures, " << n.at("wide_ridge_closures")
              << " of them ridge closures (" << n.at("loop_closures")
              << " in all), worst closure error " << run.worstLoopError << " m\n";
    if (ridges) {
      EXPECT_GT(n.at("wide_searches_ridge"), 0.5 * n.at("wide_searches"));
      EXPECT_GE(n.at("wide_ridge_closures"), 0.5 * n.at("wide_loop_closures"));
    } else {
      EXPECT_GT(n.at("wide_searches_ambiguous"), 0.5 * n.at("wide_searches"));
      EXPECT_EQ(n.at("wide_searches_ridge"), 0);
    }
    EXPECT_LT(run.worstLoopError, 0.3);
    std::filesystem::remove_all(run.outputDir);
  }
}

// The ring with a plain south corridor, the path from x = 12.1 m in it round once more to
// x = 15.2 m: the loop closes where the scans see the corridor's walls and nothing along it.
// The odometry chain is 3 m and 8 degrees off by then. Closed by refined ridge closures, or
// (Unrefined) by the search's own poses where the scan matcher cannot refine them.
class RidgeClosureTest : public ::testing::TestWithParam<bool> {};

TEST_P(RidgeClosureTest, FixHeadingAndCrossOffsetAndLeaveTheAlongToTheChain) {
  const bool unrefined = GetParam();
  const auto grid = testworld::makeRing(true);
  const RingRun run =
      runRing(ridgeChain("12.1 1.5 0", unrefined), 1.03, &kLapDrift, &grid, 32, kStep);
  const auto& n = run.report.numbers;
  if (unrefined)
    EXPECT_EQ(n.at("wide_ridge_matches_unrefined"), n.at("wide_searches_ridge"));
  else
    EXPECT_EQ(n.at("wide_ridge_matches_unrefined"), 0);
  // Worst heading and y errors over the second pass through the plain corridor (x >= 4 m).
  struct Worst {
    double angle = 0, y = 0;
  } slam, odometry;
  for (std::size_t i = 0; i < run.truth.size(); ++i) {
    const CPose2D truth(run.truth[i].pose);
    if (i < run.truth.size() / 2 || truth.x() < 4.0 || truth.y() > 3.0) continue;
    for (auto [pose, worst] : {std::pair{CPose2D(run.estimate[i].pose), &slam},
                               std::pair{CPose2D(run.odometry[i].pose), &odometry}}) {
      worst->angle = std::max(worst->angle, angleErrorDeg(pose, truth));
      worst->y = std::max(worst->y, std::abs(pose.y() - truth.y()));
    }
  }
  const CPose2D last(run.estimate.back().pose), lastTruth(run.truth.back().pose),
      lastOdometry(run.odometry.back().pose);
  std::cout << "plain corridor: " << n.at("wide_searches") << " wide searches, "
            << n.at("wide_ridge_closures") << " ridge closures of " << n.at("loop_closures")
            << "; worst closure error across its ridge " << run.worstLoopError
            << " m; second pass: worst y error " << slam.y << " m, heading " << slam.angle
            << " deg (odometry " << odometry.y << " m, " << odometry.angle
            << " deg); along x at the end " << last.x() - lastTruth.x() << " m (odometry "
            << lastOdometry.x() - lastTruth.x() << " m)\n";
  ASSERT_GT(odometry.angle, 5.0) << "the chain must be off to mean anything";
  ASSERT_GT(odometry.y, 0.3);
  EXPECT_GE(n.at("wide_ridge_closures"), 5);
  EXPECT_EQ(n.at("loop_closures"), n.at("wide_ridge_closures"));  // no distinct one is possible
  EXPECT_LT(run.worstLoopError, 0.1);
  // Fixed: the heading (within the closures' own spread, 0.75 degrees rms) and the offset across
  // the corridor.
  EXPECT_LT(slam.angle, 0.75);
  EXPECT_LT(slam.y, 0.1);
  // Left to the chain: sliding every ridge closure 2 m along its corridor moves no node.
  PoseGraph slid;
  for (const GraphNode& node : run.graph.nodes()) slid.addNode(node);
  for (GraphEdge e : run.graph.edges()) {
    if (const auto free = freeDirection(e))
      e.measurement = CPose2D(e.measurement.x() + 2.0 * free->x(),
                              e.measurement.y() + 2.0 * free->y(), e.measurement.phi());
    slid.addEdge(e);
  }
  PoseGraph same = run.graph;
  const SolverOptions solver{SolverKind::LuMilios, 50, 1e-9};
  makeSolver(solver)->solve(same, 50);
  makeSolver(solver)->solve(slid, 50);
  double moved = 0, turned = 0;
  for (std::size_t i = 0; i < same.nodes().size(); ++i) {
    moved = std::max(moved, translationError(same.nodes()[i].pose, slid.nodes()[i].pose));
    turned = std::max(turned, angleErrorDeg(same.nodes()[i].pose, slid.nodes()[i].pose));
  }
  std::cout << "  ridge closures slid by 2 m: nodes move " << moved << " m, " << turned
            << " deg at most\n";
  EXPECT_LT(moved, 0.01);
  EXPECT_LT(turned, 0.01);
  std::filesystem::remove_all(run.outputDir);
}

INSTANTIATE_TEST_SUITE_P(RidgeClosures, RidgeClosureTest, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Unrefined" : "Refined"; });
