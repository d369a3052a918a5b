/// @file debug_images.h
/// Pictures for a person to check by eye: the disparity image like the indoor paper's Fig. 2
/// (nearer points brighter), the pixels without a match black.
#pragma once

#include <opencv2/core.hpp>

namespace strata::omnistereo_points {

/// 8-bit picture of a disparity image (CV_32F, NaN: no match): 0 for no match, else
/// 55 + 200 * d / maxDisparity (clamped), so that a match is never black. maxDisparity <= 0:
/// the largest disparity of the image (full contrast).
cv::Mat renderDisparity(const cv::Mat& disparity, double maxDisparity);

/// The upper panorama above its disparity picture (both 8-bit grey, same size).
cv::Mat stackWithPanorama(const cv::Mat& upperGray, const cv::Mat& disparityPicture);

}  // namespace strata::omnistereo_points
