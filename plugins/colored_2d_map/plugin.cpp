#include "plugin.h"

#include <strata/errors.h>
#include <strata/grid/gridmap_io.h>
#include <strata/grid/plan_params.h>
#include <strata/grid/render.h>
#include <strata/outputs.h>
#include <strata/param_binding.h>
#include <strata/registry.h>

#include <mrpt/obs/CObservation2DRangeScan.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace strata::colored_2d_map {

namespace {

bool finitePose(const mrpt::poses::CPose3D& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()) &&
         std::isfinite(p.yaw()) && std::isfinite(p.pitch()) && std::isfinite(p.roll());
}

Pose toPose2D(const mrpt::poses::CPose3D& p) { return Pose(p.x(), p.y(), p.yaw()); }

}  // namespace

namespace {

using strata::ParamBinding;
using S = ColoredMapSettings;

// The scans read, the product's name and the obstacle grid (GridParams).
ParamBinding<S> gridKeys() {
  using G = GridParams;
  return ParamBinding<S>()
      .string("landmark_label", &S::landmarkLabel)
      .describe("Sensor label of the virtual landmark scan (red points; virtual_scans' default)")
      .string("obstacle_label", &S::obstacleLabel)
      .describe("Sensor label of the virtual obstacle scan (blue points, the grid map)")
      .string("product", &S::product)
      .describe(
          "The grid map is published as <instance>.<product> (COccupancyGridMap2D), its cost "
          "grid as <instance>.costgrid (strata::grid::CostGrid), its points as "
          "<instance>.points")
      .group(&S::grid,
             ParamBinding<G>()
                 .real("resolution", &G::resolution)
                 .unitIs("m")
                 .range(0.001, 100)
                 .describe("Grid cell size")
                 .real("max_range", &G::maxRange)
                 .unitIs("m")
                 .range(0, 1000)
                 .describe("Obstacle-scan rays sweep drivable cells up to this distance (to the "
                           "obstacle point when nearer); farther obstacle points still mark "
                           "their cells")
                 .boolean("sweep_without_obstacle", &G::sweepWithoutHit)
                 .describe("Rays that found no obstacle sweep drivable cells up to max_range")
                 .integer("min_hits", &G::minHits)
                 .range(1, 1000000)
                 .describe("Obstacle points a cell needs to be an obstacle cell")
                 .integer("min_passes", &G::minPasses)
                 .range(1, 1000000)
                 .describe("Ray passes a cell (not an obstacle) needs to be drivable; else it is "
                           "unknown")
                 .real("margin", &G::margin)
                 .unitIs("m")
                 .range(0, 1000)
                 .describe("Unknown border of the grid around everything swept or hit")
                 .integer("max_cells", &G::maxCells)
                 .range(1, 4e9)
                 .describe("A grid larger than this is a data error (a pose far off); about 24 "
                           "bytes per cell with the planner's copy (2e7: 0.5 GB, 450 m x 450 m "
                           "at 0.1 m)"));
}

// Publishing during the run and the pictures.
ParamBinding<S> outputKeys() {
  using I = ColoredMapImageOptions;
  return ParamBinding<S>()
      .integer("publish_every", &S::publishEvery)
      .range(0, 1000000)
      .describe(
          "Also publish the grid, its cost grid and the points during the run after every "
          "this many new nodes (0: only in finalize, at the final poses)")
      .group(&S::image, ParamBinding<I>()
                            .real("png_pixels_per_metre", &I::pixelsPerMetre)
                            .unitIs("px/m")
                            .range(0.1, 1000)
                            .describe("colored_map.png scale")
                            .integer("png_point_pixels", &I::pointPixels)
                            .range(1, 20)
                            .describe("colored_map.png: side of the square per landmark / "
                                      "obstacle point"))
      .integer("png_cell_pixels", &S::gridCellPixels)
      .range(1, 16)
      .describe("grid.png: pixels per grid cell");
}

const ParamBinding<S>& settingsBinding() {
  // The zones of the published cost grid, stated here once for every planner on it.
  static const auto b = gridKeys().group(&S::cost, grid::zoneBinding()).append(outputKeys());
  return b;
}

}  // namespace

