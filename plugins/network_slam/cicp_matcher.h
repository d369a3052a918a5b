/// @file cicp_matcher.h
/// MRPT's ICP (mrpt::slam::CICP) behind the ScanMatcher interface, the alternative to IDC.
/// The pose is CICP's. The inlier fraction, residual and covariance are computed from the
/// closest-point pairs on the reference polyline exactly as for IDC (match_quality.h,
/// match_covariance.h), so that both matchers are accepted by the same thresholds and weighted
/// alike in the network (CICP's own covariance, from finite differences of its error, is some
/// twenty times larger than the Lu & Milios one on the same scans, which would let odometry pull
/// the network when the matcher is switched).
#pragma once

#include "scan_matcher.h"

#include <mrpt/slam/CICP.h>

namespace strata::network_slam {

/// CICP's settings as the plugin's defaults set them (MRPT's for the keys the plugin does not
/// expose; its quality figure is skipped: the match quality is computed as for IDC).
mrpt::slam::CICP::TConfigParams defaultCicpParams();

/// The initializers are the plugin's defaults (cicp_matcher_params.cpp). `minPairs`,
/// `inlierDistance` and `minSigma` are IDC's (the plugin copies them: one key each).
struct CicpOptions {
  mrpt::slam::CICP::TConfigParams icp = defaultCicpParams();  ///< passed to CICP as is
  std::size_t minPairs = 20;  ///< fewer inlier pairs: the match fails
  /// m: the reference polyline is sampled this densely for CICP (0 = its points only).
  double fillSpacing = 0.05;
  double fillMaxGap = 5.0;      ///< m: gaps up to this long are filled
  double inlierDistance = 0.1;  ///< m, for the quality figures
  double minSigma = 0.01;       ///< m: floor of the residual standard deviation
};

class CicpMatcher : public ScanMatcher {
 public:
  explicit CicpMatcher(const CicpOptions& options);
  MatchResult match(const ReferenceScan& reference, const Scan2D& scan,
                    const mrpt::poses::CPose2D& guess) const override;

 private:
  CicpOptions options_;
  mutable mrpt::slam::CICP icp_;
};

}  // namespace strata::network_slam
