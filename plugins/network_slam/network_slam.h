/// @file network_slam.h
/// Scan-based SLAM over a network of poses, as the urban paper (Sec. III.A) describes it after
/// Lu & Milios (1997b): nodes at the acquisition positions, edges from scan matching of
/// overlapping scans and from odometry between successive nodes, loop closures found by
/// proximity and accepted by match quality, and the network solved for all node poses at once.
///
/// Per frame: the frame's scan is matched against the current (last) node's scan from the
/// odometry prediction, giving the frame's pose relative to that node. A frame becomes a node
/// when it is far enough (distance or heading) from the current node, or, with
/// NodePolicy::EveryScan, whenever it has a scan (sparse sources such as stop-and-go 3D scans).
/// A new node gets
/// - a scan edge from the previous node (the match above), and an odometry edge from it (the
///   odometry integrated since; odometry only ever links successive nodes, as the paper says);
/// - scan edges from the recent nodes whose scans overlap (near and similarly oriented);
/// - loop-closure edges from older nodes within a radius of its estimate, accepted when the
///   match quality is high; older nodes whose prediction is uncertain (linked to the new node
///   only through a long chain of edges) go to the wide-basin search instead (WideLoopOptions),
///   whose closures may leave one direction of translation to the chain (ridge closures).
/// After an accepted loop closure the network is solved and every frame pose is recomputed
/// (node pose ⊕ the frame's pose relative to its node): callers then re-read framePose().
///
/// Frames: the world frame is that of `initialPose` at the first frame; poses are robot poses.
#pragma once

#include "correlative_matcher.h"
#include "graph_solver.h"
#include "pose_graph.h"
#include "reference_scan.h"
#include "scan_matcher.h"

#include <mrpt/core/bits_math.h>
#include <mrpt/poses/CPose2D.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace strata::network_slam {

enum class NodePolicy {
  Distance,   ///< a node when the travelled distance or turn since the last node is enough
  EveryScan,  ///< every frame with a usable scan is a node
};

/// Standard deviations of the odometry between two nodes, growing with the motion.
struct OdometryModel {
  double sigmaXY = 0.02;                         ///< m, constant part
  double sigmaXYPerMetre = 0.1;                  ///< m per m travelled
  double sigmaPhi = mrpt::DEG2RAD(1.0);          ///< rad, constant part
  double sigmaPhiPerMetre = mrpt::DEG2RAD(2.0);  ///< rad per m travelled
  double sigmaPhiPerRadian = 0.1;                ///< rad per rad turned
};

/// When a match is used.
struct MatchAcceptance {
  double minInlierFraction = 0;      ///< of the new scan's points
  double maxMeanResidual = 0;        ///< m
  double maxCorrectionDistance = 0;  ///< m: max distance of the result from the prediction
  double maxCorrectionAngle = 0;     ///< rad: max heading change from the prediction
};