ParamSchema ColoredMapMapper::schema() {
  ParamSchema s;
  settingsBinding().declare(s);
  return s;
}

void ColoredMapMapper::configure(const Params& params) {
  const std::string& file = context().configFile;
  const std::string& section = params.instance();
  settings_ = settingsBinding().read(params);
  const std::string& landmarkLabel = settings_.landmarkLabel;
  const std::string& obstacleLabel = settings_.obstacleLabel;
  if (landmarkLabel.empty() || obstacleLabel.empty() || landmarkLabel == obstacleLabel)
    throw ConfigError(file, section, landmarkLabel.empty() ? "landmark_label" : "obstacle_label",
                      "landmark_label and obstacle_label must be two different, non-empty labels");
  const std::string& product = settings_.product;
  if (product.empty())
    throw ConfigError(file, section, "product", "must name the product, e.g. product = grid");
  productName_ = context().instance + "." + product;
  pointsName_ = context().instance + ".points";
  costGridName_ = grid::costGridProductName(context().instance);
  if (pointsName_ == productName_)
    throw ConfigError(file, section, "product", "'points' is the name of the points product");
  if (costGridName_ == productName_)
    throw ConfigError(file, section, "product", "'costgrid' is the name of the cost grid product");

  if (const std::string why = settings_.grid.check(); !why.empty())
    throw ConfigError(file, section, "", why);
}

std::vector<ProductDecl> ColoredMapMapper::provides() const {
  return {ProductDecl::of<mrpt::maps::COccupancyGridMap2D>(productName_, "COccupancyGridMap2D"),
          ProductDecl::of<grid::CostGrid>(costGridName_, "strata::grid::CostGrid"),
          ProductDecl::of<mrpt::maps::CPointsMap>(pointsName_, "CPointsMap")};
}

void ColoredMapMapper::followTrajectory(const Trajectory& trajectory, bool force) {
  if (!force && seenRevision_ && *seenRevision_ == trajectory.revision()) return;
  if (seenRevision_ && *seenRevision_ != trajectory.revision()) ++revisionsFollowed_;
  seenRevision_ = trajectory.revision();
  for (const auto& n : map_.nodes()) {
    const auto e = trajectory.entryOf(n.frame);
    if (!e) continue;
    const auto& pose = trajectory.poses()[*e].pose;
    if (!finitePose(pose)) continue;  // keep the last finite pose
    posesRevised_ += map_.setPose(n.frame, toPose2D(pose)) && n.hasPose;
  }
}

