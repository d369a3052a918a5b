#include "plugin.h"

#include <strata/errors.h>
#include <strata/outputs.h>
#include <strata/param_binding.h>
#include <strata/registry.h>

#include <mrpt/core/bits_math.h>

#include <cmath>
#include <cstdio>

namespace strata::occupancy_grid_2d {

namespace {

using Grid = mrpt::maps::COccupancyGridMap2D;

const std::vector<std::pair<std::string, Grid::TLikelihoodMethod>>& likelihoodMethods() {
  static const std::vector<std::pair<std::string, Grid::TLikelihoodMethod>> m = {
      {"likelihood_field_thrun", Grid::lmLikelihoodField_Thrun},
      {"likelihood_field_ii", Grid::lmLikelihoodField_II},
      {"mean_information", Grid::lmMeanInformation},
      {"ray_tracing", Grid::lmRayTracing},
      {"consensus", Grid::lmConsensus},
      {"cells_difference", Grid::lmCellsDifference},
      {"consensus_owa", Grid::lmConsensusOWA}};
  return m;
}

bool finitePose(const mrpt::poses::CPose3D& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()) &&
         std::isfinite(p.yaw()) && std::isfinite(p.pitch()) && std::isfinite(p.roll());
}

}  // namespace

namespace {

/// Everything the mapper reads. The MRPT options keep MRPT's defaults (the docs say which).
struct MapperSettings {
  std::vector<std::string> labels;  ///< empty: every 2D scan
  std::string product = "grid";
  GridOptions grid;
  /// deg; sets grid.insertion.horizontalTolerance (rad, float): MRPT's default 0.05 deg
  double horizontalToleranceDeg = 0.05;
  long long maxCells = 200000000;
  long long publishEvery = 0;
  std::string basename = "map";
  int pngCellPixels = 1;
  grid::RosMapOptions ros;
};

using strata::ParamBinding;

// MRPT's scan insertion (TInsertionOptions).
ParamBinding<MapperSettings> insertionKeys() {
  using S = MapperSettings;
  using I = Grid::TInsertionOptions;
  const auto certainties =
      ParamBinding<I>()
          .real("max_range", &I::maxDistanceInsertion)
          .unitIs("m")
          .min(0.01)
          .describe("Cells farther than this from the sensor are not updated (MRPT default 15)")
          .real("occupied_certainty", &I::maxOccupancyUpdateCertainty)
          .range(0.5, 1)
          .describe("Occupancy of one hit, MRPT maxOccupancyUpdateCertainty (MRPT default 0.65)")
          .real("free_certainty", &I::maxFreenessUpdateCertainty)
          .range(0, 1)
          .describe(
              "Freeness of one ray pass, maxFreenessUpdateCertainty; 0 = occupied_certainty "
              "(MRPT default 0)")
          .real("free_certainty_no_echo", &I::maxFreenessInvalidRanges)
          .range(0, 1)
          .describe(
              "Same for rays without echo, maxFreenessInvalidRanges; 0 = occupied_certainty "
              "(MRPT default 0)")
          .boolean("invalid_ranges_as_free", &I::considerInvalidRangesAsFreeSpace)
          .describe(
              "Rays without echo clear space up to half the previous valid range (MRPT "
              "default true)")
          .integer("decimation", &I::decimation)
          .range(1, 1000)
          .describe("Insert every n-th ray (MRPT default 1)");
  return ParamBinding<S>()
      .group(&S::grid, ParamBinding<GridOptions>().group(&GridOptions::insertion, certainties))
      .real("horizontal_tolerance", &S::horizontalToleranceDeg)
      .unitIs("deg")
      .range(0, 90)
      .describe(
          "Scans whose sensor pitch or roll exceeds this are not inserted (MRPT default "
          "0.05)")
      .group(&S::grid, ParamBinding<GridOptions>().group(
                           &GridOptions::insertion,
                           ParamBinding<I>()
                               .boolean("widening_beams", &I::wideningBeamsWithDistance)
                               .describe("Rays widen with distance instead of being lines (MRPT "
                                         "default false)")));
}

// MRPT's likelihood options, stored with the grid (TLikelihoodOptions).
ParamBinding<GridOptions> likelihoodKeys() {
  using L = Grid::TLikelihoodOptions;
  return ParamBinding<GridOptions>().group(
      &GridOptions::likelihood,
      ParamBinding<L>()
          .choice("likelihood_method", &L::likelihoodMethod, likelihoodMethods())
          .describe("Stored with the grid for localizers that use it (MRPT default "
                    "likelihood_field_thrun)")
          .real("lf_std_hit", &L::LF_stdHit)
          .unitIs("m")
          .min(1e-4)
          .describe("Likelihood field: range sigma (MRPT default 0.35)")
          .real("lf_max_range", &L::LF_maxRange)
          .unitIs("m")
          .min(0.01)
          .describe("Likelihood field: maximum sensor range (MRPT default 81)")
          .integer("lf_decimation", &L::LF_decimation)
          .range(1, 1000)
          .describe("Likelihood field: use every n-th point (MRPT default 5)")
          .real("lf_max_corrs_distance", &L::LF_maxCorrsDistance)
          .unitIs("m")
          .min(0)
          .describe("Likelihood field: correspondence search distance (MRPT default 0.3)"));
}

const ParamBinding<MapperSettings>& mapperBinding() {
  using S = MapperSettings;
  using G = GridOptions;
  using R = grid::RosMapOptions;
  static const auto b =
      ParamBinding<S>()
          .labels("labels", &S::labels)
          .describe("Sensor labels of the 2D scans to insert; empty: every CObservation2DRangeScan")
          .string("product", &S::product)
          .describe("Published as <instance>.<product> (COccupancyGridMap2D)")
          .group(&S::grid,
                 ParamBinding<G>()
                     .real("resolution", &G::resolution)
                     .unitIs("m")
                     .range(0.001, 100)
                     .describe("Cell size")
                     .real("x_min", &G::xMin)
                     .unitIs("m")
                     .describe("Initial extent, left edge")
                     .real("x_max", &G::xMax)
                     .unitIs("m")
                     .describe("Initial extent, right edge")
                     .real("y_min", &G::yMin)
                     .unitIs("m")
                     .describe("Initial extent, bottom edge")
                     .real("y_max", &G::yMax)
                     .unitIs("m")
                     .describe("Initial extent, top edge")
                     .boolean("auto_grow", &G::autoGrow)
                     .describe("Grow the grid as scans reach beyond it (else: crop the result to "
                               "the extent)"))
          .append(insertionKeys())
          .group(&S::grid, likelihoodKeys())
          .integer("max_cells", &S::maxCells)
          .range(1, 4e9)
          .describe(
              "A scan that would grow the grid beyond this many cells is a data error (a pose "
              "far off); 2e8 cells take 400 MB")
          .group(&S::grid, ParamBinding<G>()
                               .boolean("keep_scans", &G::keepScans)
                               .describe("Keep the scans (compactly) to re-render the grid when "
                                         "past poses are revised"))
          .integer("publish_every", &S::publishEvery)
          .range(0, 1000000)
          .describe(
              "Also publish a copy of the grid during the run after every this many frames with "
              "scans (0: only in finalize, at the final poses)")
          .outputName("basename", &S::basename)
          .describe("Output file stem: <basename>.gridmap.gz, .png, .pgm and .yaml")
          .integer("png_cell_pixels", &S::pngCellPixels)
          .range(1, 16)
          .describe("Pixels per cell in the PNG")
          .group(&S::ros, ParamBinding<R>()
                              .real("ros_occupied_thresh", &R::occupiedThresh)
                              .range(0, 1)
                              .describe("PGM/YAML: p(occupied) at or above this is written "
                                        "occupied (ROS default 0.65)")
                              .real("ros_free_thresh", &R::freeThresh)
                              .range(0, 1)
                              .describe("PGM/YAML: p(occupied) at or below this is written free "
                                        "(ROS default 0.196)"));
  return b;
}

}  // namespace

