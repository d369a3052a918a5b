#include "plugin.h"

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
  s.required("model_dir", ParamType::Path)
      .describe(
          "output folder of the textured_model instance: segments.csv, textures/, "
          "candidates.tum");
  s.string("candidates", "all")
      .describe(
          "candidate points used: 'all' of candidates.tum, or a count N (every n-th, "
          "e.g. 50 of 100; Table I)");
  s.integer("kept", 20)
      .min(1)
      .describe(
          "candidates kept after the geometry matching for the texture matching (Table I: 5-20)");
  s.real("kept_separation", 0.0)
      .unitIs("m")
      .range(0, 20)
      .describe("kept candidates are at least this far apart (0: the plain best k, as the paper)");
  s.integer("local_frames", 10)
      .min(1)
      .describe("consecutive frames forming the local 3D map (Sec. VII: 10)");
  s.integer("angular_bins", 360)
      .range(8, 7200)
      .describe("angular bins of the distance distributions over 360 deg (orientation step)");
  s.real("max_distance", 3.0)
      .unitIs("m")
      .range(0.1, 50)
      .describe("segments and local points within this distance of the robot (Sec. VII: 3 m)");
  s.real("layer1_min", 0.60)
      .unitIs("m")
      .describe("bottom of layer 1; below is layer 0, the LRF's (Sec. IV-A: 60 cm)");
  s.real("layer2_min", 0.85).unitIs("m").describe("bottom of layer 2 (Sec. IV-A: 85 cm)");
  s.real("layer3_min", 1.20).unitIs("m").describe("bottom of layer 3 (Sec. IV-A: 120 cm)");
  s.real("layer3_max", 1.60).unitIs("m").describe("top of layer 3 (Sec. IV-A: 160 cm)");
  s.real("min_point_range", 0.30)
      .unitIs("m")
      .min(0)
      .describe("local points nearer to the robot centre are ignored (the robot itself)");
  s.real("bin_quantile", 0.1)
      .range(0, 1)
      .describe(
          "a local bin's distance is this quantile of its points' distances (0 = nearest point)");
  s.real("bin_difference_cap", 0.6)
      .unitIs("m")
      .min(0)
      .describe(
          "each bin adds at most this much to the geometry SAD (objects the model lacks cost a "
          "bounded amount); 0: the paper's plain SAD");
  s.integer("min_points_per_bin", 1)
      .min(1)
      .describe("a local bin with fewer points counts as unobserved (left out of the SAD)");
  s.real("texture_max_distance", 10.0)
      .unitIs("m")
      .min(0.1)
      .describe("segments farther from the candidate are not projected into the panorama");
  s.integer("texture_pixel_stride", 1)
      .range(1, 16)
      .describe("texture SAD on every n-th column and row of the panorama");
  s.choice("texture_working_size", "64", {"16", "32", "64", "128", "256"})
      .describe("textures are box-filtered to this side (texels) before matching");
  s.real("texture_min_mapped_fraction", 0.02)
      .range(0, 1)
      .describe("candidates mapping less of the panorama get no texture score");
  s.integer("orientation_hypotheses", 3)
      .range(1, 36)
      .describe(
          "orientations per candidate tried by the texture matching: the best SAD shifts, "
          "hypothesis_separation apart (1: the geometry's best only)");
  s.real("hypothesis_separation", 30)
      .unitIs("deg")
      .range(1, 180)
      .describe("minimum angle between two orientation hypotheses of a candidate");
  s.real("texture_yaw_search", 12)
      .unitIs("deg")
      .range(0, 180)
      .describe(
          "each orientation hypothesis is searched +- this much by the texture SAD before the "
          "comparison (0: the geometry's orientations only, the paper)");
  s.real("texture_yaw_search_step", 3).unitIs("deg").range(0.1, 90).describe("step of that search");
  s.integer("texture_yaw_search_stride", 3)
      .range(1, 16)
      .describe("that search compares every n-th pixel column and row");
  s.integer("yaw_refine_bins", 3)
      .range(0, 90)
      .describe(
          "the chosen candidate's orientation is refined by texture SAD over +- this many angular "
          "bins, in half-bin steps (0: the geometry's orientation)");
  s.real("correct_distance", 1.5)
      .unitIs("m")
      .min(0)
      .describe(
          "a test position is correct when the chosen candidate is this near (Sec. VII: 1.5 m)");
  s.string("table_rows", "50/5, 50/10, 100/10, 100/20")
      .describe("Table I rows as candidates/kept, evaluated from one run");
  s.string("scan_label", "")
      .describe("label of the LRF CObservation2DRangeScan (empty: the first)");
  s.string("points_label", "OMNI_POINTS")
      .describe("label of the omnistereo CObservation3DRangeScan (omnistereo_points' output)");
  s.string("image_label", "")
      .describe(
          "label of the CObservationStereoImages whose leftImage is the upper panorama (empty: "
          "first)");
  s.integer("point_stride", 1).range(1, 64).describe("use every n-th omnistereo point");
  s.boolean("use_lrf", true).describe("LRF points in layer 0 of the local map");
  s.boolean("use_stereo", true).describe("omnistereo points in layers 1-3 of the local map");
  s.boolean("use_texture", true)
      .describe("texture matching after the geometry (false: the best geometry wins)");
  return s;
}

