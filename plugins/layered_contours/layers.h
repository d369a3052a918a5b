/// @file layers.h
/// Sec. IV-A of the indoor omnistereo paper: the vertical division of the space into four layers
/// and their 2D maps (5 cm cells): per-layer counts of obstacle voxels (layers 1-3, from the 3D
/// obstacle map), layer 0 from the LRF grid's obstacle cells, the 2D free space, and the images
/// the active contours run on (eq. 7 external energy, eq. 9 free-space distance).
#pragma once

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <opencv2/core.hpp>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace strata::layered_contours {

constexpr int kLayers = 4;

/// A regular 2D raster in the world frame: cell (ix, iy) covers
/// [x0 + ix * cell, x0 + (ix + 1) * cell) x [y0 + iy * cell, ...). Images are indexed (row iy,
/// column ix), so row 0 is the southern edge.
struct Raster {
  double x0 = 0, y0 = 0;  ///< corner of cell (0, 0), metres
  double cell = 0.05;     ///< metres
  int nx = 0, ny = 0;
  bool inside(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < nx && iy < ny; }
  int col(double x) const;  ///< cell column of x (may be outside)
  int row(double y) const;
  double cx(double ix) const { return x0 + (ix + 0.5) * cell; }  ///< x of a cell centre
  double cy(double iy) const { return y0 + (iy + 0.5) * cell; }
};

/// A planar robot pose (world frame): metres, radians.
struct Pose2 {
  double x = 0, y = 0, yaw = 0;
};

/// A 2D point, metres (world frame).
struct Point2 {
  double x = 0, y = 0;
};

/// One 3D point (world frame, z = height above the floor), metres.
struct Point3 {
  double x = 0, y = 0, z = 0;
};

/// How the obstacle image I_obs of eq. 7 is made from a layer's obstacle cells.
enum class ExternalImage {
  Cells,  ///< every obstacle cell (the paper's "binary image of the 2D obstacle map")
  Faces,  ///< only obstacle cells 8-adjacent to the layer's free space (the faces seen from it)
  /// only obstacle cells a horizontal ray from an acquisition position reaches first, within
  /// `visibleRange` (the faces the robot saw; pores behind a desk's front edge are not)
  Visible
};

/// How the Gaussian G of eq. 7 is scaled.
enum class GaussianScale {
  UnitSum,  ///< a normalised kernel (sum 1): G * I_obs is in [0, 1]
  UnitPeak  ///< peak 1: G * I_obs of a lone obstacle cell is 1 at that cell
};

/// Which free space E_free (eq. 9) measures D_2 in.
enum class FreeSpace {
  PerLayer,  ///< LRF free cells without obstacle cells of this layer
  Combined,  ///< LRF free cells without obstacle cells of any layer (the initial segments' map)
  /// Layers 1-3: cells without an obstacle cell of this layer, 4-connected through such cells
  /// to the LRF's free space (so LRF-unknown cells the layer's obstacles do not close off)
  LayerOnly
};

struct LayerOptions {
  double cell = 0.05;  ///< raster cell (Sec. IV-C: one pixel is 5 cm x 5 cm)
  /// Layer bounds (Sec. IV-A): layer 1 = [b0, b1), 2 = [b1, b2), 3 = [b2, b3) of height above
  /// the floor; layer 0 is the LRF (below b0).
  std::array<double, 4> bounds{0.60, 0.85, 1.20, 1.60};
  int minVoxels = 1;        ///< a cell with at least this many voxels is an obstacle cell
  int minClusterCells = 4;  ///< clusters in free space smaller than this are removed (Sec. IV-A)
  /// Holes (4-connected) with fewer cells in a layer's obstacle cells are filled: stereo voxels
  /// leave pores, e.g. in a desk top (not in the paper; 100 cells = 0.25 m2, less than the
  /// footprint of a 30 cm radius robot).
  int minHoleCells = 100;
  double gridOccupied = 0.6;  ///< LRF grid: p(occupied) >= this is an obstacle cell (layer 0)
  double gridFree = 0.4;      ///< LRF grid: p(occupied) <= this is free space
  std::array<double, kLayers> sigma{4.0, 6.0, 6.0, 6.0};  ///< eq. 7 sigma per layer, pixels
  GaussianScale gaussianScale = GaussianScale::UnitSum;
  ExternalImage externalImage = ExternalImage::Visible;
  FreeSpace freeSpace = FreeSpace::LayerOnly;
  double visibleRange = 3.0;  ///< ExternalImage::Visible: reach of the rays (m), the data's 3 m
};

/// The four layers' maps on one raster (the LRF grid's extent at `cell`).
struct LayerMaps {
  Raster raster;
  std::array<cv::Mat, kLayers> counts;    ///< CV_32S voxels per cell (layer 0: 1 = LRF obstacle)
  std::array<cv::Mat, kLayers> obstacle;  ///< CV_8U 1 = obstacle cell (after cluster removal)
  cv::Mat lrfFree;                        ///< CV_8U 1 = free in the LRF grid
  cv::Mat freeSpace;  ///< CV_8U 1 = free in the LRF grid and no obstacle cell in any layer
  std::array<cv::Mat, kLayers> layerFree;     ///< CV_8U the free space E_free uses per layer
  std::array<cv::Mat, kLayers> external;      ///< CV_32F eq. 7: -G * I_obs
  std::array<cv::Mat, kLayers> freeDistance;  ///< CV_32F eq. 9: D_2 in pixels, 0 outside
  std::array<std::size_t, kLayers> voxels{};  ///< voxels binned into each layer
  std::array<std::size_t, kLayers> clustersRemoved{}, cellsRemoved{}, holesFilled{};
  std::size_t voxelsOutside = 0;  ///< voxels outside the raster or every layer's height band
};

/// Build the layer maps. `voxels` are obstacle voxel centres (world frame, z above the floor).
/// Throws std::invalid_argument on inconsistent options or an empty grid (the caller names the
/// file/record/key).
/// `viewpoints` (world frame) are the acquisition positions ExternalImage::Visible casts its rays
/// from (that image needs at least one).
LayerMaps buildLayerMaps(const mrpt::maps::COccupancyGridMap2D& lrf,
                         const std::vector<Point3>& voxels, const LayerOptions& options,
                         const std::vector<Point2>& viewpoints = {});

/// The obstacle cells that a ray from one of `viewpoints` (pixel coordinates, cell centres at
/// integers) reaches first within `rangePixels`: 1 such cell, 0 elsewhere (CV_8U).
cv::Mat visibleObstacles(const cv::Mat& obstacle, const std::vector<cv::Point2d>& viewpoints,
                         double rangePixels);

/// Remove 8-connected clusters of `obstacle` with fewer than `minCells` cells lying entirely in
/// `free`. Returns the number of clusters removed and adds the cells to `cellsRemoved`.
std::size_t removeSmallClusters(cv::Mat& obstacle, const cv::Mat& free, int minCells,
                                std::size_t& cellsRemoved);

/// Fill the 4-connected components of non-obstacle cells with fewer than `minCells` cells.
/// Returns the number of holes filled.
std::size_t fillSmallHoles(cv::Mat& obstacle, int minCells);

/// Eq. 7: -G * image with a Gaussian of `sigma` pixels (zero outside the raster).
cv::Mat externalEnergy(const cv::Mat& obstacleImage, double sigma, GaussianScale scale);

/// Eq. 9's D_2: the distance in pixels from each free cell to the nearest cell that is not
/// free (0 outside the free space).
cv::Mat freeSpaceDistance(const cv::Mat& free);

}  // namespace strata::layered_contours