ParamSchema OccupancyGridMapper::schema() {
  ParamSchema s;
  mapperBinding().declare(s);
  return s;
}

void OccupancyGridMapper::configure(const Params& params) {
  const std::string& file = context().configFile;
  const std::string& section = params.instance();
  const MapperSettings settings = mapperBinding().read(params);
  if (settings.product.empty())
    throw ConfigError(file, section, "product", "must name the product, e.g. product = grid");
  productName_ = context().instance + "." + settings.product;
  basename_ = settings.basename;
  if (basename_.empty() || basename_.find('/') != std::string::npos)
    throw ConfigError(file, section, "basename", "must be a plain file name stem, e.g. map");
  labels_.insert(settings.labels.begin(), settings.labels.end());

  options_ = settings.grid;
  if (!(options_.xMax - options_.xMin >= options_.resolution))
    throw ConfigError(file, section, "x_max", "x_max must exceed x_min by at least one cell");
  if (!(options_.yMax - options_.yMin >= options_.resolution))
    throw ConfigError(file, section, "y_max", "y_max must exceed y_min by at least one cell");
  const double cells = (options_.xMax - options_.xMin) / options_.resolution *
                       ((options_.yMax - options_.yMin) / options_.resolution);
  auto& ins = options_.insertion;
  for (auto [key, v] : {std::pair{"free_certainty", ins.maxFreenessUpdateCertainty},
                        std::pair{"free_certainty_no_echo", ins.maxFreenessInvalidRanges}})
    if (v != 0 && v < 0.5f)
      throw ConfigError(file, section, key,
                        "must be 0 (same as occupied_certainty) or a certainty in [0.5, 1]");
  ins.horizontalTolerance = static_cast<float>(mrpt::DEG2RAD(settings.horizontalToleranceDeg));

  ros_ = settings.ros;
  if (!(ros_.freeThresh < ros_.occupiedThresh))
    throw ConfigError(
        file, section, "ros_free_thresh",
        "must be below ros_occupied_thresh (" + params.values().at("ros_occupied_thresh") + ")");
  cellPixels_ = settings.pngCellPixels;
  publishEvery_ = settings.publishEvery;
  maxCells_ = static_cast<double>(settings.maxCells);
  if (cells > maxCells_)
    throw ConfigError(file, section, "max_cells",
                      "the initial extent alone needs " + std::to_string(std::llround(cells)) +
                          " cells, more than max_cells");
  builder_ = std::make_unique<GridBuilder>(options_);
}