void ModelLocalizer::configure(const Params& p) {
  const std::string& section = p.instance();
  const std::string& file = context().configFile;
  LocalizerOptions o;
  GeometryOptions& g = o.geometry;
  g.bins = static_cast<int>(p.getInt("angular_bins"));
  g.maxDistance = p.getReal("max_distance");
  g.layerBounds[0] = p.getReal("layer1_min");
  g.layerBounds[1] = p.getReal("layer2_min");
  g.layerBounds[2] = p.getReal("layer3_min");
  g.layerBounds[3] = p.getReal("layer3_max");
  for (int i = 0; i < 3; ++i)
    if (!(g.layerBounds[i] < g.layerBounds[i + 1]))
      throw ConfigError(file, section, "layer1_min",
                        "layer bounds must increase: layer1_min < layer2_min < layer3_min < "
                        "layer3_max");
  g.minPointRange = p.getReal("min_point_range");
  g.binQuantile = p.getReal("bin_quantile");
  g.differenceCap = p.getReal("bin_difference_cap");
  g.minPointsPerBin = static_cast<int>(p.getInt("min_points_per_bin"));
  useLrf_ = p.getBool("use_lrf");
  useStereo_ = p.getBool("use_stereo");
  useTexture_ = p.getBool("use_texture");
  if (!useLrf_ && !useStereo_)
    throw ConfigError(file, section, "use_lrf", "use_lrf and use_stereo are both false");
  o.texture.maxDistance = p.getReal("texture_max_distance");
  o.texture.pixelStride = static_cast<int>(p.getInt("texture_pixel_stride"));
  o.texture.minMappedFraction = p.getReal("texture_min_mapped_fraction");
  o.texture.workingSize = std::stoi(p.getString("texture_working_size"));
  correctDistance_ = p.getReal("correct_distance");
  try {
    rows_ = parseTableRows(p.getString("table_rows"));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(file, section, "table_rows", e.what());
  }

  Model model;
  model = loadModel(p.getPath("model_dir"));  // DataError naming the file and line
  if (model.candidates.empty())
    throw DataError(joinPath(model.folder, "candidates.tum"), DataError::kNoRecord,
                    "no candidate point");
  const std::size_t total = model.candidates.size();
  const std::string& cand = p.getString("candidates");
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
  own_.kept = static_cast<std::size_t>(p.getInt("kept"));
  o.keptSeparation = p.getReal("kept_separation");
  o.hypotheses = useTexture_ ? static_cast<int>(p.getInt("orientation_hypotheses")) : 1;
  o.yawSearch = mrpt::DEG2RAD(p.getReal("texture_yaw_search"));
  o.yawSearchStep = mrpt::DEG2RAD(p.getReal("texture_yaw_search_step"));
  o.yawSearchStride = static_cast<int>(p.getInt("texture_yaw_search_stride"));
  o.hypothesisSeparation = std::max(
      1, static_cast<int>(std::lround(p.getReal("hypothesis_separation") / 360.0 * g.bins)));
  if (useTexture_) {
    o.textureRows.push_back(own_);
    for (const TableRowSpec& r : rows_)
      if (r.candidates <= total) o.textureRows.push_back(r);
  }
  scanLabel_ = p.getString("scan_label");
  pointsLabel_ = p.getString("points_label");
  imageLabel_ = p.getString("image_label");
  pointStride_ = static_cast<int>(p.getInt("point_stride"));
  yawRefineBins_ = static_cast<int>(p.getInt("yaw_refine_bins"));
  localMap_ = LocalMapBuilder(static_cast<std::size_t>(p.getInt("local_frames")));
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
