#include "plugin.h"

#include "localizer_params.h"
#include "observations.h"

#include <strata/camera_models.h>
#include <strata/errors.h>
#include <strata/outputs.h>
#include <strata/registry.h>

#include <mrpt/obs/CObservationStereoImages.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace strata::model_localizer {

ParamSchema ModelLocalizer::schema() {
  ParamSchema s;
  localizerBinding().declare(s);
  return s;
}

void ModelLocalizer::configure(const Params& p) {
  const std::string& section = p.instance();
  const std::string& file = context().configFile;
  const LocalizerSettings settings = localizerBinding().read(p);
  LocalizerOptions o = settings.core;
  const GeometryOptions& g = o.geometry;
  for (int i = 0; i < 3; ++i)
    if (!(g.layerBounds[i] < g.layerBounds[i + 1]))
      throw ConfigError(file, section, "layer1_min",
                        "layer bounds must increase: layer1_min < layer2_min < layer3_min < "
                        "layer3_max");
  useLrf_ = settings.useLrf;
  useStereo_ = settings.useStereo;
  useTexture_ = settings.useTexture;
  if (!useLrf_ && !useStereo_)
    throw ConfigError(file, section, "use_lrf", "use_lrf and use_stereo are both false");
  correctDistance_ = settings.correctDistance;
  try {
    rows_ = parseTableRows(settings.tableRows);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(file, section, "table_rows", e.what());
  }

  Model model;
  model = loadModel(settings.modelDir);  // DataError naming the file and line
  if (model.candidates.empty())
    throw DataError(joinPath(model.folder, "candidates.tum"), DataError::kNoRecord,
                    "no candidate point");
  const std::size_t total = model.candidates.size();
  const std::string& cand = settings.candidates;
  if (cand == "all") {
    own_.candidates = total;
  } else {
    const auto n = parse::integer(cand);
    if (!n || *n < 1)
      throw ConfigError(file, section, "candidates",
                        "expected 'all' or a positive count, got '" + cand + "'");
    if (static_cast<std::size_t>(*n) > total)
      throw ConfigError(
          file, section, "candidates",
          std::to_string(*n) + " candidates asked, the model has " + std::to_string(total));
    own_.candidates = static_cast<std::size_t>(*n);
  }
  own_.kept = static_cast<std::size_t>(settings.kept);
  if (!useTexture_) o.hypotheses = 1;
  o.hypothesisSeparation =
      std::max(1, static_cast<int>(std::lround(settings.hypothesisSeparationDeg / 360.0 * g.bins)));
  if (useTexture_) {
    o.textureRows.push_back(own_);
    for (const TableRowSpec& r : rows_)
      if (r.candidates <= total) o.textureRows.push_back(r);
  }
  scanLabel_ = settings.scanLabel;
  pointsLabel_ = settings.pointsLabel;
  imageLabel_ = settings.imageLabel;
  pointStride_ = settings.pointStride;
  yawRefineBins_ = settings.yawRefineBins;
  localMap_ = LocalMapBuilder(static_cast<std::size_t>(settings.localFrames));
  core_ = std::make_unique<ModelLocalizerCore>(std::move(model), std::move(o));
}

