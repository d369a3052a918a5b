#include "plugin.h"

#include "sensor_params.h"

#include "surface_check.h"

#include "scan_output.h"

#include <strata/errors.h>
#include <strata/outputs.h>
#include <strata/registry.h>

#include <chrono>
#include <cmath>
#include <cstdio>

namespace strata::virtual_scans {

namespace {
constexpr double kDeg = M_PI / 180.0;
}

ParamSchema VirtualScansSensor::schema() {
  ParamSchema s;
  sensorBinding().declare(s);
  return s;
}

void VirtualScansSensor::configure(const Params& p) {
  const SensorSettings settings = sensorBinding().read(p);
  inputLabel_ = settings.inputLabel;
  rayStep_ = settings.rayStep;
  missingIsError_ = settings.missingInput == MissingInput::Error;
  landmarkLabel_ = settings.landmarkLabel;
  obstacleLabel_ = settings.obstacleLabel;
  if (landmarkLabel_.empty() || obstacleLabel_.empty() || landmarkLabel_ == obstacleLabel_)
    throw ConfigError(context().configFile, p.instance(), "obstacle_label",
                      "landmark_label and obstacle_label must be two different, non-empty labels");

  AdapterOptions ao = settings.adapter;
  if (ao.maxRange > 0 && ao.maxRange <= ao.minRange)
    throw ConfigError(context().configFile, p.instance(), "max_range",
                      "max_range must be 0 (no limit) or larger than min_range");
  if (!settings.rotatingElevations.empty()) {
    std::vector<double> values;
    for (const std::string& t : parse::labels(settings.rotatingElevations)) {
      const auto v = parse::real(t);
      if (!v || *v < -90 || *v > 90)
        throw ConfigError(context().configFile, p.instance(), "rotating_elevations",
                          "'" + t + "' is not an elevation in degrees (-90 .. 90)");
      values.push_back(*v * kDeg);
    }
    if (values.size() < 2)
      throw ConfigError(context().configFile, p.instance(), "rotating_elevations",
                        "give two values (lowest and highest ring) or one per ring");
    ao.rotatingElevationsRad = values;
  }
  adapter_ = std::make_unique<ScanAdapter>(ao);

  PerceptionParams pp = settings.perception;
  if (pp.landmarkFilter.minNeighbours > 2 * pp.landmarkFilter.neighbourRays)
    throw ConfigError(
        context().configFile, p.instance(), "landmark_min_neighbours",
        "more neighbours required than the 2 * landmark_neighbour_rays rays searched");
  pp.obstacles.stepTolerance = pp.classification.hMin;
  perception_.setParams(pp);

  debugAll_ = false;
  debugFrames_.clear();
  for (const std::string& t : settings.debugFrames) {
    if (t == "all") {
      debugAll_ = true;
      continue;
    }
    const auto v = parse::integer(t);
    if (!v || *v < 0)
      throw ConfigError(context().configFile, p.instance(), "debug_frames",
                        "'" + t + "' is not a frame index (0, 1, ...) or 'all'");
    debugFrames_.insert(static_cast<std::size_t>(*v));
  }
  debugOptions_ = settings.debug;
}

bool VirtualScansSensor::debugWanted(std::size_t frameIndex) const {
  return debugAll_ || debugFrames_.count(frameIndex) > 0;
}

void VirtualScansSensor::process(Frame& frame) {
  using Clock = std::chrono::steady_clock;
  mrpt::obs::CObservation::Ptr input;
  for (const auto& o : frame.observations) {
    if (!o || (!inputLabel_.empty() && o->sensorLabel != inputLabel_)) continue;
    if (std::dynamic_pointer_cast<mrpt::obs::CObservation3DRangeScan>(o) ||
        std::dynamic_pointer_cast<mrpt::obs::CObservationRotatingScan>(o)) {
      input = o;
      break;
    }
  }
  const std::string source =
      frame.sourceRecord.empty() ? "frame " + std::to_string(frame.index) : frame.sourceRecord;
  if (!input) {
    if (missingIsError_)
      throw DataError(source, frame.index,
                      "frame " + std::to_string(frame.index) + " has no " +
                          (inputLabel_.empty() ? std::string("organised 3D scan")
                                               : "3D scan labelled '" + inputLabel_ + "'") +
                          " (CObservation3DRangeScan or CObservationRotatingScan)");
    ++skipped_;
    return;
  }

  const auto t0 = Clock::now();
  AdapterInfo info;
  try {
    if (auto s3 = std::dynamic_pointer_cast<mrpt::obs::CObservation3DRangeScan>(input))
      adapter_->convert(*s3, image_, info);
    else
      adapter_->convert(*std::dynamic_pointer_cast<mrpt::obs::CObservationRotatingScan>(input),
                        image_, info);
  } catch (const AdapterError& e) {
    throw DataError(source, frame.index,
                    "frame " + std::to_string(frame.index) + ", observation '" +
                        input->sensorLabel + "' (" + input->GetRuntimeClass()->className + ") " +
                        e.what());
  }
  const double adapterMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();

  perception_.run(image_, result_);

  const auto t1 = Clock::now();
  ScanOutputOptions so;
  so.timestamp = input->timestamp;
  so.groundZ = perception_.params().obstacles.groundZ;
  so.rayStep = rayStep_;
  so.label = landmarkLabel_;
  so.keepNearest = false;  // the most distant object is the landmark (paper 001, Sec. II.D)
  frame.observations.insert(toRangeScan(image_, result_.landmarks, so));
  so.label = obstacleLabel_;
  so.keepNearest = true;  // the nearest obstacle (Sec. II.E)
  frame.observations.insert(toRangeScan(image_, result_.obstacles, so));
  nonUniform_ += !image_.uniformColumns;
  const SurfaceCheck surfaces = checkSurfaces(image_, result_.landmarks);
  landmarkRays_ += surfaces.rays;
  landmarkMeasured_ += surfaces.measured;
  landmarkFlatVertical_ += surfaces.flatVertical;
  minLandmarks_ =
      frames_ == 0 ? result_.landmarks.count() : std::min(minLandmarks_, result_.landmarks.count());
  minObstacles_ =
      frames_ == 0 ? result_.obstacles.count() : std::min(minObstacles_, result_.obstacles.count());
  interlaced_ += info.shiftedColumnPairs * 2 > image_.cols;
  const double outputMs = std::chrono::duration<double, std::milli>(Clock::now() - t1).count();

  ++frames_;
  inputKind_ = info.source;
  const auto& r = result_;
  auto add = [&](const char* key, double v) { sums_[key] += v; };
  add("valid_points", static_cast<double>(r.validPoints));
  add("vertical_edges", static_cast<double>(r.edgeCounts.vertical));
  add("horizontal_edges", static_cast<double>(r.edgeCounts.horizontal));
  add("both_edges", static_cast<double>(r.edgeCounts.both));
  add("segments", static_cast<double>(r.segmentation.segments));
  add("flat_points", static_cast<double>(r.segmentation.flatPoints));
  add("rough_points", static_cast<double>(r.segmentation.roughPoints));
  add("absorbed_edge_points", static_cast<double>(r.segmentation.absorbedEdges));
  add("dissolved_segments", static_cast<double>(r.segmentation.dissolved));
  add("object_points", static_cast<double>(r.objectPoints));
  add("ground_points", static_cast<double>(r.validPoints - r.objectPoints));
  add("landmark_object_segments", static_cast<double>(r.landmarkCounts.objectSegments));
  add("landmark_candidates", static_cast<double>(r.landmarkCounts.candidates));
  add("landmark_foot_points", static_cast<double>(r.landmarkCounts.footPoints));
  add("landmark_points_unfiltered", static_cast<double>(r.landmarkCounts.points));
  add("landmark_removed_isolated", static_cast<double>(r.filterCounts.isolated));
  add("landmark_removed_dense", static_cast<double>(r.filterCounts.dense));
  add("landmark_points", static_cast<double>(r.landmarks.count()));
  add("obstacle_points", static_cast<double>(r.obstacleCounts.points));
  add("pixels_without_point", static_cast<double>(info.pixelsWithoutPoint));
  add("dropped_by_range", static_cast<double>(info.droppedByRange));
  add("ms_adapter", adapterMs);
  add("ms_edges", r.times.edges);
  add("ms_segmentation", r.times.segmentation);
  add("ms_classification", r.times.classification);
  add("ms_landmarks", r.times.landmarks);
  add("ms_obstacles", r.times.obstacles);
  add("ms_perception", r.times.total());
  add("ms_output", outputMs);
  const double total = adapterMs + r.times.total() + outputMs;
  add("ms_total", total);
  maxTotalMs_ = std::max(maxTotalMs_, total);
  maxAzimuthDeviation_ = std::max(maxAzimuthDeviation_, info.maxAzimuthDeviation);

  if (debugWanted(frame.index)) debug_.push_back(DebugFrame{frame.index, image_, result_});
}

void VirtualScansSensor::save() {
  for (const DebugFrame& d : debug_) {
    char stem[64];
    std::snprintf(stem, sizeof stem, "frame_%06zu", d.index);
    const struct {
      const char* suffix;
      mrpt::img::CImage (*render)(const RangeImage&, const PerceptionResult&,
                                  const DebugImageOptions&);
    } figures[] = {{"_fig2_edges.png", &renderEdges},
                   {"_fig3_segments.png", &renderSegments},
                   {"_fig5_classes.png", &renderClasses},
                   {"_fig6_scans.png", &renderScans}};
    for (const auto& f : figures) {
      const std::string path = joinPath(context().outputDir, std::string(stem) + f.suffix);
      const mrpt::img::CImage img = f.render(d.image, d.result, debugOptions_);
      writeAtomically(path, [&](const std::string& tmp) {
        if (!img.saveToFile(tmp)) throw OutputError(path, "cannot write the PNG image");
      });
    }
  }
}

Report VirtualScansSensor::report() const {
  Report rep;
  rep.numbers["frames"] = static_cast<double>(frames_);
  rep.numbers["frames_without_scan"] = static_cast<double>(skipped_);
  for (const auto& [key, sum] : sums_)
    rep.numbers["mean_" + key] = frames_ ? sum / static_cast<double>(frames_) : 0.0;
  rep.numbers["max_ms_total"] = maxTotalMs_;
  rep.numbers["max_azimuth_deviation_deg"] = maxAzimuthDeviation_ / kDeg;
  rep.numbers["frames_binned_by_azimuth"] = static_cast<double>(nonUniform_);
  // The independent check of the landmark rays (surface_check.h).
  rep.numbers["landmark_rays_checked"] = static_cast<double>(landmarkMeasured_);
  if (landmarkMeasured_ > 0)
    rep.numbers["landmark_share_on_vertical_flat_surface"] =
        static_cast<double>(landmarkFlatVertical_) / static_cast<double>(landmarkMeasured_);
  rep.numbers["min_landmark_points"] = static_cast<double>(minLandmarks_);
  rep.numbers["min_obstacle_points"] = static_cast<double>(minObstacles_);
  rep.numbers["frames_interlaced"] = static_cast<double>(interlaced_);
  rep.numbers["debug_frames_written"] = static_cast<double>(debug_.size());
  if (!inputKind_.empty()) rep.texts["input"] = inputKind_;
  return rep;
}

}  // namespace strata::virtual_scans

STRATA_EXPORT_PLUGINS(strata::pluginEntry<strata::virtual_scans::VirtualScansSensor>(
    "virtual_scans", "1.0.0",
    "Virtual landmark and obstacle 2D scans from an organised 3D scan (urban paper, Sec. II)"))
