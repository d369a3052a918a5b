#include "plugin.h"

#include "contour_params.h"

#include <strata/errors.h>
#include <strata/outputs.h>
#include <strata/registry.h>

#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/maps/CSimplePointsMap.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace strata::layered_contours {

namespace {

bool finitePose(const mrpt::poses::CPose3D& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.yaw());
}

}  // namespace

ParamSchema LayeredContoursMapper::schema() {
  ParamSchema s;
  mapperBinding().declare(s);
  return s;
}

void LayeredContoursMapper::configure(const Params& p) {
  const MapperSettings m = readMapperSettings(p, context().configFile);
  voxelsName_ = m.voxels;
  gridName_ = m.grid;
  productName_ = context().instance + "." + m.product;
  basename_ = m.basename;
  pictureScale_ = m.pngCellPixels;
  options_ = m.contours;
}

std::vector<ProductDecl> LayeredContoursMapper::provides() const {
  return {ProductDecl::of<std::vector<mrpt::math::TPolygon3D>>(productName_,
                                                               "std::vector<TPolygon3D>")};
}

std::vector<ProductDecl> LayeredContoursMapper::needs() const {
  return {ProductDecl::of<mrpt::maps::CSimplePointsMap>(voxelsName_, "CSimplePointsMap"),
          ProductDecl::of<mrpt::maps::COccupancyGridMap2D>(gridName_, "COccupancyGridMap2D")};
}

void LayeredContoursMapper::process(const Frame& frame, const Trajectory& /*trajectory*/) {
  ++frames_;
  if (!frame.pose) {
    ++framesWithoutPose_;
    return;
  }
  if (!finitePose(*frame.pose))
    throw DataError(frame.sourceRecord, frame.index,
                    "the robot pose of this frame is not finite (NaN or infinite)");
  poses_.push_back(Pose2{frame.pose->x(), frame.pose->y(), frame.pose->yaw()});
  poseFrames_.push_back(frame.index);
}

void LayeredContoursMapper::trajectoryFinal(const Trajectory& trajectory) {
  // The final (possibly revised) poses replace the ones seen frame by frame.
  if (trajectory.empty()) return;
  std::vector<Pose2> poses;
  for (const auto& t : trajectory.poses()) {
    if (!finitePose(t.pose))
      throw DataError("trajectory", t.frameIndex, "the final pose of this frame is not finite");
    poses.push_back(Pose2{t.pose.x(), t.pose.y(), t.pose.yaw()});
  }
  poses_ = std::move(poses);
}

void LayeredContoursMapper::compute() {
  const auto voxels =
      context().products->get<mrpt::maps::CSimplePointsMap>(voxelsName_, context().instance);
  const auto grid =
      context().products->get<mrpt::maps::COccupancyGridMap2D>(gridName_, context().instance);
  usedVoxels_ = voxels;
  usedGrid_ = grid;
  std::vector<Point3> pts;
  pts.reserve(voxels->size());
  for (std::size_t i = 0; i < voxels->size(); ++i) {
    float x, y, z;
    voxels->getPointFast(i, x, y, z);
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      throw DataError("product '" + voxelsName_ + "'", i, "voxel centre is not finite");
    pts.push_back(Point3{x, y, z});
  }
  if (grid->getSizeX() < 3 || grid->getSizeY() < 3)
    throw DataError("product '" + gridName_ + "'", DataError::kNoRecord,
                    "the LRF grid is empty (fewer than 3 x 3 cells)");
  try {
    result_ = computeContours(*grid, pts, poses_, options_);
  } catch (const std::invalid_argument& e) {
    throw DataError("product '" + gridName_ + "' / '" + voxelsName_ + "'", DataError::kNoRecord,
                    e.what());
  }
  std::array<Chains, kLayers> initialLayers;
  initialLayers.fill(result_->initial);
  initial_ = toSegments(initialLayers, result_->maps.raster, options_.layers);
  final_ = toSegments(result_->final, result_->maps.raster, options_.layers);
  product_ = std::make_shared<std::vector<mrpt::math::TPolygon3D>>(toPolygons(final_));
  context().products->put(productName_, product_, context().instance);
  const auto& st = result_->stats;
  if ((!st.converged[0] && !st.cycled[0]) || (!st.converged[1] && !st.cycled[1]))
    context().log.warn("an active contour minimisation stopped at max_rounds");
}