/// The wide-basin loop-closure search: candidates whose predicted relative pose is uncertain
/// (the network links them to the new node only through a long chain of edges, e.g. after a long
/// excursion) are not given to the local matcher but to a correlative search
/// (correlative_matcher.h) over a window around the prediction against a submap of the candidate
/// and its neighbouring nodes, then the scan matcher from its peak and the loop-closure quality
/// tests.
///
/// Ridge closures (`ridgeClosures`): a peak that is not distinct because the poses scoring
/// nearly as high lie along one direction of translation at about the same heading (a street
/// whose walls are seen and nothing across them, ridge.h) is used too: refined and tested like
/// a distinct one, but with the refinement's movement and the confirmation compared only across
/// that direction, and its edge's covariance grown by the ridge's spread (its whole length as
/// the standard deviation along it), so that the heading and the offset across come from the
/// closure and the position along it from the chain.
struct WideLoopOptions {
  bool enabled = true;  ///< the plugin clears it when SlamOptions::loopClosure is off
  /// m: a candidate is uncertain when the shortest chain of network edges from the new node to
  /// it (each edge counted by its length; a loop closure links distant times over a short
  /// distance) is at least this long.
  double minDrift = 20;
  double candidateRadius = 8;     ///< m: uncertain candidates within this of the new node
  std::size_t maxCandidates = 1;  ///< nearest uncertain candidates searched per node
  std::size_t everyNodes = 1;     ///< at most one node in this many searches
  std::size_t submapNodes = 5;    ///< nodes on each side of the candidate in its submap
  double submapRadius = 5;        ///< m: submap nodes within this of the candidate
  double sampleStep = 0.05;       ///< m between submap samples along the scan polylines
  double minScore = 0.3;          ///< least correlative score of the peak (0..1)
  /// A peak is distinct when the best pose at least search.peakSeparation away scores below
  /// this fraction of it (long corridors: a false alignment scores almost as high).
  double maxPeakRatio = 0.85;
  /// A wide closure is only used when another one found within this many nodes agrees with it
  /// (0: no confirmation needed).
  std::size_t confirmNodes = 6;
  double confirmDistance = 0.3;              ///< m: largest disagreement of the two closures
  double confirmAngle = mrpt::DEG2RAD(2.0);  ///< rad
  double maxRefinement = 0.3;  ///< m: the matcher's result may move this far from the peak
  double maxRefinementAngle = mrpt::DEG2RAD(3.0);  ///< rad
  bool ridgeClosures = true;    ///< use peaks ambiguous along one direction (see above)
  double ridgeMaxWidth = 0.25;  ///< m: largest rms spread of the plausible poses across it
  double ridgeMaxAngle =
      mrpt::DEG2RAD(3.0);  ///< rad: largest rms heading spread of the plausible poses
  /// A ridge peak the scan matcher cannot refine (too few pairs with the nearest submap node's
  /// scan) is used at the search's pose, with the plausible poses' spread and the search's cells
  /// as its covariance.
  bool ridgeUnrefined = false;
  CorrelativeOptions search;
};

/// Every setting of the SLAM; the initializers are the plugin's defaults (network_slam_params.cpp).
struct SlamOptions {
  NodePolicy nodePolicy = NodePolicy::Distance;
  double nodeDistance = 0.5;               ///< m (NodePolicy::Distance)
  double nodeAngle = mrpt::DEG2RAD(20.0);  ///< rad (NodePolicy::Distance)
  /// Scans with fewer points are not used (the plugin raises it to the matcher's minPairs).
  std::size_t minScanPoints = 20;

  /// Frame-to-node and recent-node matches.
  MatchAcceptance sequential{0.5, 0.1, 0.5, mrpt::DEG2RAD(20.0)};
  /// Loop-closure matches.
  MatchAcceptance loop{0.5, 0.05, 4, mrpt::DEG2RAD(30.0)};
  /// The matcher covariance is multiplied by this before it becomes an edge's (pairs of points
  /// are not independent, so the raw covariance is optimistic).
  double scanCovarianceScale = 10;
  bool odometryEdges = true;
  OdometryModel odometry;

  std::size_t neighbourNodes = 3;  ///< recent nodes (before the previous one) matched too
  double neighbourRadius = 3;      ///< m
  double neighbourMaxAngle = mrpt::DEG2RAD(60.0);  ///< rad, heading difference for overlap

  bool loopClosure = true;
  double loopRadius = 6;              ///< m: candidates within this of the new node's estimate
  double loopMinTravel = 0;           ///< m of path between a candidate and the new node
  std::size_t loopMaxCandidates = 3;  ///< nearest candidates tried per node
  double loopMaxAngle = mrpt::DEG2RAD(60.0);  ///< rad, heading difference for overlap
  std::size_t loopMinNodeGap = 10;            ///< candidates are at least this many nodes back

  WideLoopOptions wide;

  SolverOptions solver;
  /// A loop closure whose match moves the new node this much (m, or rad) from the network's
  /// prediction solves the network at once; smaller ones (a loop kept closed while the robot
  /// drives along known ground) wait until `optimiseEveryNodes` nodes have passed.
  double optimiseMinCorrection = 0.05;
  double optimiseMinCorrectionAngle = mrpt::DEG2RAD(0.5);
  std::size_t optimiseEveryNodes = 10;
  unsigned finalIterations = 50;  ///< iterations of the last solve in finalize() (0: none)
  mrpt::poses::CPose2D initialPose;
};

