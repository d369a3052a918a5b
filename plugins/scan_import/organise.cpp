#include "organise.h"

#include <strata/errors.h>

#include <cmath>

namespace strata::scan_import {

RangeImage imageFromFileOrganisation(const ScanData& scan, const std::vector<ReturnKind>& kinds) {
  RangeImage image;
  image.resize(scan.height, scan.width, scan.points.size());
  image.method = "file";
  for (std::size_t r = 0; r < scan.height; ++r)
    for (std::size_t c = 0; c < scan.width; ++c) {
      const std::size_t i = r * scan.width + c;
      const auto& p = scan.points[i];
      const double dx = p.x - scan.origin.x, dy = p.y - scan.origin.y, dz = p.z - scan.origin.z;
      const float range = kinds[i] == ReturnKind::Valid
                              ? static_cast<float>(std::sqrt(dx * dx + dy * dy + dz * dz))
                              : 0.0f;
      placeEntry(image, scan.height - 1 - r, c, static_cast<std::int32_t>(i), kinds[i], range);
    }
  return image;
}

OrganiseResult organiseScan(const ScanData& scan, const std::vector<ReturnKind>& kinds,
                            Organisation mode, const ProfileOptions& po, const GridOptions& go) {
  OrganiseResult out;
  if (mode == Organisation::None) return out;
  if ((mode == Organisation::Auto || mode == Organisation::File) && scan.organised()) {
    out.image = imageFromFileOrganisation(scan, kinds);
    return out;
  }
  if (mode == Organisation::File) return out;
  if (mode == Organisation::Auto || mode == Organisation::Profiles) {
    RangeImage image;
    out.profiles = detectProfiles(scan, kinds, po, image);
    if (out.profiles->ok) {
      out.image = std::move(image);
      return out;
    }
    if (mode == Organisation::Profiles)
      throw DataError(scan.file, DataError::kNoRecord,
                      "no profile structure in the point order (" + out.profiles->failure +
                          "); use organise = grid or auto");
  }
  RangeImage image;
  if (binIntoGrid(scan, kinds, go, image)) out.image = std::move(image);
  return out;
}

}  // namespace strata::scan_import
