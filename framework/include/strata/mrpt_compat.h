/// @file mrpt_compat.h
/// Repairs of MRPT objects read back from a rawlog, for defects of the MRPT release Strata builds
/// on (Debian's 2.5.8). Every reader of rawlogs in Strata applies them (rawlog_source does), so
/// plugins see an observation exactly as it was written.
#pragma once

#include <mrpt/obs/CObservation.h>
#include <mrpt/obs/CObservation3DRangeScan.h>

#include <cstddef>

namespace strata {

/// MRPT 2.5.8 deserialises CObservation3DRangeScan::rangeImageOtherLayers with rows and columns
/// swapped (serializeTo writes cols, rows; serializeFrom reads rows, cols), the values staying
/// in their row-major order. Gives every layer whose shape is the range image's transposed the
/// range image's shape again (same values, same order). Returns how many layers it reshaped;
/// harmless on a scan that never went through a rawlog (and on a fixed MRPT).
std::size_t restoreRangeImageLayerShapes(mrpt::obs::CObservation3DRangeScan& scan);

/// All repairs that apply to `obs` (a no-op for classes without a known defect). Returns the
/// number of fields changed.
std::size_t repairDeserialized(mrpt::obs::CObservation& obs);

}  // namespace strata
