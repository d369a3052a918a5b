/// @file contours.h
/// The whole of Sec. IV of the indoor omnistereo paper on plain inputs: layer maps (IV-A),
/// initial plane segments (IV-B), active contour refinement (IV-C), and the results as vertical
/// plane segments, a CSV file and Fig. 7-like pictures.
#pragma once

#include "active_contour.h"
#include "initial_segments.h"
#include "layers.h"

#include <mrpt/math/TPolygon3D.h>

#include <array>
#include <string>
#include <vector>

namespace strata::layered_contours {

struct ContourOptions {
  LayerOptions layers;
  InitialOptions initial;
  AcmOptions acm;
};

/// One vertical plane segment of a layer's contour: the 2D segment p0 -> p1 (world frame,
/// metres) extruded over the layer's height band [zMin, zMax) above the floor.
struct PlaneSegment {
  int layer = 0;
  int chain = 0;  ///< contour of the layer (left chain's pieces first, then the right one's)
  int index = 0;  ///< segment index within the chain
  Point2 p0, p1;
  double zMin = 0, zMax = 0;
};

struct ContourResult {
  LayerMaps maps;
  Chains initial;  ///< control points of the initial segments (pixels), shared by all layers
  std::array<Chains, kLayers> final;
  AcmStats stats;
  std::array<double, 2> energy{};  ///< eq. 3 total with the second weights: initial, final
};

/// Height band of a layer (layer 0: from 0 to bounds[0]).
std::pair<double, double> layerBand(const LayerOptions& o, int layer);

/// Run Sec. IV. Throws std::invalid_argument on bad inputs (non-finite poses or options).
ContourResult computeContours(const mrpt::maps::COccupancyGridMap2D& lrf,
                              const std::vector<Point3>& voxels,
                              const std::vector<Pose2>& trajectory, const ContourOptions& o);

/// The segments of chains in pixel coordinates, as world-frame plane segments of `layer`.
std::vector<PlaneSegment> toSegments(const std::array<Chains, kLayers>& layers,
                                     const Raster& raster, const LayerOptions& o);

/// A vertical quad (p0 zMin, p1 zMin, p1 zMax, p0 zMax) per segment.
std::vector<mrpt::math::TPolygon3D> toPolygons(const std::vector<PlaneSegment>& segments);

/// Pixel chains -> world points (cell centres), and back (nearest cell).
Point2 toWorld(const Raster& r, const cv::Point& p);
cv::Point toPixel(const Raster& r, const Point2& p);

/// CSV text: stage,layer,chain,segment,x0,y0,x1,y1,z_min,z_max (metres), stage = initial/final.
std::string segmentsCsv(const std::vector<PlaneSegment>& initial,
                        const std::vector<PlaneSegment>& final);

/// A Fig. 7-like picture of one layer: the LRF free space grey, the layer's obstacle cells black,
/// the rest white,
/// initial segments blue, final ones red; north up, `scale` pixels per cell. BGR 8-bit.
cv::Mat layerPicture(const ContourResult& r, int layer, int scale, const std::string& caption);

}  // namespace strata::layered_contours