void LayeredContoursMapper::finalize() {
  // Mappers finalize in config order: when the voxel or grid mapper comes later, its product
  // appears only after this; then the contours are computed in save().
  auto& pr = *context().products;
  if (pr.find<mrpt::maps::CSimplePointsMap>(voxelsName_) &&
      pr.find<mrpt::maps::COccupancyGridMap2D>(gridName_))
    compute();
}

void LayeredContoursMapper::save() {
  if (!result_) {
    context().log.warn(
        "inputs were published after this mapper's finalize(): contours computed in save(); list "
        "this mapper after the voxel and grid mappers to publish them for planners");
    compute();
  } else {
    auto& pr = *context().products;
    const std::shared_ptr<const void> v = pr.find<mrpt::maps::CSimplePointsMap>(voxelsName_);
    const std::shared_ptr<const void> g = pr.find<mrpt::maps::COccupancyGridMap2D>(gridName_);
    if (v != usedVoxels_ || g != usedGrid_) {
      context().log.warn(
          "an input was published again after this mapper's finalize(): contours recomputed in "
          "save(); list this mapper after the voxel and grid mappers");
      compute();
    }
  }
  const std::string dir = context().outputDir;
  writeTextFile(joinPath(dir, basename_ + ".csv"), segmentsCsv(initial_, final_));
  for (int l = 0; l < kLayers; ++l) {
    const auto band = layerBand(options_.layers, l);
    char caption[200];
    std::snprintf(caption, sizeof caption,
                  "layer %d (%.2f-%.2f m): initial blue, final red, obstacle black, free grey", l,
                  band.first, band.second);
    const cv::Mat img = layerPicture(*result_, l, pictureScale_, caption);
    const std::string path = joinPath(dir, basename_ + "_layer" + std::to_string(l) + ".png");
    writeAtomically(path, [&](const std::string& tmp) {
      if (!cv::imwrite(tmp, img)) throw OutputError(path, "could not write the PNG");
    });
  }
}

Report LayeredContoursMapper::report() const {
  Report r;
  r.texts["product"] = productName_;
  r.numbers["frames"] = static_cast<double>(frames_);
  r.numbers["frames_without_pose"] = static_cast<double>(framesWithoutPose_);
  r.numbers["poses"] = static_cast<double>(poses_.size());
  if (!result_) return r;
  const auto& m = result_->maps;
  std::size_t controlPoints = 0;
  for (const auto& c : result_->initial) controlPoints += c.size();
  r.numbers["control_points_per_layer"] = static_cast<double>(controlPoints);
  r.numbers["segments"] = static_cast<double>(final_.size());
  for (int l = 0; l < kLayers; ++l) {
    const std::string p = "layer" + std::to_string(l) + "_";
    r.numbers[p + "voxels"] = static_cast<double>(m.voxels[l]);
    r.numbers[p + "obstacle_cells"] = cv::countNonZero(m.obstacle[l]);
    r.numbers[p + "clusters_removed"] = static_cast<double>(m.clustersRemoved[l]);
    r.numbers[p + "holes_filled"] = static_cast<double>(m.holesFilled[l]);
  }
  r.numbers["voxels_outside_layers"] = static_cast<double>(m.voxelsOutside);
  r.numbers["rounds_first"] = static_cast<double>(result_->stats.rounds[0]);
  r.numbers["rounds_second"] = static_cast<double>(result_->stats.rounds[1]);
  r.numbers["moves_first"] = static_cast<double>(result_->stats.moves[0]);
  r.numbers["moves_second"] = static_cast<double>(result_->stats.moves[1]);
  r.numbers["refine_seconds"] = result_->stats.seconds;
  r.numbers["energy_initial"] = result_->energy[0];
  r.numbers["energy_final"] = result_->energy[1];
  r.numbers["cycled_first"] = result_->stats.cycled[0];
  r.numbers["cycled_second"] = result_->stats.cycled[1];
  return r;
}

}  // namespace strata::layered_contours

STRATA_EXPORT_PLUGINS(strata::pluginEntry<strata::layered_contours::LayeredContoursMapper>(
    "layered_contours", "1.0.0",
    "Layered contours of free space (indoor omnistereo paper Sec. IV): four layers, initial plane "
    "segments, active contours"))
