#include <strata/grid/cost_grid.h>

#include <strata/grid/distance_transform.h>

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace strata::grid {

std::string CostParams::check() const {
  std::ostringstream why;
  if (!(occupiedThreshold > 0 && occupiedThreshold < 1))
    why << "the obstacle threshold must be in (0, 1); ";
  if (!(freeThreshold > 0 && freeThreshold < 1)) why << "the free threshold must be in (0, 1); ";
  if (freeThreshold > occupiedThreshold)
    why << "the free threshold (" << freeThreshold << ") is above the obstacle threshold ("
        << occupiedThreshold << "); ";
  if (!(robotRadius >= 0) || !std::isfinite(robotRadius)) why << "robot radius must be >= 0; ";
  if (!(avoidWidth >= 0) || !std::isfinite(avoidWidth)) why << "avoid width must be >= 0; ";
  if (!(avoidCost >= 0) || !std::isfinite(avoidCost)) why << "avoid cost must be >= 0; ";
  if (!(unknownCost >= 0) || !std::isfinite(unknownCost)) why << "unknown cost must be >= 0; ";
  std::string s = why.str();
  if (s.size() >= 2) s.resize(s.size() - 2);
  return s;
}

bool namesCostGrid(const std::string& product) {
  static const std::string suffix = ".costgrid";
  return product.size() > suffix.size() &&
         product.compare(product.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool CostGrid::containsPoint(double x, double y) const {
  return std::isfinite(x) && std::isfinite(y) && x >= xMin_ && y >= yMin_ && x < xMax() &&
         y < yMax();
}

void CostGrid::cellOf(double x, double y, int& cx, int& cy) const {
  cx = static_cast<int>(std::floor((x - xMin_) / resolution_));
  cy = static_cast<int>(std::floor((y - yMin_) / resolution_));
}

CostGrid CostGrid::fromOccupancy(const mrpt::maps::COccupancyGridMap2D& map, const CostParams& p) {
  CostGrid g;
  g.update(map, p);
  return g;
}

CostGrid CostGrid::fromClasses(std::vector<CellClass> classes, int width, int height,
                               double resolution, double xMin, double yMin, const CostParams& p) {
  CostGrid g;
  g.setGeometry(width, height, resolution, xMin, yMin, p);
  if (classes.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw std::invalid_argument("CostGrid: the classification does not match the grid size");
  g.classes_ = std::move(classes);
  g.inflate();
  return g;
}

void CostGrid::setGeometry(int width, int height, double resolution, double xMin, double yMin,
                           const CostParams& p) {
  if (width < 0 || height < 0) throw std::invalid_argument("CostGrid: negative grid size");
  if (!(resolution > 0) || !std::isfinite(resolution))
    throw std::invalid_argument("CostGrid: the resolution must be positive");
  const std::string why = p.check();
  if (!why.empty()) throw std::invalid_argument("CostGrid: " + why);
  width_ = width;
  height_ = height;
  resolution_ = resolution;
  xMin_ = xMin;
  yMin_ = yMin;
  params_ = p;
}

void CostGrid::update(const mrpt::maps::COccupancyGridMap2D& map, const CostParams& p) {
  setGeometry(static_cast<int>(map.getSizeX()), static_cast<int>(map.getSizeY()),
              map.getResolution(), map.getXMin(), map.getYMin(), p);
  const auto& raw = map.getRawMap();
  classes_.resize(raw.size());
  // MRPT cells hold log-odds of being free, l2p() gives p(free) through its lookup table.
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const double pOcc = 1.0 - mrpt::maps::COccupancyGridMap2D::l2p(raw[i]);
    classes_[i] = pOcc > p.occupiedThreshold ? CellClass::Obstacle
                  : pOcc < p.freeThreshold   ? CellClass::Drivable
                                             : CellClass::Unknown;
  }
  inflate();
}

void CostGrid::update(const std::vector<CellClass>& classes, int width, int height,
                      double resolution, double xMin, double yMin, const CostParams& p) {
  setGeometry(width, height, resolution, xMin, yMin, p);
  if (classes.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw std::invalid_argument("CostGrid: the classification does not match the grid size");
  classes_.assign(classes.begin(), classes.end());
  inflate();
}

void CostGrid::inflate() {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = classes_.size();
  const bool unknownLethal = params_.unknown == UnknownPolicy::Lethal;

  // Zone limits in cells (a cell is in a zone when its centre is within the distance; the small
  // slack keeps radii that are whole numbers of cells inclusive despite rounding of r / res).
  const double rSafe = params_.robotRadius / resolution_ + 1e-9;
  const double rAvoid = (params_.robotRadius + params_.avoidWidth) / resolution_ + 1e-9;
  // Only distances up to rAvoid matter. For the usual few-cell radii the bounded transform's
  // vectorised sweeps are several times faster than the parabola envelope; for large radii the
  // envelope's O(N) wins.
  auto isSeed = [unknownLethal](CellClass c) {
    return c == CellClass::Obstacle || (unknownLethal && c == CellClass::Unknown);
  };
  if (rAvoid <= 48) {
    boundedSquaredDistanceTransformOf(classes_.data(), width_, height_, rAvoid, isSeed, sqDist_,
                                      scratch_);
  } else {
    std::vector<std::uint8_t> seeds(n);
    for (std::size_t i = 0; i < n; ++i) seeds[i] = isSeed(classes_[i]);
    squaredDistanceTransform(seeds, width_, height_, sqDist_);
  }

  // Zone and cost factor of every (class, distance band) pair; the cell loop is then two
  // comparisons and two table lookups. Bands: 0 within the safe radius, 1 within the avoid
  // radius, 2 beyond.
  const float inf = std::numeric_limits<float>::infinity();
  const float unknownExtra =
      params_.unknown == UnknownPolicy::Avoid ? static_cast<float>(params_.unknownCost) : 0.0f;
  Zone zoneOf[3][3];
  float factorOf[3][3];
  for (int c = 0; c < 3; ++c)
    for (int band = 0; band < 3; ++band) {
      const CellClass cls = static_cast<CellClass>(c);
      const float extra = cls == CellClass::Unknown ? unknownExtra : 0.0f;
      Zone z;
      if (cls == CellClass::Obstacle)
        z = Zone::Obstacle;
      else if (cls == CellClass::Unknown && unknownLethal)
        z = Zone::UnknownLethal;
      else if (band == 0)
        z = Zone::Safe;
      else if (band == 1)
        z = Zone::Avoid;
      else
        z = cls == CellClass::Unknown ? Zone::Unknown : Zone::Drivable;
      zoneOf[c][band] = z;
      factorOf[c][band] = isLethal(z)        ? inf
                          : z == Zone::Avoid ? static_cast<float>(1.0 + params_.avoidCost) + extra
                                             : 1.0f + extra;
    }
  const double safe2 = rSafe * rSafe, avoid2 = rAvoid * rAvoid;
  // Squared distances are integers: compare with the integer parts of the limits.
  const std::int64_t safeI = static_cast<std::int64_t>(std::floor(safe2));
  const std::int64_t avoidI = static_cast<std::int64_t>(std::floor(avoid2));

  zones_.resize(n);
  // Padded cost factors: the one-cell border is lethal, the inside is written below.
  const std::size_t stride = static_cast<std::size_t>(width_) + 2;
  cost_.resize(stride * (height_ + 2));
  std::fill(cost_.begin(), cost_.begin() + stride, inf);
  std::fill(cost_.end() - stride, cost_.end(), inf);
  for (int cy = 0; cy < height_; ++cy) {
    cost_[paddedIndex(-1, cy)] = inf;
    cost_[paddedIndex(width_, cy)] = inf;
  }
  std::size_t counts[6] = {0, 0, 0, 0, 0, 0};
  for (int cy = 0; cy < height_; ++cy) {
    const std::size_t row = static_cast<std::size_t>(cy) * width_;
    const CellClass* crow = &classes_[row];
    const std::int32_t* drow = &sqDist_[row];
    Zone* zrow = &zones_[row];
    float* frow = &cost_[paddedIndex(0, cy)];
    for (int cx = 0; cx < width_; ++cx) {
      const std::int64_t d2 = drow[cx];
      const int band = (d2 > safeI) + (d2 > avoidI);
      const int c = static_cast<int>(crow[cx]);
      const Zone z = zoneOf[c][band];
      zrow[cx] = z;
      frow[cx] = factorOf[c][band];
      ++counts[static_cast<int>(z)];
    }
  }
  for (int i = 0; i < 6; ++i) zoneCounts_[i] = counts[i];
  inflationSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace strata::grid
