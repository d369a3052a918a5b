#include "strata/mrpt_compat.h"

#include <algorithm>

namespace strata {

std::size_t restoreRangeImageLayerShapes(mrpt::obs::CObservation3DRangeScan& scan) {
  const auto rows = scan.rangeImage.rows(), cols = scan.rangeImage.cols();
  if (rows == cols) return 0;  // a square layer reads back in its own shape
  std::size_t fixed = 0;
  for (auto& [name, layer] : scan.rangeImageOtherLayers) {
    if (layer.rows() != cols || layer.cols() != rows) continue;
    mrpt::math::CMatrix_u16 m(rows, cols);
    std::copy(layer.data(), layer.data() + layer.size(), m.data());
    layer = std::move(m);
    ++fixed;
  }
  return fixed;
}

std::size_t repairDeserialized(mrpt::obs::CObservation& obs) {
  if (auto* scan = dynamic_cast<mrpt::obs::CObservation3DRangeScan*>(&obs))
    return restoreRangeImageLayerShapes(*scan);
  return 0;
}

}  // namespace strata
