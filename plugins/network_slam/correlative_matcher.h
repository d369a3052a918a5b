/// @file correlative_matcher.h
/// Wide-basin scan alignment by exhaustive correlation, after the idea of Olson (2009,
/// "Real-time correlative scan matching", ICRA): the reference (a node's scan, or a local
/// submap of several) becomes a likelihood field on a grid; every pose of a window
/// (±searchXY in x and y, ±searchAngle in heading around a guess) is scored by the mean field
/// value under the new scan's points; a low-resolution field whose cells hold the maximum of
/// the fine cells they cover bounds the score of a whole block of translations, so that only the
/// blocks that may beat the best pose are evaluated at the fine resolution (Olson's
/// multi-resolution search, Sec. IV).
///
/// Long corridors make wrong alignments almost as good as the right one, so the search also
/// reports the best score of the poses farther than `peakSeparation` from the best one: a caller
/// accepts a peak only when it is distinct (second / best below a ratio).
///
/// Frames: reference points and the result are in the reference robot frame; the new scan is in
/// its own robot frame; the pose is that of the new robot frame in the reference frame.
#pragma once

#include "scan.h"

#include <mrpt/core/bits_math.h>
#include <mrpt/poses/CPose2D.h>

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace strata::network_slam {

/// Every setting of the correlative search (defaults live in the plugin schema).
/// The initializers are network_slam's defaults (network_slam_params.cpp, keys wide_*).
struct CorrelativeOptions {
  double searchXY = 4;                       ///< m, half-width of the translation window (x and y)
  double searchAngle = mrpt::DEG2RAD(16.0);  ///< rad, half-width of the heading window
  double angleStep = mrpt::DEG2RAD(0.5);     ///< rad between headings tried
  double resolution = 0.05;                  ///< m, fine grid cell = translation step
  double coarseStep = 0.4;                   ///< m, side of a block of translations bounded at once
  double sigma = 0.1;                        ///< m, standard deviation of the likelihood field
  double maxRange = 15;       ///< m, new-scan points farther from their robot are not used
  double pointSpacing = 0.2;  ///< m, new-scan points closer than this to the last one kept: dropped
  double peakSeparation = 1.0;  ///< m, a competing peak is at least this far from the best
  /// The search stops when no unevaluated block can score above this fraction of the best
  /// (blocks below cannot change the distinctness test at that ratio; the plugin sets it to
  /// WideLoopOptions::maxPeakRatio).
  double boundRatio = 0.85;
  std::size_t maxBlocks = 3000;  ///< fine-evaluated blocks at most (then: `complete` is false)
};

struct CorrelativeResult {
  bool ok = false;            ///< a pose was scored (enough points, the field is not empty)
  mrpt::poses::CPose2D pose;  ///< best pose of the new scan in the reference frame
  double score = 0;           ///< its mean field value, in [0, 1]
  /// Best score of the local maxima among the evaluated poses at least peakSeparation from
  /// `pose` (0: none).
  double secondScore = 0;
  bool complete = false;  ///< every block that could reach boundRatio * score was evaluated
  /// The best pose lies on the border of the window (x, y or heading): the optimum may lie
  /// beyond, so the peak is no evidence.
  bool atWindowEdge = false;
  /// The poses scoring at least boundRatio * score, as offsets (dx, dy in m, dphi in rad) from
  /// `pose` in the reference frame, the best itself included: one per evaluated block of
  /// translations and heading (its best pose), every such block when `complete`. Their spread
  /// is what the search cannot resolve (ridge.h).
  std::vector<Eigen::Vector3d> plausible;
  std::size_t points = 0;  ///< new-scan points used
  std::size_t blocks = 0;  ///< blocks evaluated at the fine resolution
};

class CorrelativeMatcher {
 public:
  /// Throws std::invalid_argument on inconsistent options.
  explicit CorrelativeMatcher(const CorrelativeOptions& options);

  /// The reference is a set of surface samples in the reference frame (see sampleScan()).
  CorrelativeResult match(const std::vector<Eigen::Vector2d>& reference, const Scan2D& scan,
                          const mrpt::poses::CPose2D& guess) const;

  const CorrelativeOptions& options() const { return options_; }

 private:
  CorrelativeOptions options_;
};

/// Surface samples of `scan` moved by `pose` (its robot frame -> the target frame): the points
/// and, along the joined polyline segments, samples every `step` m.
void sampleScan(const Scan2D& scan, const mrpt::poses::CPose2D& pose, double step,
                std::vector<Eigen::Vector2d>& out);

}  // namespace strata::network_slam
