#include "layers.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace strata::layered_contours {

namespace {
/// floor(v) as an int; far outside any raster (or not finite): -1.
int cellIndex(double v) {
  const double f = std::floor(v);
  return f >= -1e9 && f <= 1e9 ? static_cast<int>(f) : -1;
}
}  // namespace

int Raster::col(double x) const { return cellIndex((x - x0) / cell); }
int Raster::row(double y) const { return cellIndex((y - y0) / cell); }

namespace {

void checkOptions(const LayerOptions& o) {
  if (!(o.cell > 0)) throw std::invalid_argument("the cell size must be positive");
  for (int i = 0; i < 3; ++i)
    if (!(o.bounds[i] < o.bounds[i + 1]))
      throw std::invalid_argument("the layer bounds must increase (layer " + std::to_string(i + 1) +
                                  " is empty)");
  if (!(o.gridFree < o.gridOccupied))
    throw std::invalid_argument("the grid's free threshold must be below its occupied one");
  for (double s : o.sigma)
    if (!(s > 0)) throw std::invalid_argument("every Gaussian sigma must be positive");
  if (o.externalImage == ExternalImage::Visible && !(o.visibleRange > 0))
    throw std::invalid_argument("the visible range must be positive");
}

/// Obstacle cells 8-adjacent to a free cell.
cv::Mat facesOf(const cv::Mat& obstacle, const cv::Mat& free) {
  cv::Mat grown;
  cv::dilate(free, grown, cv::Mat::ones(3, 3, CV_8U));
  cv::Mat faces = obstacle & grown;
  return faces;
}

/// Cells without an obstacle of the layer that are 4-connected (through such cells) to a cell
/// the LRF saw free: the layer's free space as reached from where the robot has been.
cv::Mat reachableFree(const cv::Mat& obstacle, const cv::Mat& lrfFree) {
  cv::Mat open = obstacle == 0;
  cv::Mat labels;
  const int n = cv::connectedComponents(open, labels, 4, CV_32S);
  std::vector<char> reached(static_cast<std::size_t>(n), 0);
  for (int r = 0; r < labels.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    const unsigned char* f = lrfFree.ptr<unsigned char>(r);
    for (int c = 0; c < labels.cols; ++c)
      if (f[c] && l[c] > 0) reached[static_cast<std::size_t>(l[c])] = 1;
  }
  cv::Mat out(obstacle.size(), CV_8U, cv::Scalar(0));
  for (int r = 0; r < labels.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    unsigned char* o = out.ptr<unsigned char>(r);
    for (int c = 0; c < labels.cols; ++c)
      o[c] = l[c] > 0 && reached[static_cast<std::size_t>(l[c])];
  }
  return out;
}

}  // namespace

std::size_t removeSmallClusters(cv::Mat& obstacle, const cv::Mat& free, int minCells,
                                std::size_t& cellsRemoved) {
  if (minCells <= 1 || obstacle.empty()) return 0;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(obstacle, labels, stats, centroids, 8, CV_32S);
  // A cluster is in the free space when none of its cells is outside it.
  std::vector<char> outside(static_cast<std::size_t>(n), 0);
  for (int r = 0; r < obstacle.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    const unsigned char* f = free.ptr<unsigned char>(r);
    for (int c = 0; c < obstacle.cols; ++c)
      if (l[c] > 0 && !f[c]) outside[static_cast<std::size_t>(l[c])] = 1;
  }
  std::vector<char> remove(static_cast<std::size_t>(n), 0);
  std::size_t removed = 0;
  for (int i = 1; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) < minCells && !outside[static_cast<std::size_t>(i)]) {
      remove[static_cast<std::size_t>(i)] = 1;
      ++removed;
      cellsRemoved += static_cast<std::size_t>(stats.at<int>(i, cv::CC_STAT_AREA));
    }
  if (!removed) return 0;
  for (int r = 0; r < obstacle.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    unsigned char* o = obstacle.ptr<unsigned char>(r);
    for (int c = 0; c < obstacle.cols; ++c)
      if (remove[static_cast<std::size_t>(l[c])]) o[c] = 0;
  }
  return removed;
}