void ModelLocalizer::process(Frame& frame) {
  const auto t0 = std::chrono::steady_clock::now();
  const GeometryOptions& g = core_->options().geometry;
  std::vector<LocalPoint> pts;
  if (useLrf_) {
    if (auto scan = frame.find<mrpt::obs::CObservation2DRangeScan>(scanLabel_))
      pts = lrfPoints(*scan);
    else
      ++framesWithoutScan_;
  }
  if (useStereo_) {
    auto cloud = frame.find<mrpt::obs::CObservation3DRangeScan>(pointsLabel_);
    if (cloud) {
      try {
        auto s = stereoPoints(*cloud, g, pointStride_);
        pts.insert(pts.end(), s.begin(), s.end());
      } catch (const std::invalid_argument& e) {
        throw DataError(frame.sourceRecord, frame.index, e.what());
      }
    } else {
      ++framesWithoutPoints_;
    }
  }
  Pose2 inc;
  if (frame.odometryIncrement) {
    const auto& m = frame.odometryIncrement->mean;
    inc = {m.x(), m.y(), m.yaw()};
  } else if (!first_) {
    ++framesWithoutOdometry_;
  }
  first_ = false;
  localMap_.push(std::move(pts), inc);
  const auto localPts = localMap_.points();
  const DistanceDistribution local = localDistribution(localPts, g);

  RgbImage img;
  FrameImage fi;
  if (useTexture_) {
    auto stereo = frame.find<mrpt::obs::CObservationStereoImages>(imageLabel_);
    if (stereo) {
      const auto rig = decodeRig(*stereo);
      if (!rig)
        throw DataError(frame.sourceRecord, frame.index,
                        "the stereo observation '" + stereo->sensorLabel +
                            "' carries no cylindrical panorama rig (strata/camera_models.h)");
      try {
        img = toRgb(stereo->imageLeft);
      } catch (const std::exception& e) {
        throw DataError(frame.sourceRecord, frame.index,
                        std::string("upper panorama (leftImage): ") + e.what());
      }
      if (img.width != rig->camera.width || img.height != rig->camera.height)
        throw DataError(frame.sourceRecord, frame.index,
                        "the upper panorama is " + std::to_string(img.width) + " x " +
                            std::to_string(img.height) + ", its camera model says " +
                            std::to_string(rig->camera.width) + " x " +
                            std::to_string(rig->camera.height));
      fi.image = &img;
      fi.camera = rig->camera;
      fi.cameraHeight = rig->upperCenter().z;
    } else {
      ++framesWithoutImage_;
    }
  }
  const auto results = core_->scoreFrame(local, fi);
  const std::size_t chosen = core_->choose(results, own_);
  const Candidate& c = core_->model().candidates[chosen];
  const double yaw = useTexture_ ? core_->refineYaw(chosen, results[chosen].yaw, fi, yawRefineBins_)
                                 : results[chosen].yaw;
  frame.pose = mrpt::poses::CPose3D(c.x, c.y, 0, yaw, 0, 0);

  FrameResult fr;
  fr.frame = frame.index;
  fr.chosen = chosen;
  fr.x = c.x;
  fr.y = c.y;
  fr.yaw = yaw;
  fr.localPoints = localPts.size();
  fr.observedBins = local.observedCount();
  if (frame.groundTruth) {
    const Pose2 truth{frame.groundTruth->x(), frame.groundTruth->y(), frame.groundTruth->yaw()};
    fr.hasTruth = true;
    fr.error = std::hypot(c.x - truth.x, c.y - truth.y);
    fr.yawError = std::abs(std::remainder(yaw - truth.yaw, 2 * M_PI));
    const auto s = toScores(frame.index, truth, core_->model(), results);
    scores_.insert(scores_.end(), s.begin(), s.end());
  }
  results_.push_back(fr);

  TrajectoryPose tp;
  tp.frameIndex = frame.index;
  tp.timestamp = frame.timestamp;
  tp.pose = *frame.pose;
  trajectory_.append(tp);
  secondsTotal_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<TableRow> ModelLocalizer::table() const {
  return computeTable1(scores_, core_->model().candidates.size(), rows_, correctDistance_,
                       core_->options().keptSeparation);
}

void ModelLocalizer::save() {
  const std::string& dir = context().outputDir;
  trajectory_.saveTum(joinPath(dir, "trajectory.tum"));
  writeTextFile(joinPath(dir, "localization_scores.csv"), scoresCsv(scores_));
  const auto rows = table();
  writeTextFile(joinPath(dir, "table1.md"), table1Markdown(rows, correctDistance_));
  writeTextFile(joinPath(dir, "table1.csv"), table1Csv(rows));
  std::ostringstream o;
  o << "frame,candidate,x,y,yaw_deg,has_truth,error_m,yaw_error_deg,local_points,observed_bins\n"
    << std::setprecision(8);
  for (const FrameResult& r : results_)
    o << r.frame << ',' << r.chosen << ',' << r.x << ',' << r.y << ',' << r.yaw * 180 / M_PI << ','
      << (r.hasTruth ? 1 : 0) << ',' << (r.hasTruth ? r.error : 0.0) << ','
      << (r.hasTruth ? r.yawError * 180 / M_PI : 0.0) << ',' << r.localPoints << ','
      << r.observedBins << "\n";
  writeTextFile(joinPath(dir, "localization.csv"), o.str());
}

Report ModelLocalizer::report() const {
  Report r;
  if (!core_) return r;
  r.numbers["frames"] = static_cast<double>(results_.size());
  r.numbers["candidates_in_model"] = static_cast<double>(core_->model().candidates.size());
  r.numbers["segments_in_model"] = static_cast<double>(core_->model().segments.size());
  r.numbers["candidates_used"] = static_cast<double>(own_.candidates);
  r.numbers["kept"] = static_cast<double>(own_.kept);
  r.numbers["frames_without_scan"] = static_cast<double>(framesWithoutScan_);
  r.numbers["frames_without_points"] = static_cast<double>(framesWithoutPoints_);
  r.numbers["frames_without_image"] = static_cast<double>(framesWithoutImage_);
  r.numbers["frames_without_odometry"] = static_cast<double>(framesWithoutOdometry_);
  r.numbers["time_per_frame_ms"] =
      results_.empty() ? 0.0 : 1e3 * secondsTotal_ / static_cast<double>(results_.size());
  std::size_t withTruth = 0, correct = 0;
  double errorSum = 0, yawErrorSum = 0;
  for (const FrameResult& f : results_)
    if (f.hasTruth) {
      ++withTruth;
      if (f.error <= correctDistance_) ++correct;
      errorSum += f.error;
      yawErrorSum += f.yawError;
    }
  if (withTruth) {
    r.numbers["position_error_mean_m"] = errorSum / withTruth;
    r.numbers["yaw_error_mean_deg"] = yawErrorSum / withTruth * 180 / M_PI;
  }
  r.numbers["frames_with_truth"] = static_cast<double>(withTruth);
  r.numbers["success_rate_pct"] = withTruth ? 100.0 * correct / withTruth : 0.0;
  for (const TableRow& t : table()) {
    if (!t.available) continue;
    const std::string k =
        "table1_" + std::to_string(t.spec.candidates) + "_" + std::to_string(t.spec.kept) + "_";
    r.numbers[k + "correct_geometry"] = static_cast<double>(t.correctGeometry);
    r.numbers[k + "correct_texture"] = static_cast<double>(t.correctTexture);
    r.numbers[k + "success_rate_pct"] = t.successRate;
    r.numbers[k + "geometry_only_success_pct"] = t.geometryOnlyRate;
  }
  r.texts["model_dir"] = core_->model().folder;
  r.texts["table1"] = "table1.md";
  r.texts["scores"] = "localization_scores.csv";
  return r;
}

}  // namespace strata::model_localizer

STRATA_EXPORT_PLUGINS(strata::pluginEntry<strata::model_localizer::ModelLocalizer>(
    "model_localizer", "1.0.0",
    "Localization against a textured layered-contour model: distance distributions, then "
    "texture SAD (indoor paper Sec. VII, Table I)"))
