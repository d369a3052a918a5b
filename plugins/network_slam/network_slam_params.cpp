#include "network_slam_params.h"

#include <string>

namespace strata::network_slam {

namespace {

using Binding = strata::ParamBinding<SlamOptions>;

/// The four acceptance keys, for frame-to-node (`prefix` "") and loop-closure ("loop_") matches.
strata::ParamBinding<MatchAcceptance> acceptanceBinding(const std::string& prefix,
                                                        const std::string& whose,
                                                        const std::string& prediction,
                                                        double maxDistance) {
  return strata::ParamBinding<MatchAcceptance>()
      .real(prefix + "min_inlier_fraction", &MatchAcceptance::minInlierFraction)
      .range(0, 1)
      .describe(whose + ": least fraction of inlier points")
      .real(prefix + "max_mean_residual", &MatchAcceptance::maxMeanResidual)
      .unitIs("m")
      .range(0, 10)
      .describe(whose + ": largest mean inlier distance")
      .real(prefix + "max_correction_distance", &MatchAcceptance::maxCorrectionDistance)
      .unitIs("m")
      .range(0, maxDistance)
      .describe(whose + ": largest distance from " + prediction)
      .angle(prefix + "max_correction_angle", &MatchAcceptance::maxCorrectionAngle)
      .unitIs("deg")
      .range(0, 180)
      .describe(whose + ": largest heading change from " + prediction);
}

Binding edgeKeys() {
  const auto odometry =
      strata::ParamBinding<OdometryModel>()
          .real("odometry_sigma_xy", &OdometryModel::sigmaXY)
          .unitIs("m")
          .range(1e-6, 100)
          .describe("odometry edge: constant part of the position standard deviation")
          .real("odometry_sigma_xy_per_m", &OdometryModel::sigmaXYPerMetre)
          .range(0, 10)
          .describe("odometry edge: position standard deviation per metre travelled")
          .angle("odometry_sigma_phi", &OdometryModel::sigmaPhi)
          .unitIs("deg")
          .range(1e-6, 180)
          .describe("odometry edge: constant part of the heading standard deviation")
          .angle("odometry_sigma_phi_per_m", &OdometryModel::sigmaPhiPerMetre)
          .unitIs("deg/m")
          .range(0, 180)
          .describe("odometry edge: heading standard deviation per metre travelled")
          .real("odometry_sigma_phi_per_rad", &OdometryModel::sigmaPhiPerRadian)
          .range(0, 10)
          .describe("odometry edge: heading standard deviation per radian turned");
  return Binding()
      .group(&SlamOptions::sequential,
             acceptanceBinding("", "frame-to-node and recent-node matches", "the prediction", 100))
      .real("scan_covariance_scale", &SlamOptions::scanCovarianceScale)
      .range(1e-6, 1e9)
      .describe("factor on the matcher covariance of scan edges (point pairs are not independent)")
      .boolean("odometry_edges", &SlamOptions::odometryEdges)
      .describe("add an odometry edge between successive nodes when the data has odometry")
      .group(&SlamOptions::odometry, odometry)
      .integer("neighbour_nodes", &SlamOptions::neighbourNodes)
      .range(0, 1000)
      .describe(
          "recent nodes before the previous one matched with each new node (overlapping scans)")
      .real("neighbour_radius", &SlamOptions::neighbourRadius)
      .unitIs("m")
      .range(0, 1000)
      .describe("recent nodes farther than this from the new node are not matched")
      .angle("neighbour_max_angle", &SlamOptions::neighbourMaxAngle)
      .unitIs("deg")
      .range(0, 180)
      .describe("recent nodes turned more than this from the new node are not matched");
}

Binding loopKeys() {
  return Binding()
      .boolean("loop_closure", &SlamOptions::loopClosure)
      .describe("look for loop closures by proximity")
      .real("loop_radius", &SlamOptions::loopRadius)
      .unitIs("m")
      .range(0, 1000)
      .describe("candidate nodes lie within this distance of the new node's estimate")
      .real("loop_min_travel", &SlamOptions::loopMinTravel)
      .unitIs("m")
      .range(0, 1e6)
      .describe("candidates are at least this much path behind the new node (not recent)")
      .integer("loop_min_node_gap", &SlamOptions::loopMinNodeGap)
      .range(2, 1000000)
      .describe("candidates are at least this many nodes behind (at least neighbour_nodes + 2)")
      .integer("loop_max_candidates", &SlamOptions::loopMaxCandidates)
      .range(1, 1000)
      .describe("nearest candidates matched per new node")
      .angle("loop_max_angle", &SlamOptions::loopMaxAngle)
      .unitIs("deg")
      .range(0, 180)
      .describe(
          "candidates turned more than this from the new node do not overlap (180 for 360° "
          "scans)")
      .group(&SlamOptions::loop,
             acceptanceBinding("loop_", "loop closures", "the network's prediction", 1000));
}

// Wide-basin loop closure (correlative search, Olson 2009): the candidates and the search.
strata::ParamBinding<WideLoopOptions> wideSearchKeys() {
  using W = WideLoopOptions;
  using C = CorrelativeOptions;
  const auto window =
      strata::ParamBinding<C>()
          .real("wide_search_xy", &C::searchXY)
          .unitIs("m")
          .range(0, 100)
          .describe("half-width of the translation window around the prediction (x and y)")
          .angle("wide_search_angle", &C::searchAngle)
          .unitIs("deg")
          .range(0, 180)
          .describe("half-width of the heading window around the prediction")
          .angle("wide_angle_step", &C::angleStep)
          .unitIs("deg")
          .range(0.01, 90)
          .describe("step between the headings tried")
          .real("wide_resolution", &C::resolution)
          .unitIs("m")
          .range(0.005, 10)
          .describe("cell of the likelihood field and step of the translations tried")
          .real("wide_coarse_step", &C::coarseStep)
          .unitIs("m")
          .range(0.005, 100)
          .describe(
              "side of the blocks of translations bounded by the low-resolution field (Olson "
              "2009 multi-resolution search)")
          .real("wide_sigma", &C::sigma)
          .unitIs("m")
          .range(0.001, 10)
          .describe("standard deviation of the likelihood field exp(-d^2 / 2 sigma^2)")
          .real("wide_max_range", &C::maxRange)
          .unitIs("m")
          .range(0.1, 1000)
          .describe("new-scan points farther than this from the robot are not used by the search")
          .real("wide_point_spacing", &C::pointSpacing)
          .unitIs("m")
          .range(0, 10)
          .describe("new-scan points closer than this to the last one used are skipped");
  return strata::ParamBinding<W>()
      .boolean("wide_loop_closure", &W::enabled)
      .describe(
          "for loop-closure candidates whose prediction is uncertain (wide_min_drift), search a "
          "window around the prediction by correlation against the candidate's submap first")
      .real("wide_min_drift", &W::minDrift)
      .unitIs("m")
      .range(0, 1e6)
      .describe(
          "a candidate is uncertain when the shortest chain of network edges from the new node "
          "to it is at least this long (edges counted by their length)")
      .real("wide_candidate_radius", &W::candidateRadius)
      .unitIs("m")
      .range(0, 1000)
      .describe("uncertain candidates lie within this distance of the new node's estimate")
      .integer("wide_max_candidates", &W::maxCandidates)
      .range(1, 100)
      .describe("nearest uncertain candidates searched per node")
      .integer("wide_every_nodes", &W::everyNodes)
      .range(1, 1000000)
      .describe("after a wide search, the next one is this many nodes later at the earliest")
      .integer("wide_submap_nodes", &W::submapNodes)
      .range(0, 1000)
      .describe("nodes before and after the candidate whose scans join its submap")
      .real("wide_submap_radius", &W::submapRadius)
      .unitIs("m")
      .range(0, 1000)
      .describe("submap nodes lie within this distance of the candidate")
      .real("wide_sample_step", &W::sampleStep)
      .unitIs("m")
      .range(0.001, 10)
      .describe("the submap's likelihood field is stamped every this much along its polylines")
      .group(&W::search, window);
}

// Wide-basin loop closure: the peak, its confirmation and refinement, ridge closures.
strata::ParamBinding<WideLoopOptions> widePeakKeys() {
  using W = WideLoopOptions;
  using C = CorrelativeOptions;
  return strata::ParamBinding<W>()
      .real("wide_min_score", &W::minScore)
      .range(0, 1)
      .describe("least correlative score (mean field value under the points) of the peak")
      .group(&W::search, strata::ParamBinding<C>()
                             .real("wide_peak_separation", &C::peakSeparation)
                             .unitIs("m")
                             .range(0, 100)
                             .describe("a competing peak is at least this far (translation) "
                                       "from the best"))
      .real("wide_max_peak_ratio", &W::maxPeakRatio)
      .range(0, 1)
      .describe(
          "the peak is distinct when the best competing peak scores below this fraction of it")
      .group(&W::search,
             strata::ParamBinding<C>()
                 .integer("wide_max_blocks", &C::maxBlocks)
                 .range(1, 100000000)
                 .describe(
                     "blocks evaluated at the fine resolution at most (more: ambiguous, rejected)"))
      .integer("wide_confirm_nodes", &W::confirmNodes)
      .range(0, 1000)
      .describe(
          "a wide closure is used only when another wide closure found within this many nodes "
          "agrees with it (0 = use each at once)")
      .real("wide_confirm_distance", &W::confirmDistance)
      .unitIs("m")
      .range(0, 100)
      .describe("two wide closures agree when they place the two nodes this close to the chain")
      .angle("wide_confirm_angle", &W::confirmAngle)
      .unitIs("deg")
      .range(0, 180)
      .describe(
          "two wide closures agree when they turn the two nodes this little against the chain")
      .real("wide_max_refinement", &W::maxRefinement)
      .unitIs("m")
      .range(0, 100)
      .describe("the scan matcher started at the peak may move this far from it")
      .angle("wide_max_refinement_angle", &W::maxRefinementAngle)
      .unitIs("deg")
      .range(0, 180)
      .describe("the scan matcher started at the peak may turn this much from it")
      .boolean("wide_ridge_closures", &W::ridgeClosures)
      .describe(
          "use a peak that is not distinct because the poses scoring wide_max_peak_ratio of it "
          "lie along one direction (a street seen without features along it) as a loop closure: "
          "refined and confirmed across that direction only, its covariance grown by the "
          "plausible poses' spread, and no information along that direction")
      .real("wide_ridge_max_width", &W::ridgeMaxWidth)
      .unitIs("m")
      .range(0, 100)
      .describe("a ridge's plausible poses lie at most this far (rms) across its direction")
      .angle("wide_ridge_max_angle", &W::ridgeMaxAngle)
      .unitIs("deg")
      .range(0, 180)
      .describe("a ridge's plausible poses turn at most this much (rms) from the best one")
      .boolean("wide_ridge_unrefined", &W::ridgeUnrefined)
      .describe(
          "a ridge peak the scan matcher cannot refine (too few pairs with the nearest submap "
          "node's scan, e.g. a sparse scan off the submap's end) is used at the search's pose, "
          "with the plausible poses' spread and the search's cells as its covariance (still "
          "confirmed by a second wide closure)");
}

Binding solverKeys() {
  const auto solver =
      strata::ParamBinding<SolverOptions>()
          .choice("solver", &SolverOptions::kind,
                  {{"lu_milios", SolverKind::LuMilios}, {"mrpt_spa", SolverKind::MrptSpa}})
          .describe(
              "lu_milios: Lu & Milios' linearised network solution (Eigen SimplicialLDLT); "
              "mrpt_spa: mrpt::graphslam::optimize_graph_spa_levmarq")
          .integer("solver_iterations", &SolverOptions::maxIterations)
          .range(1, 10000)
          .describe("iterations of each network solution after a loop closure")
          .real("solver_tolerance", &SolverOptions::tolerance)
          .range(0, 1)
          .describe("a solution stops when no node moves more than this (m, rad) in an iteration");
  return Binding()
      .group(&SlamOptions::solver, solver)
      .real("optimise_min_correction", &SlamOptions::optimiseMinCorrection)
      .unitIs("m")
      .range(0, 1000)
      .describe(
          "a loop closure moving the new node more than this from the network's prediction "
          "solves the network at once (smaller ones wait for optimise_every_nodes)")
      .angle("optimise_min_correction_angle", &SlamOptions::optimiseMinCorrectionAngle)
      .unitIs("deg")
      .range(0, 180)
      .describe("a loop closure turning the new node more than this solves the network at once")
      .integer("optimise_every_nodes", &SlamOptions::optimiseEveryNodes)
      .range(1, 1000000)
      .describe("small loop closures are solved for at the latest this many nodes later")
      .integer("final_iterations", &SlamOptions::finalIterations)
      .range(0, 10000)
      .describe("iterations of the last network solution in finalize (0 = none)")
      .pose2d("initial_pose", &SlamOptions::initialPose)
      .describe("world pose of the robot at the first frame");
}

}  // namespace

const strata::ParamBinding<SlamOptions>& slamNodeBinding() {
  static const auto b =
      Binding()
          .integer("min_scan_points", &SlamOptions::minScanPoints)
          .range(3, 100000)
          .describe("scans with fewer points are not matched (the frame is dead-reckoned)")
          .choice("node_policy", &SlamOptions::nodePolicy,
                  {{"distance", NodePolicy::Distance}, {"every_scan", NodePolicy::EveryScan}})
          .describe(
              "distance: a node when node_distance or node_angle is reached since the last node; "
              "every_scan: every frame with a scan is a node (sparse, stop-and-go scan sources)")
          .real("node_distance", &SlamOptions::nodeDistance)
          .unitIs("m")
          .range(0, 100)
          .describe("distance from the last node that makes the current frame a node")
          .angle("node_angle", &SlamOptions::nodeAngle)
          .unitIs("deg")
          .range(0, 360)
          .describe("heading change from the last node that makes the current frame a node");
  return b;
}

const strata::ParamBinding<SlamOptions>& slamNetworkBinding() {
  static const auto b = Binding()
                            .append(edgeKeys())
                            .append(loopKeys())
                            .group(&SlamOptions::wide, wideSearchKeys())
                            .group(&SlamOptions::wide, widePeakKeys())
                            .append(solverKeys());
  return b;
}

}  // namespace strata::network_slam