void ColoredMapMapper::process(const Frame& frame, const Trajectory& trajectory) {
  ++frames_;
  followTrajectory(trajectory, false);
  const auto landmark = frame.find<mrpt::obs::CObservation2DRangeScan>(settings_.landmarkLabel);
  const auto obstacle = frame.find<mrpt::obs::CObservation2DRangeScan>(settings_.obstacleLabel);
  if (!landmark && !obstacle) {
    ++framesWithoutScans_;
    return;
  }
  NodeScans node;
  node.frame = frame.index;
  std::optional<mrpt::poses::CPose3D> pose;
  if (const auto e = trajectory.entryOf(frame.index)) pose = trajectory.poses()[*e].pose;
  if (!pose && frame.pose) pose = *frame.pose;
  if (pose) {
    if (!finitePose(*pose))
      throw DataError(frame.sourceRecord, frame.index,
                      "the robot pose of this frame is not finite (NaN or infinite)");
    node.hasPose = true;
    node.pose = toPose2D(*pose);
  } else {
    ++nodesWithoutPose_;
  }
  const std::string* converting = &settings_.landmarkLabel;
  try {
    ScanConversion st;
    if (landmark) {
      node.landmarks = scanPointsInRobotFrame(*landmark, &st);
      node.hasLandmarkScan = true;
      raysRejected_ += st.nonFinite;
      ++landmarkScans_;
    }
    converting = &settings_.obstacleLabel;
    if (obstacle) {
      obstacleRaysInRobotFrame(*obstacle, node.obstacleOrigin, node.obstacleRays, &st);
      node.hasObstacleScan = true;
      raysRejected_ += st.nonFinite;
      ++obstacleScans_;
    }
  } catch (const std::invalid_argument& e) {
    throw DataError(frame.sourceRecord, frame.index,
                    "virtual scan '" + *converting + "': " + e.what());
  }
  const Box nodeBox = nodeReach(node, settings_.grid);
  Box grown = reach_;
  grown.add(nodeBox);
  if (cellsFor(grown, settings_.grid) > static_cast<double>(settings_.grid.maxCells)) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "this node would grow the grid to %.3g cells (x %.1f..%.1f, y %.1f..%.1f m), "
                  "above max_cells = %.3g: is the pose right?",
                  cellsFor(grown, settings_.grid), grown.xMin, grown.xMax, grown.yMin, grown.yMax,
                  static_cast<double>(settings_.grid.maxCells));
    throw DataError(frame.sourceRecord, frame.index, buf);
  }
  reach_ = grown;
  map_.add(std::move(node));
  if (settings_.publishEvery > 0 &&
      ++nodesSincePublish_ >= static_cast<std::size_t>(settings_.publishEvery)) {
    publish();
    nodesSincePublish_ = 0;
  }
}

void ColoredMapMapper::trajectoryFinal(const Trajectory& trajectory) {
  followTrajectory(trajectory, true);
}

void ColoredMapMapper::publish() {
  try {
    grid_ = buildObstacleGrid(map_, settings_.grid);
  } catch (const std::length_error& e) {
    throw DataError(context().instance, DataError::kNoRecord, e.what());
  }
  published_ = toOccupancyGrid(*grid_);
  // Inflated on the published grid's geometry (MRPT keeps its limits and resolution as floats),
  // so that a planner on either product finds the same cells at the same coordinates. A new
  // object each time: a planner may still hold the previous one.
  costGrid_ = std::make_shared<grid::CostGrid>(grid::CostGrid::fromClasses(
      grid_->classes, grid_->width, grid_->height, published_->getResolution(),
      published_->getXMin(), published_->getYMin(), settings_.cost));
  context().products->put(productName_, published_, context().instance);
  context().products->put(costGridName_, costGrid_, context().instance);
  context().products->put<mrpt::maps::CPointsMap>(
      pointsName_,
      std::make_shared<mrpt::maps::CColouredPointsMap>(
          colouredPoints(map_.landmarkPoints(), map_.obstaclePoints(), map_.nodePositions())),
      context().instance);
  ++publications_;
}

void ColoredMapMapper::finalize() {
  if (frames_ > 0 && map_.nodes().empty())
    context().log.warn("no frame had a scan labelled '" + settings_.landmarkLabel + "' or '" +
                       settings_.obstacleLabel + "': the map and the grid are empty");
  publish();
}

