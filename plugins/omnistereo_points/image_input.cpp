#include "image_input.h"

#include <opencv2/imgproc.hpp>

#include <stdexcept>
#include <string>

namespace strata::omnistereo_points {

cv::Mat toGray(const mrpt::img::CImage& image) {
  if (image.isExternallyStored()) image.forceLoad();  // throws when the file is missing
  cv::Mat m;
  image.asCvMat(m, mrpt::img::SHALLOW_COPY);
  if (m.empty()) throw std::runtime_error("the image is empty");
  if (m.depth() != CV_8U)
    throw std::runtime_error("the image has " + std::to_string(8 * m.elemSize1()) +
                             "-bit channels; 8-bit grey or colour images are expected");
  cv::Mat gray;
  switch (m.channels()) {
    case 1:
      gray = m.clone();
      break;
    case 3:
      cv::cvtColor(m, gray,
                   image.getChannelsOrder() == "RGB" ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
      break;
    case 4:
      cv::cvtColor(m, gray, cv::COLOR_BGRA2GRAY);
      break;
    default:
      throw std::runtime_error("the image has " + std::to_string(m.channels()) +
                               " channels; grey or colour images are expected");
  }
  return gray;
}

}  // namespace strata::omnistereo_points
