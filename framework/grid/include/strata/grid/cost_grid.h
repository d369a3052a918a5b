/// @file cost_grid.h
/// The planning grid of the urban navigator ([urban] Sec. III.B and IV.B, docs/references.md):
/// cells are obstacle, drivable or unknown; obstacles are grown by a safe zone (the robot radius,
/// lethal) and an avoid zone beyond it (traversable at an extra cost), so that the robot can be
/// planned for as a moving point. Part of the SDK component strata::grid
/// (`find_package(strata COMPONENTS grid)`), shared by every planner and mapper on grids.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace mrpt::maps {
class COccupancyGridMap2D;
}

namespace strata::grid {

/// What the occupancy of a cell says ("obstacle grids, drivable grids and unknown grids").
enum class CellClass : std::uint8_t { Drivable = 0, Unknown = 1, Obstacle = 2 };

/// How unknown cells are planned through.
enum class UnknownPolicy : std::uint8_t {
  Lethal,  ///< never entered, and grown by the safe and avoid zones like obstacles
  Avoid,   ///< entered at an extra cost (`unknownCost`)
  Free,    ///< entered like drivable cells
};

/// Zone of a cell after inflation; the first three are lethal (not traversable).
enum class Zone : std::uint8_t {
  Obstacle = 0,       ///< occupancy above the obstacle threshold
  UnknownLethal = 1,  ///< unknown, with UnknownPolicy::Lethal
  Safe = 2,           ///< within the robot radius of an obstacle: the robot would touch it
  Avoid = 3,          ///< within the avoid band beyond the safe zone: extra cost
  Unknown = 4,        ///< unknown, traversable (policy Avoid or Free), outside the avoid band
  Drivable = 5,       ///< free and clear
};

inline bool isLethal(Zone z) { return z <= Zone::Safe; }

/// The product under which a grid mapper publishes the CostGrid it built ("<instance>.costgrid",
/// as strata::grid::CostGrid), so that the robot and its zones are stated once, at the mapper,
/// and every planner plans on the same inflated grid (as Nav2 hands planners the costmap).
inline std::string costGridProductName(const std::string& instance) {
  return instance + ".costgrid";
}
/// True when `product` follows that naming ("<instance>.costgrid"): a planner given it as its
/// map plans on the published CostGrid instead of inflating an occupancy grid itself.
bool namesCostGrid(const std::string& product);

/// How cells are classified and inflated. Distances in metres.
struct CostParams {
  double occupiedThreshold = 0.65;  ///< p(occupied) above this: obstacle
  double freeThreshold = 0.4;       ///< p(occupied) below this: drivable; in between: unknown
  UnknownPolicy unknown = UnknownPolicy::Avoid;
  double robotRadius = 0.3;  ///< safe zone radius around obstacle cells (lethal)
  double avoidWidth = 0.3;   ///< width of the avoid band beyond the safe zone
  double avoidCost = 2.0;    ///< extra cost per metre in the avoid band (factor 1 + avoidCost)
  double unknownCost = 1.0;  ///< extra cost per metre on traversable unknown cells

  /// Empty when the values are usable, otherwise what is wrong.
  std::string check() const;
};

/// The grid A* plans on. Cell (cx, cy) covers [xMin + cx·res, xMin + (cx+1)·res) and likewise in
/// y (the MRPT grid convention, y up). Distances between cells are measured centre to centre.
class CostGrid {
 public:
  /// Classify the cells of an MRPT occupancy grid (p(occupied) = 1 - cell value) and inflate.
  static CostGrid fromOccupancy(const mrpt::maps::COccupancyGridMap2D& map, const CostParams& p);

  /// Inflate an explicit classification, row-major with index `cx + cy * width`.
  static CostGrid fromClasses(std::vector<CellClass> classes, int width, int height,
                              double resolution, double xMin, double yMin, const CostParams& p);

  /// Rebuild this grid in place, reusing its memory (no allocation when the size is unchanged):
  /// the way to re-plan on a map that is republished.
  void update(const mrpt::maps::COccupancyGridMap2D& map, const CostParams& p);
  void update(const std::vector<CellClass>& classes, int width, int height, double resolution,
              double xMin, double yMin, const CostParams& p);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  double xMin() const { return xMin_; }
  double yMin() const { return yMin_; }
  double xMax() const { return xMin_ + width_ * resolution_; }
  double yMax() const { return yMin_ + height_ * resolution_; }
  const CostParams& params() const { return params_; }

  bool inside(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width_ && cy < height_; }
  /// True when the metric point lies on the grid.
  bool containsPoint(double x, double y) const;
  /// Cell of a metric point (floor); may be outside the grid.
  void cellOf(double x, double y, int& cx, int& cy) const;
  double centreX(int cx) const { return xMin_ + (cx + 0.5) * resolution_; }
  double centreY(int cy) const { return yMin_ + (cy + 0.5) * resolution_; }

  CellClass cellClass(int cx, int cy) const { return classes_[index(cx, cy)]; }
  Zone zone(int cx, int cy) const { return zones_[index(cx, cy)]; }
  /// Lethal cells and cells off the grid.
  bool blocked(int cx, int cy) const { return !inside(cx, cy) || isLethal(zone(cx, cy)); }
  /// Cost per metre of travelling through the cell (>= 1), or +inf when lethal.
  float costFactor(int cx, int cy) const { return cost_[paddedIndex(cx, cy)]; }
  /// Squared distance, in cells², to the nearest cell that seeds inflation (obstacles, and
  /// unknown cells under UnknownPolicy::Lethal). Exact up to the outer edge of the avoid zone;
  /// beyond it, some value larger than that edge's square.
  std::int32_t squaredClearance(int cx, int cy) const { return sqDist_[index(cx, cy)]; }

  /// Cost factors with a one-cell lethal border: index `(cx+1) + (cy+1) * paddedStride()`.
  const std::vector<float>& paddedCost() const { return cost_; }
  int paddedStride() const { return width_ + 2; }
  std::size_t paddedIndex(int cx, int cy) const {
    return static_cast<std::size_t>(cx + 1) + static_cast<std::size_t>(cy + 1) * (width_ + 2);
  }
  std::size_t index(int cx, int cy) const {
    return static_cast<std::size_t>(cx) + static_cast<std::size_t>(cy) * width_;
  }

  /// Number of cells in a zone.
  std::size_t count(Zone z) const { return zoneCounts_[static_cast<int>(z)]; }
  /// Wall time of the inflation (distance transform and zone assignment), seconds.
  double inflationSeconds() const { return inflationSeconds_; }

 private:
  void setGeometry(int width, int height, double resolution, double xMin, double yMin,
                   const CostParams& p);
  void inflate();

  int width_ = 0, height_ = 0;
  double resolution_ = 1, xMin_ = 0, yMin_ = 0;
  CostParams params_;
  std::vector<CellClass> classes_;
  std::vector<Zone> zones_;
  std::vector<float> cost_;
  std::vector<std::int32_t> sqDist_;
  std::vector<std::int32_t> scratch_;  // distance transform workspace
  std::size_t zoneCounts_[6] = {0, 0, 0, 0, 0, 0};
  double inflationSeconds_ = 0;
};

}  // namespace strata::grid
