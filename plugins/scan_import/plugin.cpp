#include "plugin.h"

#include "preview.h"
#include "source_params.h"

#include <strata/errors.h>
#include <strata/outputs.h>
#include <strata/registry.h>

#include <mrpt/math/CMatrixFixed.h>

#include <cmath>
#include <filesystem>

namespace strata::scan_import {

namespace {

constexpr double kDeg = M_PI / 180.0;

std::string fileName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// ScanFrameBuilder

void ScanFrameBuilder::build(Frame& frame, const std::string& record, const ScanData& data,
                             const std::vector<ReturnKind>& kinds, const ReturnCounts& counts,
                             const OrganiseResult& organised,
                             const std::optional<mrpt::poses::CPose3D>& pose) {
  const double t = s_.startTime + s_.period * static_cast<double>(frames_);
  frame.timestamp = mrpt::Clock::fromDouble(t);
  frame.sourceRecord = record;
  ObservationOptions oo = s_.obs;
  oo.timestamp = frame.timestamp;

  const bool haveImage = organised.image.has_value();
  OutputKind out = s_.output;
  if (out == OutputKind::Auto) out = haveImage ? OutputKind::RangeScan : OutputKind::PointCloud;
  if ((out == OutputKind::RangeScan || out == OutputKind::Both) && !haveImage)
    throw DataError(record, DataError::kNoRecord,
                    "no range image for this scan (the file is not organised); set organise = "
                    "auto or grid, or output = point_cloud");
  if (out == OutputKind::RangeScan || out == OutputKind::Both) {
    RangeScanFigures fig;
    auto obs = makeRangeScan(data, kinds, *organised.image, oo, &fig);
    unrepresentable_ += fig.unrepresentable;
    rangeUnits_ = fig.rangeUnits;
    frame.observations.insert(obs);
  }
  if (out == OutputKind::PointCloud || out == OutputKind::Both) {
    ObservationOptions co = oo;
    if (out == OutputKind::Both) co.label = oo.label + "_cloud";
    frame.observations.insert(makePointCloud(data, kinds, co));
  }

  if (pose) {
    // The file gives the pose of its point frame; the robot frame is sensor_pose below it.
    const mrpt::poses::CPose3D robot = *pose + (-s_.obs.sensorPose);
    if (s_.poseIsGroundTruth) {
      frame.groundTruth = robot;
    } else {
      frame.odometryAbsolute = robot;
      if (previousRobot_) {
        mrpt::math::CMatrixDouble66 cov;
        cov.setZero();
        const double sx = s_.sigmaXyz * s_.sigmaXyz, sa = std::pow(s_.sigmaAngleDeg * kDeg, 2);
        for (int i = 0; i < 3; ++i) {
          cov(i, i) = sx;
          cov(i + 3, i + 3) = sa;
        }
        frame.odometryIncrement = mrpt::poses::CPose3DPDFGaussian(robot - *previousRobot_, cov);
      }
      previousRobot_ = robot;
    }
    ++withPose_;
  } else {
    previousRobot_.reset();  // no increment across a scan without pose
    ++withoutPose_;
  }

  counts_.add(counts);
  if (haveImage) {
    const RangeImage& im = *organised.image;
    fillSum_ += im.fillRatio();
    lastRows_ = im.rows;
    lastCols_ = im.cols;
    if (im.method == "profiles") ++byProfiles_;
    if (im.method == "grid") ++byGrid_;
    if (im.method == "file") ++byFile_;
  } else {
    ++unorganised_;
  }
  if (organised.profiles) {
    lastProfiles_ = organised.profiles;
    if (!organised.profiles->ok) lastProfileFailure_ = organised.profiles->failure;
    if (organised.profiles->ok) profileFigures_.add(*organised.profiles);
  }
  if (static_cast<int>(previews_.size()) < s_.previews)
    previews_.push_back({fileName(record), data, kinds, organised.image});
  ++frames_;
}

void ScanFrameBuilder::savePreviews(const std::string& dir) const {
  for (std::size_t i = 0; i < previews_.size(); ++i) {
    const auto& p = previews_[i];
    char stem[32];
    std::snprintf(stem, sizeof(stem), "scan_%03zu", i);
    writeTopViewPng(joinPath(dir, std::string(stem) + "_top.png"), p.data, p.kinds, p.name);
    if (p.image)
      writeRangeImagePng(joinPath(dir, std::string(stem) + "_range.png"), *p.image, p.name);
  }
}

void ScanFrameBuilder::fillReport(Report& r) const {
  auto n = [&](const char* key, double v) { r.numbers[key] = v; };
  n("frames", static_cast<double>(frames_));
  n("entries", static_cast<double>(counts_.entries));
  n("valid_points", static_cast<double>(counts_.valid));
  n("no_return_zero", static_cast<double>(counts_.zero));
  n("no_return_max_range", static_cast<double>(counts_.maxRange));
  n("rejected_too_near", static_cast<double>(counts_.tooNear));
  n("rejected_too_far", static_cast<double>(counts_.tooFar));
  n("nan_points_dropped", static_cast<double>(counts_.notFinite));
  if (counts_.noReturnRange) n("no_return_range_m", *counts_.noReturnRange);
  n("frames_with_pose", static_cast<double>(withPose_));
  n("frames_without_pose", static_cast<double>(withoutPose_));
  n("organised_by_profiles", static_cast<double>(byProfiles_));
  n("organised_by_grid", static_cast<double>(byGrid_));
  n("organised_by_file", static_cast<double>(byFile_));
  n("unorganised", static_cast<double>(unorganised_));
  if (frames_ > unorganised_) {
    n("mean_fill_ratio", fillSum_ / static_cast<double>(frames_ - unorganised_));
    n("image_rows", static_cast<double>(lastRows_));
    n("image_cols", static_cast<double>(lastCols_));
  }
  if (rangeUnits_ > 0) n("range_units_m", rangeUnits_);
  n("unrepresentable_ranges", static_cast<double>(unrepresentable_));
  if (lastProfiles_ && lastProfiles_->ok) {
    n("profiles", static_cast<double>(lastProfiles_->profiles));
    n("beams_per_profile", static_cast<double>(lastProfiles_->beams));
    n("beam_step_deg", lastProfiles_->beamStepDeg);
    n("profile_step_deg", lastProfiles_->profileStepDeg);
    n("beam_span_deg", lastProfiles_->beamSpanDeg);
    n("profile_span_deg", lastProfiles_->profileSpanDeg);
    r.texts["raw_scans_are"] = lastProfiles_->columnsAreRawScans ? "columns" : "rows";
  }
  if (!lastProfileFailure_.empty()) r.texts["profile_detection_failed"] = lastProfileFailure_;
  profileFigures_.fillReport(r);
}

void ProfileFigures::add(const ProfileStructure& p) {
  auto minMax = [](MinMax& m, double v) {
    m.min = m.count ? std::min(m.min, v) : v;
    m.max = m.count ? std::max(m.max, v) : v;
    m.sum += v;
    ++m.count;
  };
  minMax(profiles, static_cast<double>(p.profiles));
  minMax(beams, static_cast<double>(p.beams));
  minMax(beamResidualRms, p.beamResidualRms);
  minMax(outliers, static_cast<double>(p.outliers));
  if (p.model != "estimated") return;
  ++estimated;
  calibrated += p.calibrated;
  interlaced += p.interlaced;
  minMax(height, p.centreHeight);
  minMax(offset, p.centreOffset);
  minMax(travel, p.travel);
  minMax(planeOffsetRms, p.planeOffsetRms);
}

void ProfileFigures::fillReport(Report& r) const {
  auto figure = [&](const std::string& key, const MinMax& m) {
    if (!m.count) return;
    r.numbers[key + "_min"] = m.min;
    r.numbers[key + "_max"] = m.max;
    r.numbers[key + "_mean"] = m.sum / static_cast<double>(m.count);
  };
  figure("profiles_per_scan", profiles);
  figure("beams_per_scan", beams);
  figure("beam_residual_rms_steps", beamResidualRms);
  figure("outlier_points_per_scan", outliers);
  if (!estimated) return;
  r.numbers["organised_by_estimated_model"] = static_cast<double>(estimated);
  r.numbers["estimated_with_calibration"] = static_cast<double>(calibrated);
  r.numbers["interlaced_scans"] = static_cast<double>(interlaced);
  figure("scanner_height_m", height);
  figure("scanner_offset_m", offset);
  figure("travel_during_scan_m", travel);
  figure("plane_offset_rms_m", planeOffsetRms);
}

// ---------------------------------------------------------------------------------------------
// uos_source

ParamSchema UosSourcePlugin::schema() {
  ParamSchema s;
  uosBinding().declare(s);
  return s;
}

void UosSourcePlugin::configure(const Params& p) {
  UosSettings s = readUosSettings(p, context().configFile);
  builder_.setup(s.frames);
  seq_ = std::make_unique<UosSequence>(std::move(s.sequence));
}

bool UosSourcePlugin::next(Frame& frame) {
  UosScan scan;
  if (!seq_->next(scan)) return false;
  headers_ += scan.data.headerDims.has_value();
  medianRangeSum_ += scan.medianRange;
  builder_.build(frame, scan.files.data, scan.data, scan.kinds, scan.counts, scan.organised,
                 scan.pose);
  return true;
}

std::optional<std::size_t> UosSourcePlugin::sizeHint() const { return seq_->size(); }

std::optional<double> UosSourcePlugin::progress() const {
  return seq_->size() ? static_cast<double>(seq_->position()) / static_cast<double>(seq_->size())
                      : 1.0;
}

void UosSourcePlugin::save() { builder_.savePreviews(context().outputDir); }

Report UosSourcePlugin::report() const {
  Report r;
  builder_.fillReport(r);
  r.numbers["scans_in_range"] = static_cast<double>(seq_->size());
  r.numbers["files_with_header_line"] = static_cast<double>(headers_);
  if (builder_.frames())
    r.numbers["mean_median_range_m"] = medianRangeSum_ / static_cast<double>(builder_.frames());
  r.texts["folder"] = seq_->options().folder;
  r.texts["unit"] = unitName(seq_->options().read.unit);
  if (const auto& c = seq_->calibration()) {
    r.numbers["calibration_height_m"] = c->height;
    r.numbers["calibration_offset_m"] = c->offset;
    r.numbers["calibration_beam_step_deg"] = c->beamStepDeg;
    r.numbers["calibration_scans_used"] = static_cast<double>(c->scans);
  }
  r.numbers["calibration_scans_sampled"] = static_cast<double>(seq_->calibrationSamples());
  return r;
}

// ---------------------------------------------------------------------------------------------
// pointcloud_source

ParamSchema PointCloudSourcePlugin::schema() {
  ParamSchema s;
  cloudBinding().declare(s);
  return s;
}

void PointCloudSourcePlugin::configure(const Params& p) {
  const std::string& cfg = context().configFile;
  CloudSettings s = readCloudSettings(p, cfg);
  builder_.setup(s.frames);
  try {
    seq_ = std::make_unique<CloudSequence>(std::move(s.sequence));
  } catch (const DataError& e) {
    throw ConfigError(cfg, p.instance(), "file", e.what());
  }
  // One frame per file, unless a text file holds several OctoMap NODE scans.
  sizeHint_ = seq_->files().size();
  for (const auto& f : seq_->files()) {
    const auto fmt = seq_->options().format ? *seq_->options().format : detectCloudFormat(f);
    if (fmt == CloudFormat::Xyz) sizeHint_.reset();
  }
}

bool PointCloudSourcePlugin::next(Frame& frame) {
  CloudScan scan;
  if (!seq_->next(scan)) return false;
  nodes_ += scan.nodePose.has_value();
  builder_.build(frame, scan.record, scan.data, scan.kinds, scan.counts, scan.organised,
                 scan.nodePose);
  return true;
}

std::optional<std::size_t> PointCloudSourcePlugin::sizeHint() const { return sizeHint_; }

std::optional<double> PointCloudSourcePlugin::progress() const { return seq_->progress(); }

void PointCloudSourcePlugin::save() { builder_.savePreviews(context().outputDir); }

Report PointCloudSourcePlugin::report() const {
  Report r;
  builder_.fillReport(r);
  r.numbers["files"] = static_cast<double>(seq_->files().size());
  r.numbers["node_scans"] = static_cast<double>(nodes_);
  r.texts["input"] = seq_->options().input;
  r.texts["unit"] = unitName(seq_->options().unit);
  r.texts["axes"] = axesName(seq_->options().axes);
  return r;
}

}  // namespace strata::scan_import

STRATA_EXPORT_PLUGINS(
    strata::pluginEntry<strata::scan_import::UosSourcePlugin>(
        "uos_source", "1.0.0",
        "Reads 3DTK uos scan folders (scanNNN.3d/.pose, e.g. the Hannover campus scans) as "
        "organised 3D range scans with odometry"),
    strata::pluginEntry<strata::scan_import::PointCloudSourcePlugin>(
        "pointcloud_source", "1.0.0",
        "Reads xyz text (and OctoMap scan graphs), PCD and PLY point clouds as 3D scans"))
