/// @file organise.h
/// Choosing how a scan becomes a range image: the file's own organisation (organised PCD),
/// the profile structure of the point order (profile_detection.h), or an angular grid
/// (angular_grid.h).
#pragma once

#include "angular_grid.h"
#include "profile_detection.h"
#include "range_image.h"

#include <optional>
#include <string>

namespace strata::scan_import {

enum class Organisation {
  None,      ///< no range image
  File,      ///< the file's own organisation (organised PCD), else no range image
  Auto,      ///< the file's organisation, else profiles, else the angular grid
  Profiles,  ///< profiles or a DataError saying why they were not found
  Grid,      ///< always the angular grid
};

struct OrganiseResult {
  std::optional<RangeImage> image;
  std::optional<ProfileStructure> profiles;  ///< when profile detection ran
};

/// The file's own organisation (width x height entries, row-major, row 0 at the top as PCD
/// and cameras write them) as a range image: rows are flipped to count bottom up.
RangeImage imageFromFileOrganisation(const ScanData& scan, const std::vector<ReturnKind>& kinds);

/// Throws DataError (naming scan.file) in Profiles mode when no profile structure is found.
OrganiseResult organiseScan(const ScanData& scan, const std::vector<ReturnKind>& kinds,
                            Organisation mode, const ProfileOptions& profileOptions,
                            const GridOptions& gridOptions);

}  // namespace strata::scan_import