std::vector<ProductDecl> OccupancyGridMapper::provides() const {
  return {ProductDecl::of<mrpt::maps::COccupancyGridMap2D>(productName_, "COccupancyGridMap2D")};
}

void OccupancyGridMapper::followTrajectory(const Trajectory& trajectory, bool force) {
  if (!force && seenRevision_ && *seenRevision_ == trajectory.revision()) return;
  if (seenRevision_ && trajectory.revision() != *seenRevision_) ++revisionsSeen_;
  seenRevision_ = trajectory.revision();
  if (!options_.keepScans) {
    if (trajectory.revision() > 0) {
      if (revisionsIgnored_ == 0)
        context().log.warn(
            "the trajectory was revised but keep_scans = false: the grid uses the poses as first "
            "estimated");
      revisionsIgnored_ = trajectory.revision();
    }
    return;
  }
  const auto& scans = builder_->scans();
  for (std::size_t i = 0; i < scans.size();) {
    const std::size_t frame = scans[i].frame;
    if (const auto e = trajectory.entryOf(frame))
      builder_->revisePose(frame, trajectory.poses()[*e].pose);
    while (i < scans.size() && scans[i].frame == frame) ++i;
  }
}

void OccupancyGridMapper::checkGrowth(const Frame& frame,
                                      const mrpt::obs::CObservation2DRangeScan& scan) const {
  // The grid MRPT would need to hold this scan: the current one plus the reach of the rays
  // (and the margins MRPT adds when it grows), at the grid's resolution.
  const auto& g = builder_->grid();
  const mrpt::poses::CPose3D sensor = *frame.pose + scan.sensorPose;
  const double reach =
      std::min<double>(options_.insertion.maxDistanceInsertion, std::max(0.0f, scan.maxRange)) +
      3.0 + 30 * options_.resolution;
  const double x0 = std::min<double>(g.getXMin(), sensor.x() - reach);
  const double x1 = std::max<double>(g.getXMax(), sensor.x() + reach);
  const double y0 = std::min<double>(g.getYMin(), sensor.y() - reach);
  const double y1 = std::max<double>(g.getYMax(), sensor.y() + reach);
  const double cells = (x1 - x0) / options_.resolution * ((y1 - y0) / options_.resolution);
  if (cells > maxCells_) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "the scan at (%.1f, %.1f) m would grow the grid to %.3g cells "
                  "(x %.1f..%.1f, y %.1f..%.1f m), above max_cells = %.3g: is the pose right?",
                  sensor.x(), sensor.y(), cells, x0, x1, y0, y1, maxCells_);
    throw DataError(frame.sourceRecord, frame.index, buf);
  }
}

