#include "disparity.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

namespace strata::omnistereo_points {

std::string checkParams(const MatcherParams& p) {
  if (p.numDisparities <= 0 || p.numDisparities % 16 != 0)
    return "num_disparities must be a positive multiple of 16 (OpenCV), got " +
           std::to_string(p.numDisparities);
  if (p.minDisparity < 0) return "min_disparity must be >= 0 (disparities are positive)";
  if (p.blockSize % 2 == 0) return "block_size must be odd";
  if (p.kind == MatcherKind::Bm && (p.blockSize < 5 || p.blockSize > 255))
    return "block_size must be 5..255 for StereoBM";
  if (p.kind == MatcherKind::Sgbm && p.p1 > 0 && p.p2 > 0 && p.p2 <= p.p1)
    return "p2 must be larger than p1 (SGBM)";
  if (p.kind == MatcherKind::Bm &&
      (p.bmPreFilterSize < 5 || p.bmPreFilterSize > 255 || p.bmPreFilterSize % 2 == 0))
    return "bm_prefilter_size must be odd, 5..255";
  if (p.kind == MatcherKind::Bm && (p.preFilterCap < 1 || p.preFilterCap > 63))
    return "prefilter_cap must be 1..63 for StereoBM";
  if (p.refineWindow < 0 || (p.refineWindow > 0 && p.refineWindow % 2 == 0))
    return "refine_window must be 0 (off) or odd";
  return "";
}

double refineSubpixel(const cv::Mat& upper, const cv::Mat& lower, int u, int v, double d,
                      int window, int iterations, double maxShift) {
  const int H = upper.rows, W = upper.cols, r = window / 2;
  const int n = (2 * r + 1) * (2 * r + 1);
  std::vector<double> a(static_cast<std::size_t>(n)), b(a.size()), g(a.size());
  double x = d;
  for (int it = 0; it < iterations; ++it) {
    int k = 0;
    double meanA = 0, meanB = 0, meanG = 0;
    for (int dv = -r; dv <= r; ++dv) {
      const int vu = std::clamp(v + dv, 0, H - 1);
      const double y = vu - x;  // row in the lower image
      const int y0 = static_cast<int>(std::floor(y));
      if (y0 < 1 || y0 + 2 > H - 1) return d;  // window leaves the lower image
      const double t = y - y0;
      for (int du = -r; du <= r; ++du, ++k) {
        const int c = (u + du + W) % W;
        const double l0 = lower.at<std::uint8_t>(y0, c), l1 = lower.at<std::uint8_t>(y0 + 1, c);
        const double lm = lower.at<std::uint8_t>(y0 - 1, c), l2 = lower.at<std::uint8_t>(y0 + 2, c);
        a[k] = upper.at<std::uint8_t>(vu, c);
        b[k] = (1 - t) * l0 + t * l1;
        // d(lower)/dy from central differences interpolated linearly (smooth across rows).
        g[k] = (1 - t) * 0.5 * (l1 - lm) + t * 0.5 * (l2 - l0);
        meanA += a[k];
        meanB += b[k];
        meanG += g[k];
      }
    }
    meanA /= n;
    meanB /= n;
    meanG /= n;
    double num = 0, den = 0;
    for (int i = 0; i < n; ++i) {
      const double res = (a[i] - meanA) - (b[i] - meanB);  // residual; d res / d x = +J
      const double jac = g[i] - meanG;                     // d b / d y, and dy/dx = -1
      num += res * jac;
      den += jac * jac;
    }
    if (den < 1e-6 * n) return d;    // no texture along the column
    const double step = -num / den;  // Gauss-Newton: min sum (res + J step)^2
    x += step;
    if (std::abs(x - d) > maxShift) return d;
    if (std::abs(step) < 1e-3) break;
  }
  return x;
}

DisparityMatcher::DisparityMatcher(const MatcherParams& params) : params_(params) {
  const std::string why = checkParams(params_);
  if (!why.empty()) throw MatcherError(why);
  const int bs = params_.blockSize;
  if (params_.kind == MatcherKind::Sgbm) {
    int mode = cv::StereoSGBM::MODE_SGBM;
    switch (params_.mode) {
      case SgbmMode::Sgbm:
        mode = cv::StereoSGBM::MODE_SGBM;
        break;
      case SgbmMode::Hh:
        mode = cv::StereoSGBM::MODE_HH;
        break;
      case SgbmMode::Sgbm3Way:
        mode = cv::StereoSGBM::MODE_SGBM_3WAY;
        break;
      case SgbmMode::Hh4:
        mode = cv::StereoSGBM::MODE_HH4;
        break;
    }
    matcher_ = cv::StereoSGBM::create(
        params_.minDisparity, params_.numDisparities, bs, params_.p1 > 0 ? params_.p1 : 8 * bs * bs,
        params_.p2 > 0 ? params_.p2 : 32 * bs * bs, params_.disp12MaxDiff, params_.preFilterCap,
        params_.uniquenessRatio, params_.speckleWindowSize, params_.speckleRange, mode);
  } else {
    auto bm = cv::StereoBM::create(params_.numDisparities, bs);
    bm->setMinDisparity(params_.minDisparity);
    bm->setDisp12MaxDiff(params_.disp12MaxDiff);
    bm->setPreFilterCap(params_.preFilterCap);
    bm->setPreFilterSize(params_.bmPreFilterSize);
    bm->setPreFilterType(params_.bmPreFilterXSobel ? cv::StereoBM::PREFILTER_XSOBEL
                                                   : cv::StereoBM::PREFILTER_NORMALIZED_RESPONSE);
    bm->setTextureThreshold(params_.bmTextureThreshold);
    bm->setUniquenessRatio(params_.uniquenessRatio);
    bm->setSpeckleWindowSize(params_.speckleWindowSize);
    bm->setSpeckleRange(params_.speckleRange);
    matcher_ = bm;
  }
}

cv::Mat DisparityMatcher::matchTransposed(const cv::Mat& left, const cv::Mat& right) const {
  // Rows of the transposed images are panorama columns (azimuth): wrap them across the seam.
  // Columns are panorama rows (the epipolar lines): OpenCV leaves the first
  // minDisparity + numDisparities columns without a disparity, so pad them in front.
  const int seam = std::min(params_.seamPadding, left.rows);
  const int front = params_.minDisparity + params_.numDisparities;
  cv::Mat l, r, lp, rp, disp;
  cv::copyMakeBorder(left, l, seam, seam, 0, 0, cv::BORDER_WRAP);
  cv::copyMakeBorder(right, r, seam, seam, 0, 0, cv::BORDER_WRAP);
  cv::copyMakeBorder(l, lp, 0, 0, front, 0, cv::BORDER_REPLICATE);
  cv::copyMakeBorder(r, rp, 0, 0, front, 0, cv::BORDER_REPLICATE);
  matcher_->compute(lp, rp, disp);
  return disp(cv::Rect(front, seam, left.cols, left.rows)).clone();
}

cv::Mat DisparityMatcher::compute(const cv::Mat& upperGray, const cv::Mat& lowerGray,
                                  MatchStats* stats) const {
  if (upperGray.empty() || upperGray.type() != CV_8UC1 || lowerGray.type() != CV_8UC1)
    throw MatcherError("the panoramas must be 8-bit single-channel images");
  if (upperGray.size() != lowerGray.size())
    throw MatcherError("the two panoramas differ in size (" + std::to_string(upperGray.cols) +
                       " x " + std::to_string(upperGray.rows) + " and " +
                       std::to_string(lowerGray.cols) + " x " + std::to_string(lowerGray.rows) +
                       ")");
  const int H = upperGray.rows, W = upperGray.cols;
  const auto t0 = std::chrono::steady_clock::now();
  const cv::Mat ut = upperGray.t(), lt = lowerGray.t();
  const cv::Mat left = matchTransposed(ut, lt);  // W x H: (u, v_upper) -> 16 d
  cv::Mat right;                                 // W x H: (u, v_lower) -> 16 d
  const bool lr = params_.lrCheckTolerance >= 0;
  if (lr) {
    // Lower -> upper: flip the epipolar lines so that the lower image becomes the left one
    // with positive disparities (v_upper = v_lower + d).
    cv::Mat lf, uf;
    cv::flip(lt, lf, 1);
    cv::flip(ut, uf, 1);
    cv::flip(matchTransposed(lf, uf), right, 1);
  }
  MatchStats s;
  s.pixels = static_cast<std::size_t>(W) * H;
  const short invalidBelow = static_cast<short>(params_.minDisparity * 16);
  cv::Mat out(H, W, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  for (int u = 0; u < W; ++u) {
    const short* lrow = left.ptr<short>(u);
    const short* rrow = lr ? right.ptr<short>(u) : nullptr;
    for (int v = 0; v < H; ++v) {
      const short raw = lrow[v];
      if (raw < invalidBelow || raw <= 0) {
        ++s.rejectedByMatcher;
        continue;
      }
      const double d = raw / 16.0;
      const double vLower = v - d;
      if (vLower < -0.5) {
        ++s.rejectedOutside;
        continue;
      }
      if (d < params_.minValidDisparity) {
        ++s.rejectedTooSmall;
        continue;
      }
      if (lr) {
        const int vl = std::clamp(static_cast<int>(std::lround(vLower)), 0, H - 1);
        const short back = rrow[vl];
        if (back < invalidBelow || back <= 0 ||
            std::abs(back / 16.0 - d) > params_.lrCheckTolerance) {
          ++s.rejectedByLrCheck;
          continue;
        }
      }
      double value = d;
      if (params_.refineWindow > 0) {
        value = refineSubpixel(upperGray, lowerGray, u, v, d, params_.refineWindow,
                               params_.refineIterations, params_.refineMaxShift);
        s.refined += value != d;
      }
      out.at<float>(v, u) = static_cast<float>(value);
      ++s.matched;
    }
  }
  s.msMatching =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (stats) *stats = s;
  return out;
}

}  // namespace strata::omnistereo_points
