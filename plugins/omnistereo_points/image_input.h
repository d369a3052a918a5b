/// @file image_input.h
/// A panorama of a CObservationStereoImages as the 8-bit grey cv::Mat the matchers take.
#pragma once

#include <mrpt/img/CImage.h>

#include <opencv2/core.hpp>

namespace strata::omnistereo_points {

/// Grey copy of `image` (grey, RGB or BGR, 8 bits per channel). Loads an externally stored
/// image first. Throws std::runtime_error (with MRPT's message for a missing external file)
/// when the image is empty or of another depth.
cv::Mat toGray(const mrpt::img::CImage& image);

}  // namespace strata::omnistereo_points
