#include "debug_images.h"

#include <algorithm>
#include <cmath>

namespace strata::omnistereo_points {

cv::Mat renderDisparity(const cv::Mat& disparity, double maxDisparity) {
  cv::Mat out(disparity.size(), CV_8U, cv::Scalar(0));
  if (maxDisparity <= 0)
    for (int r = 0; r < disparity.rows; ++r)
      for (int c = 0; c < disparity.cols; ++c)
        if (disparity.at<float>(r, c) > maxDisparity) maxDisparity = disparity.at<float>(r, c);
  const double scale = maxDisparity > 0 ? 200.0 / maxDisparity : 0.0;
  for (int r = 0; r < disparity.rows; ++r) {
    const float* in = disparity.ptr<float>(r);
    auto* o = out.ptr<std::uint8_t>(r);
    for (int c = 0; c < disparity.cols; ++c)
      if (in[c] > 0)
        o[c] = static_cast<std::uint8_t>(std::clamp(55.0 + scale * in[c], 55.0, 255.0));
  }
  return out;
}

cv::Mat stackWithPanorama(const cv::Mat& upperGray, const cv::Mat& disparityPicture) {
  cv::Mat out;
  cv::vconcat(upperGray, disparityPicture, out);
  return out;
}

}  // namespace strata::omnistereo_points
