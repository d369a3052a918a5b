/// @file observations.h
/// The test data of one frame as the core's plain inputs: local-map points from the LRF scan
/// (layer 0) and from the omnistereo point cloud (layers 1..3), and the upper panorama as RGB.
#pragma once

#include "geometry_matching.h"
#include "model_files.h"

#include <mrpt/img/CImage.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservation3DRangeScan.h>

#include <vector>

namespace strata::model_localizer {

/// The valid returns of a 2D scan in the robot frame (through scan.sensorPose), all in layer 0
/// (Sec. IV-A: the layer below 0.60 m comes from the LRF). Invalid beams are left out.
std::vector<LocalPoint> lrfPoints(const mrpt::obs::CObservation2DRangeScan& scan);

/// The points of an omnistereo CObservation3DRangeScan (points3D in the sensor frame,
/// sensorPose = the upper camera on the robot) in the robot frame, each with the layer of its
/// height (GeometryOptions::stereoLayer); points outside layers 1..3 are left out. Every
/// `stride`-th point is used. Throws std::invalid_argument when the scan has no points3D.
std::vector<LocalPoint> stereoPoints(const mrpt::obs::CObservation3DRangeScan& scan,
                                     const GeometryOptions& options, int stride = 1);

/// An 8-bit colour or grey CImage as RGB (std::runtime_error for other formats).
RgbImage toRgb(const mrpt::img::CImage& image);

}  // namespace strata::model_localizer