void OccupancyGridMapper::process(const Frame& frame, const Trajectory& trajectory) {
  ++frames_;
  followTrajectory(trajectory, false);
  if (!frame.pose) {
    ++framesWithoutPose_;
    return;
  }
  if (!finitePose(*frame.pose))
    throw DataError(frame.sourceRecord, frame.index,
                    "the robot pose of this frame is not finite (NaN or infinite)");
  bool any = false;
  for (const auto& o : frame.observations) {
    if (!o || (!labels_.empty() && !labels_.count(o->sensorLabel))) continue;
    const auto scan = std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(o);
    if (!scan) continue;
    if (!finitePose(scan->sensorPose))
      throw DataError(frame.sourceRecord, frame.index,
                      "scan '" + scan->sensorLabel + "' has a sensor pose that is not finite");
    ++scansSeen_;
    checkGrowth(frame, *scan);
    builder_->insert(frame.index, *scan, *frame.pose);
    any = true;
  }
  if (!any) {
    ++framesWithoutScan_;
    return;
  }
  if (publishEvery_ > 0 && ++framesSincePublish_ >= static_cast<std::size_t>(publishEvery_)) {
    if (builder_->stale()) builder_->rebuild();
    // A copy: the live grid keeps changing under the consumers otherwise.
    context().products->put(productName_,
                            std::make_shared<mrpt::maps::COccupancyGridMap2D>(*builder_->result()),
                            context().instance);
    framesSincePublish_ = 0;
    ++publications_;
  }
}

void OccupancyGridMapper::trajectoryFinal(const Trajectory& trajectory) {
  followTrajectory(trajectory, true);
}

void OccupancyGridMapper::finalize() {
  if (builder_->stale()) builder_->rebuild();
  result_ = builder_->result();
  context().products->put(productName_, result_, context().instance);
  ++publications_;
}

void OccupancyGridMapper::save() {
  if (!result_) finalize();
  const std::string dir = context().outputDir;
  grid::saveGridmapGz(*result_, joinPath(dir, basename_ + ".gridmap.gz"));
  grid::saveRosMap(*result_, dir, basename_, ros_);
  char caption[200];
  const auto& st = builder_->stats();
  std::snprintf(caption, sizeof caption, "%s: %zu scans from %zu frames%s", productName_.c_str(),
                st.inserted, frames_ - framesWithoutPose_,
                st.rebuilds ? ", re-rendered from revised poses" : "");
  grid::saveGridPng(*result_, joinPath(dir, basename_ + ".png"), cellPixels_, caption);
}

Report OccupancyGridMapper::report() const {
  Report r;
  const auto& st = builder_->stats();
  r.texts["product"] = productName_;
  r.numbers["frames"] = static_cast<double>(frames_);
  r.numbers["frames_without_pose"] = static_cast<double>(framesWithoutPose_);
  r.numbers["frames_without_scan"] = static_cast<double>(framesWithoutScan_);
  r.numbers["scans_seen"] = static_cast<double>(scansSeen_);
  r.numbers["publications"] = static_cast<double>(publications_);
  r.numbers["scans_inserted"] = static_cast<double>(st.inserted);
  r.numbers["scans_not_horizontal"] = static_cast<double>(st.nonPlanar);
  r.numbers["ranges_sanitized"] = static_cast<double>(st.sanitizedRanges);
  r.numbers["rebuilds"] = static_cast<double>(st.rebuilds);
  r.numbers["revisions_seen"] = static_cast<double>(revisionsSeen_);
  r.numbers["revisions_ignored"] = static_cast<double>(revisionsIgnored_);
  r.numbers["kept_scan_bytes"] = static_cast<double>(builder_->keptBytes());
  if (result_) {
    const auto& g = *result_;
    r.numbers["cells_x"] = g.getSizeX();
    r.numbers["cells_y"] = g.getSizeY();
    r.numbers["x_min_m"] = g.getXMin();
    r.numbers["x_max_m"] = g.getXMax();
    r.numbers["y_min_m"] = g.getYMin();
    r.numbers["y_max_m"] = g.getYMax();
    std::size_t occ = 0, fre = 0;
    for (unsigned y = 0; y < g.getSizeY(); ++y)
      for (unsigned x = 0; x < g.getSizeX(); ++x) {
        const double p = 1.0 - g.getCell(x, y);
        occ += p >= ros_.occupiedThresh;
        fre += p <= ros_.freeThresh;
      }
    r.numbers["cells_occupied"] = static_cast<double>(occ);
    r.numbers["cells_free"] = static_cast<double>(fre);
    r.numbers["cells_unknown"] = static_cast<double>(g.getSizeX() * g.getSizeY() - occ - fre);
  }
  return r;
}

}  // namespace strata::occupancy_grid_2d

STRATA_EXPORT_PLUGINS(strata::pluginEntry<strata::occupancy_grid_2d::OccupancyGridMapper>(
    "occupancy_grid_2d", "1.0.0",
    "MRPT occupancy grid from 2D scans, re-rendered when the trajectory is revised"))
