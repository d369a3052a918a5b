/// @file scan_pipeline.h
/// What the scan_import sources do with a scan once a reader returned it (uos_source and
/// pointcloud_source): classify the returns, organise a range image and build both MRPT
/// observations. The scan fuzz targets run it on every scan a reader accepts, so that values a
/// reader lets through (huge, tiny or non-finite coordinates) are fuzzed where they are used.
#pragma once

#include "scan_import/observations.h"
#include "scan_import/organise.h"
#include "scan_import/return_filter.h"
#include "scan_import/scan_data.h"

#include <strata/errors.h>

namespace strata::fuzz {

/// Runs the sources' processing of one scan. Throws only what those steps document
/// (strata::DataError).
inline void processScan(const scan_import::ScanData& scan) {
  using namespace scan_import;
  if (scan.points.empty()) return;
  ReturnCounts counts;
  const std::vector<ReturnKind> kinds = classifyReturns(scan, ReturnFilterOptions{}, counts);
  const OrganiseResult organised =
      organiseScan(scan, kinds, Organisation::Auto, ProfileOptions{}, GridOptions{});
  ObservationOptions options;
  (void)makePointCloud(scan, kinds, options);
  if (organised.image) (void)makeRangeScan(scan, kinds, *organised.image, options);
}

}  // namespace strata::fuzz