void ColoredMapMapper::save() {
  if (!costGrid_) finalize();
  const std::string dir = context().outputDir;
  const auto landmarks = map_.landmarkPoints();
  const auto obstacles = map_.obstaclePoints();
  const auto nodes = map_.nodePositions();
  writeTextFile(joinPath(dir, "landmarks.txt"), pointsText(landmarks));
  writeTextFile(joinPath(dir, "obstacles.txt"), pointsText(obstacles));
  writeTextFile(joinPath(dir, "nodes.txt"), pointsText(nodes));

  ColoredMapImageOptions im = settings_.image;
  char caption[200];
  std::snprintf(caption, sizeof caption, "%s: Colored 2D map, %zu nodes%s",
                context().instance.c_str(), nodes.size(),
                revisionsFollowed_ ? ", at the revised poses" : "");
  im.caption = caption;
  const auto picture = renderColoredMap(landmarks, obstacles, nodes, im);
  const std::string mapPng = joinPath(dir, "colored_map.png");
  writeAtomically(mapPng, [&](const std::string& tmp) {
    if (!picture.saveToFile(tmp)) throw OutputError(mapPng, "cannot write the PNG");
  });

  grid::saveGridmapGz(*published_, joinPath(dir, "grid.gridmap.gz"));
  std::snprintf(caption, sizeof caption, "%s: grid from %zu obstacle points", productName_.c_str(),
                grid_->hitPoints);
  const auto gridPicture = grid::renderZones(*costGrid_, settings_.gridCellPixels, caption);
  const std::string gridPng = joinPath(dir, "grid.png");
  writeAtomically(gridPng, [&](const std::string& tmp) {
    if (!gridPicture.saveToFile(tmp)) throw OutputError(gridPng, "cannot write the PNG");
  });
}

Report ColoredMapMapper::report() const {
  Report r;
  r.texts["product"] = productName_;
  r.texts["cost_grid_product"] = costGridName_;
  r.texts["outputs"] =
      "landmarks.txt obstacles.txt nodes.txt colored_map.png grid.gridmap.gz grid.png";
  r.numbers["frames"] = static_cast<double>(frames_);
  r.numbers["frames_without_scans"] = static_cast<double>(framesWithoutScans_);
  r.numbers["nodes"] = static_cast<double>(map_.nodes().size());
  r.numbers["nodes_with_pose"] = static_cast<double>(map_.nodesWithPose());
  r.numbers["landmark_scans"] = static_cast<double>(landmarkScans_);
  r.numbers["obstacle_scans"] = static_cast<double>(obstacleScans_);
  r.numbers["rays_rejected"] = static_cast<double>(raysRejected_);
  r.numbers["revisions_followed"] = static_cast<double>(revisionsFollowed_);
  r.numbers["node_poses_revised"] = static_cast<double>(posesRevised_);
  r.numbers["publications"] = static_cast<double>(publications_);
  std::size_t lm = 0;
  for (const auto& n : map_.nodes()) lm += n.hasPose ? n.landmarks.size() : 0;
  r.numbers["landmark_points"] = static_cast<double>(lm);
  if (grid_) {
    const auto& g = *grid_;
    r.numbers["obstacle_points"] = static_cast<double>(g.hitPoints);
    r.numbers["cells_x"] = g.width;
    r.numbers["cells_y"] = g.height;
    r.numbers["x_min_m"] = g.xMin();
    r.numbers["y_min_m"] = g.yMin();
    r.numbers["x_max_m"] = g.xMax();
    r.numbers["y_max_m"] = g.yMax();
    r.numbers["cells_obstacle"] = static_cast<double>(g.obstacleCells);
    r.numbers["cells_drivable"] = static_cast<double>(g.drivableCells);
    r.numbers["cells_unknown"] = static_cast<double>(g.unknownCells);
    r.numbers["rays_swept"] = static_cast<double>(g.sweptRays);
  }
  if (costGrid_) {
    r.numbers["cells_safe_zone"] = static_cast<double>(costGrid_->count(grid::Zone::Safe));
    r.numbers["cells_avoid_zone"] = static_cast<double>(costGrid_->count(grid::Zone::Avoid));
    r.numbers["inflation_time_s"] = costGrid_->inflationSeconds();
  }
  return r;
}

}  // namespace strata::colored_2d_map

STRATA_EXPORT_PLUGINS(strata::pluginEntry<strata::colored_2d_map::ColoredMapMapper>(
    "colored_2d_map", "1.0.0",
    "Colored 2D map (landmark, obstacle and node points) and its obstacle/drivable/unknown "
    "grid for planners, re-placed at revised poses"))
