/// @file plugin.h
/// `colored_2d_map`: the Mapper glue around ColoredMap, the obstacle grid and the pictures.
#pragma once

#include "colored_map.h"
#include "map_render.h"
#include "obstacle_grid.h"

#include <strata/grid/cost_grid.h>
#include <strata/mapper.h>
#include <strata/params.h>

#include <memory>
#include <optional>
#include <string>

namespace strata::colored_2d_map {

/// Everything the mapper reads; the initializers (and those of the member structs) are the
/// defaults.
struct ColoredMapSettings {
  std::string landmarkLabel = "LANDMARK_SCAN";  ///< virtual_scans' labels
  std::string obstacleLabel = "OBSTACLE_SCAN";
  std::string product = "grid";  ///< the grid is published as <instance>.<product>
  GridParams grid;
  grid::CostParams cost;       ///< the zones of the published cost grid (thresholds unused)
  long long publishEvery = 0;  ///< nodes between publications during the run; 0: finalize only
  ColoredMapImageOptions image;
  int gridCellPixels = 2;  ///< grid.png pixels per cell
};

/// Builds the Colored 2D map ([urban] Sec. III, Fig. 8) from the virtual landmark and
/// obstacle scans of each frame (labels `landmark_label`, `obstacle_label`, as virtual_scans
/// adds them) and publishes its grid map as `<instance>.<product>` (COccupancyGridMap2D) in
/// finalize(), at the final trajectory, with its cost grid as `<instance>.costgrid`
/// (strata::grid::CostGrid: the grid's classes inflated by the robot radius and zones of this
/// instance, for planners such as grid_astar) and its points as `<instance>.points`
/// (mrpt::maps::CPointsMap holding a CColouredPointsMap: landmarks red, obstacles blue, nodes
/// black); all three also every `publish_every` nodes during the run.
///
/// Every frame with at least one of the two scans becomes a node that keeps its scans in the
/// robot frame. Its pose is the trajectory's entry for the frame (or frame.pose when the
/// trajectory has none); whenever the trajectory's revision grows, and again with the final
/// trajectory, every node takes the pose the trajectory now holds for its frame, so the points,
/// the grid and the pictures are always placed at the latest poses.
class ColoredMapMapper : public Mapper {
 public:
  static ParamSchema schema();

  void configure(const Params& params) override;
  std::vector<ProductDecl> provides() const override;
  void process(const Frame& frame, const Trajectory& trajectory) override;
  void trajectoryFinal(const Trajectory& trajectory) override;
  void finalize() override;
  void save() override;
  Report report() const override;

  const std::string& productName() const { return productName_; }
  const ColoredMap& map() const { return map_; }
  /// The grid of the last publication (empty before the first one).
  const std::optional<ObstacleGrid>& grid() const { return grid_; }

 private:
  void followTrajectory(const Trajectory& trajectory, bool force);
  void publish();

  ColoredMapSettings settings_;
  std::string productName_, pointsName_, costGridName_;

  ColoredMap map_;
  Box reach_;  // running extent of the nodes' grid contribution (growth check)
  std::optional<ObstacleGrid> grid_;
  std::shared_ptr<grid::CostGrid> costGrid_;  // published as costGridName_
  std::shared_ptr<mrpt::maps::COccupancyGridMap2D> published_;

  std::optional<std::size_t> seenRevision_;
  std::size_t frames_ = 0, framesWithoutScans_ = 0, nodesWithoutPose_ = 0;
  std::size_t landmarkScans_ = 0, obstacleScans_ = 0, raysRejected_ = 0;
  std::size_t revisionsFollowed_ = 0, posesRevised_ = 0, publications_ = 0;
  std::size_t nodesSincePublish_ = 0;
};

}  // namespace strata::colored_2d_map
