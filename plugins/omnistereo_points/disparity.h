/// @file disparity.h
/// Vertical disparity between the two panoramas of an omnidirectional stereo rig (indoor paper,
/// Sec. II-A: "epipolar lines become vertical and in parallel; efficient stereo matching
/// algorithms for the conventional stereo configuration can thus be applied").
///
/// The panoramas are transposed so that image columns (the epipolar lines) become rows; the
/// upper panorama is then OpenCV's left image and the lower one its right image, since a point
/// seen at row v in the upper panorama is seen at row v - d in the lower one (d > 0). OpenCV's
/// StereoSGBM or StereoBM runs on the pair, padded by the disparity range (so that the first
/// rows of the panorama can be matched) and by a few wrapped columns (so that matching is
/// continuous across the azimuth seam u = 0 / u = W - 1).
#pragma once

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <cstddef>
#include <stdexcept>
#include <string>

namespace strata::omnistereo_points {

enum class MatcherKind { Sgbm, Bm };
/// cv::StereoSGBM modes.
enum class SgbmMode { Sgbm, Hh, Sgbm3Way, Hh4 };

/// Every knob of the matchers (OpenCV's names), the consistency checks and the validity limits.
struct MatcherParams {
  MatcherKind kind = MatcherKind::Sgbm;
  int minDisparity = 0;     ///< rows; smallest disparity searched
  int numDisparities = 80;  ///< rows; indoor paper Sec. II-A: "80 in disparity range"
  int blockSize = 5;        ///< pixels, odd; SGBM: >= 1, BM: >= 5
  int p1 = 0;               ///< SGBM smoothness penalty (+-1 px); 0: 8 * blockSize^2
  int p2 = 0;               ///< SGBM smoothness penalty (larger jumps); 0: 32 * blockSize^2
  /// OpenCV's internal left-right check (rows). StereoSGBM (OpenCV 4.6) treats values < 1 as 1,
  /// so it cannot be switched off there; StereoBM: < 0 disables it.
  int disp12MaxDiff = 1;
  int preFilterCap = 63;               ///< clip of the prefiltered image (both matchers)
  int uniquenessRatio = 10;            ///< percent the best cost must beat the second best by
  int speckleWindowSize = 100;         ///< largest speckle (px) removed as noise; 0 disables
  int speckleRange = 2;                ///< disparity variation inside one speckle (px)
  SgbmMode mode = SgbmMode::Sgbm3Way;  // measured faster and more accurate than MODE_SGBM (bench)
  int bmTextureThreshold = 10;         ///< BM: minimum texture in the block
  int bmPreFilterSize = 9;             ///< BM: normalisation window (odd, 5..255)
  bool bmPreFilterXSobel = true;       ///< BM: prefilter by x-Sobel (else normalised response)
  /// Explicit left-right consistency: also match lower -> upper and keep a pixel only when the
  /// two disparities agree within this many rows; < 0 disables.
  double lrCheckTolerance = 1.0;
  /// Wrapped panorama columns added on both azimuth ends before matching.
  int seamPadding = 8;
  /// Disparities below this are rejected (too far to triangulate usefully), rows.
  double minValidDisparity = 1.0;
  /// Subpixel refinement of every accepted disparity (refineSubpixel()): window (odd, pixels;
  /// 0 disables), Gauss-Newton iterations, and the largest shift from OpenCV's value (rows)
  /// beyond which OpenCV's value is kept. Off by default: it removes SGBM's pull towards whole
  /// rows on the analytic cylinder (median error 0.14 -> 0.04 rows) but does not improve the
  /// simulated office (median range error 0.052 m without, 0.055 m with a 7 x 7 window).
  int refineWindow = 0;
  int refineIterations = 4;
  double refineMaxShift = 1.0;
};

/// Thrown for a parameter combination OpenCV would reject, or images that do not fit.
class MatcherError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Checks the parameters; returns an explanation of what is wrong (naming the field) or "".
std::string checkParams(const MatcherParams& p);

/// Continuous refinement of the disparity of pixel (u, v): minimises the zero-mean sum of squared
/// differences between the upper window around (u, v) and the lower one around (u, v - d), the
/// lower image interpolated linearly along the column, by Gauss-Newton from `d`. OpenCV's
/// parabolic interpolation of the matching cost is drawn towards whole rows (0.14 rows median
/// error at a true 10.4 on the analytic cylinder); this removes most of that bias. Returns the
/// refined value, or `d` when the window has no texture or the step leaves `maxShift`.
double refineSubpixel(const cv::Mat& upperGray, const cv::Mat& lowerGray, int u, int v, double d,
                      int window, int iterations, double maxShift);

/// Counts of one matching.
struct MatchStats {
  std::size_t pixels = 0, matched = 0;
  std::size_t rejectedByMatcher = 0;  ///< no disparity from OpenCV (uniqueness, speckles, ...)
  std::size_t rejectedByLrCheck = 0;  ///< explicit left-right check
  std::size_t rejectedOutside = 0;    ///< the match would lie above the lower image
  std::size_t rejectedTooSmall = 0;   ///< below minValidDisparity
  std::size_t refined = 0;            ///< disparities moved by refineSubpixel()
  double msMatching = 0;              ///< wall time of matching, checks and refinement
};

/// The matcher, created once and reused for every pair.
class DisparityMatcher {
 public:
  explicit DisparityMatcher(const MatcherParams& params);
  const MatcherParams& params() const { return params_; }

  /// Disparity of every pixel of the upper panorama (CV_32F, H x W, rows, subpixel = 1/16),
  /// NaN where no valid match exists. Inputs: 8-bit single-channel H x W panoramas, same size.
  /// Throws MatcherError when they are not.
  cv::Mat compute(const cv::Mat& upperGray, const cv::Mat& lowerGray,
                  MatchStats* stats = nullptr) const;

 private:
  /// Raw OpenCV disparity (CV_16S * 16) of `left` against `right`, both W x H (transposed),
  /// cropped back to W x H.
  cv::Mat matchTransposed(const cv::Mat& left, const cv::Mat& right) const;

  MatcherParams params_;
  cv::Ptr<cv::StereoMatcher> matcher_;
};

}  // namespace strata::omnistereo_points