struct SlamStatistics {
  std::size_t frames = 0, framesWithScan = 0;
  std::size_t frameMatches = 0, frameMatchesAccepted = 0;
  std::size_t neighbourMatches = 0, neighbourMatchesAccepted = 0;
  std::size_t loopCandidates = 0, loopClosures = 0;
  /// Wide-basin searches: run, their peaks rejected as not distinct, their closures accepted.
  std::size_t wideSearches = 0, wideAmbiguous = 0, wideClosures = 0;
  /// Peaks not distinct but a ridge (refined as ridge closures), and ridge closures accepted.
  std::size_t wideRidges = 0, wideRidgeClosures = 0;
  std::size_t wideUnrefined = 0;    ///< ridge closures found at the search's pose (not refined)
  std::size_t wideUnconfirmed = 0;  ///< accepted matches kept waiting for a confirmation
  double wideSeconds = 0, wideMaxSeconds = 0;
  std::size_t optimisations = 0;
  unsigned optimisationIterations = 0;
  // Times are CPU seconds of the calling thread.
  double optimisationSeconds = 0, optimisationMaxSeconds = 0;
  double nodeSeconds = 0, nodeMaxSeconds = 0;    ///< per node update (the whole frame step)
  double frameSeconds = 0, frameMaxSeconds = 0;  ///< per frame step
  double initialChi2 = 0, finalChi2 = 0;         ///< of the last optimisation
  /// Matches rejected, by the first test they failed: the matcher failed (too few pairs),
  /// too few inliers, residual too high, correction of the prediction too large.
  std::size_t rejectedFailed = 0, rejectedInliers = 0, rejectedResidual = 0, rejectedCorrection = 0;
};

/// What one frame step did.
struct FrameOutcome {
  mrpt::poses::CPose2D pose;     ///< world pose of the frame
  bool node = false;             ///< the frame became a node
  bool matched = false;          ///< its scan was matched against the current node and accepted
  bool revised = false;          ///< the network was solved: earlier frame poses changed
  std::size_t loopClosures = 0;  ///< accepted at this frame
  double seconds = 0;            ///< CPU time of this step (calling thread)
};

class NetworkSlam {
 public:
  /// Throws std::invalid_argument on inconsistent options or a missing matcher/solver.
  NetworkSlam(const SlamOptions& options, std::unique_ptr<ScanMatcher> matcher,
              std::unique_ptr<GraphSolver> solver);

  /// One frame: `scan` (robot frame; nullptr or too small: no scan) and the odometry since the
  /// previous frame (none: constant-velocity prediction).
  FrameOutcome process(const Scan2D* scan,
                       const std::optional<mrpt::poses::CPose2D>& odometryIncrement);

  /// Solve the network once more with `finalIterations`; true when poses were revised.
  bool finalize();

  std::size_t frames() const { return frames_.size(); }
  /// World pose of frame `frame` (0-based, processing order) from the current node poses.
  mrpt::poses::CPose2D framePose(std::size_t frame) const;
  /// The node a frame's pose is relative to, if any (frames before the first node: none).
  std::optional<std::size_t> frameNode(std::size_t frame) const;
  const PoseGraph& graph() const { return graph_; }
  /// Node scans (robot frame of their node), by node id.
  const std::vector<std::shared_ptr<const ReferenceScan>>& nodeScans() const { return scans_; }
  const SlamStatistics& statistics() const { return stats_; }
  std::size_t revision() const { return revision_; }
  const SlamOptions& options() const { return options_; }

 private:
  struct FrameRecord {
    std::size_t node;  ///< npos: absolute pose in `relative`
    mrpt::poses::CPose2D relative;
  };
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