std::size_t fillSmallHoles(cv::Mat& obstacle, int minCells) {
  if (minCells <= 1 || obstacle.empty()) return 0;
  cv::Mat open = obstacle == 0;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(open, labels, stats, centroids, 4, CV_32S);
  std::vector<char> fill(static_cast<std::size_t>(n), 0);
  std::size_t filled = 0;
  for (int i = 1; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) < minCells) {
      fill[static_cast<std::size_t>(i)] = 1;
      ++filled;
    }
  if (!filled) return 0;
  for (int r = 0; r < obstacle.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    unsigned char* o = obstacle.ptr<unsigned char>(r);
    for (int c = 0; c < obstacle.cols; ++c)
      if (fill[static_cast<std::size_t>(l[c])]) o[c] = 1;
  }
  return filled;
}

cv::Mat externalEnergy(const cv::Mat& obstacleImage, double sigma, GaussianScale scale) {
  cv::Mat image;
  obstacleImage.convertTo(image, CV_32F);
  const int half = static_cast<int>(std::ceil(4 * sigma));
  cv::Mat blurred;
  cv::GaussianBlur(image, blurred, cv::Size(2 * half + 1, 2 * half + 1), sigma, sigma,
                   cv::BORDER_CONSTANT);
  // Eq. 7: E_external = -G * I_obs.
  const double factor = scale == GaussianScale::UnitPeak ? 2 * M_PI * sigma * sigma : 1.0;
  return blurred * (-factor);
}

cv::Mat visibleObstacles(const cv::Mat& obstacle, const std::vector<cv::Point2d>& viewpoints,
                         double rangePixels) {
  cv::Mat seen(obstacle.size(), CV_8U, cv::Scalar(0));
  // Rays 1/2 pixel apart at the far end, sampled every 1/4 pixel (the nearest cell of each
  // sample): no cell within the range is skipped, but a ray may slip between two obstacle cells
  // that touch only at a corner (stereo cells of one surface often do not touch at all).
  const int directions = std::max(8, static_cast<int>(std::ceil(4 * M_PI * rangePixels)));
  constexpr double kStep = 0.25;
  const int samples = static_cast<int>(std::floor(rangePixels / kStep));
  const double cols = obstacle.cols - 0.5, rows = obstacle.rows - 0.5;
  for (const auto& v : viewpoints) {
    if (!std::isfinite(v.x) || !std::isfinite(v.y)) continue;
    const int vx = static_cast<int>(std::lround(v.x)), vy = static_cast<int>(std::lround(v.y));
    if (vx < 0 || vy < 0 || vx >= obstacle.cols || vy >= obstacle.rows) continue;
    if (obstacle.at<unsigned char>(vy, vx)) continue;  // inside an obstacle: sees nothing
    for (int d = 0; d < directions; ++d) {
      const double a = 2 * M_PI * d / directions;
      const double cx = std::cos(a) * kStep, sy = std::sin(a) * kStep;
      for (int i = 1; i <= samples; ++i) {
        const double px = v.x + cx * i, py = v.y + sy * i;
        if (!(px >= -0.5 && py >= -0.5 && px < cols && py < rows)) break;  // left the raster
        // the nearest cell (round half up; the samples are never negative here)
        const int x = static_cast<int>(px + 0.5), y = static_cast<int>(py + 0.5);
        if (obstacle.at<unsigned char>(y, x)) {
          seen.at<unsigned char>(y, x) = 1;
          break;
        }
      }
    }
  }
  return seen;
}

