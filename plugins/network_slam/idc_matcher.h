/// @file idc_matcher.h
/// Iterative Dual Correspondence (IDC) scan matching, after Lu & Milios (1997a, "Robot pose
/// estimation in unknown environments by matching 2D range scans", J. Intelligent and Robotic
/// Systems 18:249-275, Sec. 4).
///
/// Each iteration moves the new scan by the current estimate and pairs every point twice:
/// - closest-point rule: the nearest point of the reference polyline;
/// - matching-range-point rule: the point of the reference polyline, within ±B_w(t) of the
///   point's polar angle, whose range is closest to the point's range (a rotation about the
///   reference origin keeps ranges and shifts angles, so these pairs measure the rotation).
/// Both pair sets are solved in closed form (point_alignment.h); the iteration keeps the
/// translation of the closest-point solution and the rotation of the matching-range-point
/// solution (Sec. 4.3, "combining the two rules"). The rotation window shrinks as
/// B_w(t) = max(B_min, B_w(0) e^{-a t}), and pairs farther apart than D(t) = max(D_min,
/// D(0) e^{-a t}) are rejected as outliers. An optional final phase of closest-point-only
/// iterations at D_min polishes the result (the "extended IDC" of the urban paper is not
/// specified further). The covariance is Lu & Milios' (1997b) from the final closest-point pairs
/// (match_covariance.h); the quality is that of match_quality.h.
#pragma once

#include "scan_matcher.h"

#include <mrpt/core/bits_math.h>

namespace strata::network_slam {

/// Every setting of IDC; the initializers are the plugin's defaults (idc_matcher_params.cpp).
struct IdcOptions {
  unsigned maxIterations = 60;                 ///< IDC iterations (both rules)
  double initialWindow = mrpt::DEG2RAD(20.0);  ///< rad, B_w(0)
  double minWindow = mrpt::DEG2RAD(1.0);       ///< rad, B_min
  double decay = 0.2;                          ///< a: per-iteration exponent of window and distance
  double initialPairDistance = 1.5;            ///< m, D(0)
  double minPairDistance = 0.1;                ///< m, D_min
  std::size_t minPairs = 20;                   ///< fewer closest-point pairs: the match fails
  double stopTranslation = 1e-4;  ///< m: an iteration moving less (and turning less) stops
  double stopRotation = mrpt::DEG2RAD(0.005);  ///< rad
  unsigned finalClosestPointIterations = 10;   ///< polishing iterations (0 = none)
  bool rejectFreeEnds = true;   ///< drop closest-point pairs at a free end of the polyline
  double inlierDistance = 0.1;  ///< m: quality and covariance pairs are those within this
  double minSigma = 0.01;       ///< m: floor of the residual standard deviation (covariance)
};

class IdcMatcher : public ScanMatcher {
 public:
  /// Throws std::invalid_argument on inconsistent options.
  explicit IdcMatcher(const IdcOptions& options);
  MatchResult match(const ReferenceScan& reference, const Scan2D& scan,
                    const mrpt::poses::CPose2D& guess) const override;
  const IdcOptions& options() const { return options_; }

 private:
  IdcOptions options_;
};

}  // namespace strata::network_slam