  /// Whether a match passes `a`; a rejection is counted by its reason. With `free` (a unit
  /// vector in the reference frame) the correction distance is measured across it only.
  bool accept(const MatchResult& r, const mrpt::poses::CPose2D& prediction,
              const MatchAcceptance& a, const Eigen::Vector2d* free = nullptr);
  /// Information of a scan edge: (scanCovarianceScale * matcher covariance)^-1.
  Eigen::Matrix3d scanInformation(const MatchResult& r) const;
  Eigen::Matrix3d odometryInformation(double distance, double turn) const;
  struct LoopOutcome {
    std::size_t accepted = 0;
    bool large = false;  ///< one of them corrects the prediction by more than the thresholds
  };
  /// Add the new node `id` with its scan and every edge.
  LoopOutcome addNodeEdges(std::size_t id, const Scan2D& scan,
                           const std::optional<MatchResult>& frameMatch);
  /// A wide closure found for a new node, before its confirmation.
  struct WideClosure {
    GraphEdge edge;
    mrpt::poses::CPose2D implied;  ///< the new node's world pose by the closure
    /// Ridge closures: the world direction along which the closure says nothing (unit), and
    /// how far along it the plausible poses reached (m); 0 for a distinct peak.
    Eigen::Vector2d freeDirection{1, 0};
    double freeLength = 0;
  };
  /// The latest wide closure, kept to confirm (or be confirmed by) the next one.
  struct PendingWide {
    std::size_t node;  ///< the new node it was found for
    WideClosure closure;
    bool linked;  ///< already in the network (confirmed)
  };
  /// The wide-basin search for the new node `id` (after its other edges are in).
  /// `uncertain(k)`: node k's prediction is uncertain (see WideLoopOptions::minDrift).
  void wideLoopClosures(std::size_t id, const Scan2D& scan,
                        const std::function<bool(std::size_t)>& uncertain, LoopOutcome& outcome);
  /// The correlative search of node `id`'s scan against candidate `k`'s submap, the peak's
  /// refinement and its tests; nothing when the peak is ambiguous or the refinement fails.
  std::optional<WideClosure> wideMatch(std::size_t id, const Scan2D& scan, std::size_t k);
  /// Link `closure` of node `id` when confirmed (or keep it to confirm a later one); true when
  /// it was linked.
  bool useWideClosure(std::size_t id, const WideClosure& closure, LoopOutcome& outcome);
  /// Whether `later` (of node `id`) agrees with `earlier` and the chain between their nodes:
  /// the heading, and the position once each ridge closure may slide along its free direction
  /// by up to its length.
  bool closuresAgree(const PendingWide& earlier, const WideClosure& later, std::size_t id) const;
  /// Nodes whose shortest edge chain from `from` is shorter than `limit` (m).
  std::vector<char> nodesWithin(std::size_t from, double limit) const;
  /// Add `edge` to the network. `tie`: it also ties its nodes together for nodesWithin() (not
  /// a ridge closure, which leaves their positions along its free direction to the chain).
  void link(const GraphEdge& edge, bool tie = true);
  void optimise(unsigned iterations);

  SlamOptions options_;
  std::unique_ptr<ScanMatcher> matcher_;
  std::unique_ptr<GraphSolver> solver_;
  std::unique_ptr<CorrelativeMatcher> wide_;
  PoseGraph graph_;
  /// Per node: (other node, edge length in m) of each edge that ties them, for nodesWithin().
  std::vector<std::vector<std::pair<std::size_t, double>>> adjacency_;
  std::size_t nextWideNode_ = 0;  ///< the first node id allowed to run a wide search
  std::optional<PendingWide> pendingWide_;
  std::vector<std::shared_ptr<const ReferenceScan>> scans_;
  std::vector<FrameRecord> frames_;
  SlamStatistics stats_;
  std::size_t revision_ = 0;

  // State since the current node.
  mrpt::poses::CPose2D relative_;       ///< last frame relative to the current node
  mrpt::poses::CPose2D lastIncrement_;  ///< last estimated frame-to-frame motion
  mrpt::poses::CPose2D odometrySinceNode_;
  double odometryDistance_ = 0, odometryTurn_ = 0;
  bool haveOdometrySinceNode_ = false;
  mrpt::poses::CPose2D preNodePose_;  ///< absolute pose while no node exists
  std::size_t pendingLoops_ = 0;      ///< loop closures not yet in a network solution
  std::size_t nodesSinceSolution_ = 0;
};

}  // namespace strata::network_slam