cv::Mat freeSpaceDistance(const cv::Mat& free) {
  // Distance from each free cell to the nearest zero (non-free) cell, pixels; 0 where not free.
  cv::Mat bounded;
  cv::copyMakeBorder(free, bounded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  cv::Mat d;
  cv::distanceTransform(bounded, d, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  return d(cv::Rect(1, 1, free.cols, free.rows)).clone();
}

LayerMaps buildLayerMaps(const mrpt::maps::COccupancyGridMap2D& lrf,
                         const std::vector<Point3>& voxels, const LayerOptions& o,
                         const std::vector<Point2>& viewpoints) {
  checkOptions(o);
  if (o.externalImage == ExternalImage::Visible && viewpoints.empty())
    throw std::invalid_argument("the visible obstacle image needs at least one viewpoint");
  LayerMaps m;
  Raster& r = m.raster;
  r.cell = o.cell;
  r.x0 = lrf.getXMin();
  r.y0 = lrf.getYMin();
  r.nx = static_cast<int>(std::floor((lrf.getXMax() - lrf.getXMin()) / o.cell + 1e-9));
  r.ny = static_cast<int>(std::floor((lrf.getYMax() - lrf.getYMin()) / o.cell + 1e-9));
  if (r.nx < 3 || r.ny < 3) throw std::invalid_argument("the LRF grid is smaller than 3 x 3 cells");
  if (static_cast<double>(r.nx) * r.ny > 4e8)
    throw std::invalid_argument("the LRF grid's extent needs more than 4e8 cells at this size");

  // The LRF grid sampled at the centres of the raster's cells.
  cv::Mat lrfObstacle(r.ny, r.nx, CV_8U, cv::Scalar(0));
  m.lrfFree = cv::Mat(r.ny, r.nx, CV_8U, cv::Scalar(0));
  for (int iy = 0; iy < r.ny; ++iy)
    for (int ix = 0; ix < r.nx; ++ix) {
      const int gx = lrf.x2idx(r.cx(ix)), gy = lrf.y2idx(r.cy(iy));
      if (gx < 0 || gy < 0 || gx >= static_cast<int>(lrf.getSizeX()) ||
          gy >= static_cast<int>(lrf.getSizeY()))
        continue;
      const double pOcc = 1.0 - lrf.getCell(gx, gy);
      if (pOcc >= o.gridOccupied) lrfObstacle.at<unsigned char>(iy, ix) = 1;
      if (pOcc <= o.gridFree) m.lrfFree.at<unsigned char>(iy, ix) = 1;
    }

  // Layers 1-3: obstacle voxels projected into per-layer count maps (Sec. IV-A).
  for (int l = 0; l < kLayers; ++l) m.counts[l] = cv::Mat(r.ny, r.nx, CV_32S, cv::Scalar(0));
  lrfObstacle.convertTo(m.counts[0], CV_32S);
  for (const auto& v : voxels) {
    int layer = -1;
    for (int l = 1; l <= 3; ++l)
      if (v.z >= o.bounds[l - 1] && v.z < o.bounds[l]) layer = l;
    const int ix = r.col(v.x), iy = r.row(v.y);
    if (layer < 0 || !r.inside(ix, iy)) {
      ++m.voxelsOutside;
      continue;
    }
    ++m.counts[layer].at<int>(iy, ix);
    ++m.voxels[layer];
  }
  m.obstacle[0] = lrfObstacle;
  for (int l = 1; l < kLayers; ++l) {
    m.obstacle[l] = m.counts[l] >= o.minVoxels;  // 255 / 0
    m.obstacle[l] /= 255;
    m.clustersRemoved[l] =
        removeSmallClusters(m.obstacle[l], m.lrfFree, o.minClusterCells, m.cellsRemoved[l]);
    m.holesFilled[l] = fillSmallHoles(m.obstacle[l], o.minHoleCells);
  }

  std::vector<cv::Point2d> viewPixels;  // cell centres at integer coordinates
  for (const auto& v : viewpoints)
    viewPixels.emplace_back((v.x - r.x0) / r.cell - 0.5, (v.y - r.y0) / r.cell - 0.5);

  // The 2D free space: free for the LRF and no obstacle in any layer.
  m.freeSpace = m.lrfFree.clone();
  for (int l = 1; l < kLayers; ++l) m.freeSpace.setTo(0, m.obstacle[l]);
  for (int l = 0; l < kLayers; ++l) {
    if (o.freeSpace == FreeSpace::Combined) {
      m.layerFree[l] = m.freeSpace;
    } else if (o.freeSpace == FreeSpace::LayerOnly && l > 0) {
      m.layerFree[l] = reachableFree(m.obstacle[l], m.lrfFree);
    } else {
      m.layerFree[l] = m.lrfFree.clone();
      m.layerFree[l].setTo(0, m.obstacle[l]);
    }
    const cv::Mat image = o.externalImage == ExternalImage::Faces
                              ? facesOf(m.obstacle[l], m.layerFree[l])
                          : o.externalImage == ExternalImage::Visible
                              ? visibleObstacles(m.obstacle[l], viewPixels, o.visibleRange / o.cell)
                              : m.obstacle[l];
    m.external[l] = externalEnergy(image, o.sigma[l], o.gaussianScale);
    m.freeDistance[l] = freeSpaceDistance(m.layerFree[l]);
  }
  return m;
}

}  // namespace strata::layered_contours
