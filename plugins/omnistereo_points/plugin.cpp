#include "plugin.h"

#include "sensor_params.h"

#include "debug_images.h"
#include "image_input.h"
#include "range_scan_output.h"

#include <strata/camera_models.h>
#include <strata/errors.h>
#include <strata/outputs.h>
#include <strata/registry.h>

#include <mrpt/obs/CObservationStereoImages.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace strata::omnistereo_points {

ParamSchema OmniStereoPointsSensor::schema() {
  ParamSchema s;
  sensorBinding().declare(s);
  return s;
}

void OmniStereoPointsSensor::configure(const Params& p) {
  const std::string& file = context().configFile;
  const SensorSettings settings = sensorBinding().read(p);
  inputLabel_ = settings.inputLabel;
  missingIsError_ = settings.missingInput == MissingInput::Error;
  outputLabel_ = settings.outputLabel;
  if (outputLabel_.empty())
    throw ConfigError(file, p.instance(), "output_label", "the output label must not be empty");
  if (!inputLabel_.empty() && inputLabel_ == outputLabel_)
    throw ConfigError(file, p.instance(), "output_label",
                      "output_label must differ from input_label");
  rangeUnits_ = settings.rangeUnits;

  const MatcherParams& m = settings.matcher;
  const std::string why = checkParams(m);
  if (!why.empty()) {
    const char* key = why.rfind("num_disparities", 0) == 0 ? "num_disparities"
                      : why.rfind("min_disparity", 0) == 0 ? "min_disparity"
                      : why.rfind("block_size", 0) == 0    ? "block_size"
                      : why.rfind("p2", 0) == 0            ? "p2"
                      : why.rfind("bm_prefilter", 0) == 0  ? "bm_prefilter_size"
                      : why.rfind("prefilter_cap", 0) == 0 ? "prefilter_cap"
                                                           : "matcher";
    throw ConfigError(file, p.instance(), key, why);
  }
  matcher_ = std::make_unique<DisparityMatcher>(m);
  if (settings.opencvThreads >= 0) cv::setNumThreads(settings.opencvThreads);

  triangulation_ = settings.triangulation;
  const double maxRange = settings.triangulation.maxRange;
  const double encodable = maxEncodableRange(rangeUnits_);
  if (maxRange > encodable)
    throw ConfigError(file, p.instance(), "max_range",
                      "max_range exceeds the " + std::to_string(encodable) +
                          " m a uint16 range image holds with this range_units");
  triangulation_.maxRange = maxRange > 0 ? maxRange : encodable;
  if (triangulation_.minRange >= triangulation_.maxRange)
    throw ConfigError(file, p.instance(), "min_range", "min_range must be below max_range");

  debugAll_ = false;
  debugFrames_.clear();
  for (const std::string& t : settings.debugFrames) {
    if (t == "all") {
      debugAll_ = true;
      continue;
    }
    const auto v = parse::integer(t);
    if (!v || *v < 0)
      throw ConfigError(file, p.instance(), "debug_frames",
                        "'" + t + "' is not a frame index (0, 1, ...) or 'all'");
    debugFrames_.insert(static_cast<std::size_t>(*v));
  }
}

bool OmniStereoPointsSensor::debugWanted(std::size_t frameIndex) const {
  return debugAll_ || debugFrames_.count(frameIndex) > 0;
}

void OmniStereoPointsSensor::process(Frame& frame) {
  using Clock = std::chrono::steady_clock;
  const std::string source =
      frame.sourceRecord.empty() ? "frame " + std::to_string(frame.index) : frame.sourceRecord;
  const auto stereo = frame.find<mrpt::obs::CObservationStereoImages>(inputLabel_);
  if (!stereo) {
    if (missingIsError_)
      throw DataError(
          source, frame.index,
          "frame " + std::to_string(frame.index) + " has no " +
              (inputLabel_.empty() ? std::string("CObservationStereoImages")
                                   : "CObservationStereoImages labelled '" + inputLabel_ + "'"));
    ++skipped_;
    return;
  }
  const std::string what = "frame " + std::to_string(frame.index) + ", observation '" +
                           stereo->sensorLabel + "' (CObservationStereoImages): ";
  const auto rig = decodeRig(*stereo);
  if (!rig)
    throw DataError(source, frame.index,
                    what +
                        "leftCamera/rightCamera are not cylindrical panoramas with a positive "
                        "baseline as camera_models.h encodes them (cameraName '" +
                        stereo->leftCamera.cameraName + "' / '" + stereo->rightCamera.cameraName +
                        "', rightCameraPose z " + std::to_string(stereo->rightCameraPose.z()) +
                        ")");
  const auto lowerCam = decodePanorama(stereo->rightCamera);
  if (lowerCam->width != rig->camera.width || lowerCam->height != rig->camera.height ||
      std::abs(lowerCam->vfovDeg - rig->camera.vfovDeg) > 1e-6)
    throw DataError(source, frame.index, what + "the upper and lower panoramas differ in layout");
  if (!stereo->hasImageRight) throw DataError(source, frame.index, what + "no right (lower) image");

  const auto t0 = Clock::now();
  cv::Mat upper, lower;
  try {
    upper = toGray(stereo->imageLeft);
    lower = toGray(stereo->imageRight);
  } catch (const std::exception& e) {
    throw DataError(source, frame.index, what + "cannot read the images: " + e.what());
  }
  const auto sizeText = [](const cv::Mat& m) {
    return std::to_string(m.cols) + " x " + std::to_string(m.rows);
  };
  if (upper.cols != rig->camera.width || upper.rows != rig->camera.height ||
      lower.size() != upper.size())
    throw DataError(source, frame.index,
                    what + "images " + sizeText(upper) + " (upper) and " + sizeText(lower) +
                        " (lower) do not match the " + std::to_string(rig->camera.width) + " x " +
                        std::to_string(rig->camera.height) + " panoramas of the cameras");
  if (upper.rows <= matcher_->params().minDisparity)
    throw DataError(source, frame.index, what + "panoramas too low for min_disparity");

  MatchStats ms;
  cv::Mat disparity = matcher_->compute(upper, lower, &ms);
  const auto t1 = Clock::now();
  const TriangulatedImage tri = triangulate(*rig, disparity, triangulation_);
  RangeScanOptions ro;
  ro.label = outputLabel_;
  ro.timestamp = stereo->timestamp;
  ro.sensorPose = mrpt::poses::CPose3D(stereo->cameraPose);
  ro.camera = rig->camera;
  ro.rangeUnits = rangeUnits_;
  frame.observations.insert(toRangeScan(tri, ro));
  const auto t2 = Clock::now();

  const double msTotal = std::chrono::duration<double, std::milli>(t2 - t0).count();
  ++frames_;
  auto add = [&](const char* key, double v) { sums_[key] += v; };
  const double n = static_cast<double>(ms.pixels);
  add("matched_fraction", static_cast<double>(ms.matched) / n);
  add("points", static_cast<double>(tri.points()));
  add("rejected_by_matcher", static_cast<double>(ms.rejectedByMatcher));
  add("rejected_by_lr_check", static_cast<double>(ms.rejectedByLrCheck));
  add("rejected_outside_lower_image", static_cast<double>(ms.rejectedOutside));
  add("rejected_small_disparity", static_cast<double>(ms.rejectedTooSmall));
  add("refined", static_cast<double>(ms.refined));
  add("dropped_by_range", static_cast<double>(tri.droppedByRange));
  add("median_sigma_range_m", medianSigmaRange(tri));
  add("ms_matching", ms.msMatching);
  add("ms_triangulation_output", std::chrono::duration<double, std::milli>(t2 - t1).count());
  add("ms_total", msTotal);
  maxTotalMs_ = std::max(maxTotalMs_, msTotal);

  if (debugWanted(frame.index)) debug_.push_back(DebugFrame{frame.index, upper, disparity});
}

void OmniStereoPointsSensor::save() {
  for (const DebugFrame& d : debug_) {
    char name[64];
    std::snprintf(name, sizeof name, "frame_%06zu_disparity.png", d.index);
    const std::string path = joinPath(context().outputDir, name);
    const cv::Mat img = stackWithPanorama(d.upperGray, renderDisparity(d.disparity, 0.0));
    writeAtomically(path, [&](const std::string& tmp) {
      bool ok = false;
      try {
        ok = cv::imwrite(tmp, img);
      } catch (const cv::Exception& e) {
        throw OutputError(path, std::string("cannot write the PNG image: ") + e.what());
      }
      if (!ok) throw OutputError(path, "cannot write the PNG image");
    });
  }
}

Report OmniStereoPointsSensor::report() const {
  Report rep;
  rep.numbers["frames"] = static_cast<double>(frames_);
  rep.numbers["frames_without_stereo"] = static_cast<double>(skipped_);
  for (const auto& [key, sum] : sums_)
    rep.numbers["mean_" + key] = frames_ ? sum / static_cast<double>(frames_) : 0.0;
  rep.numbers["max_ms_total"] = maxTotalMs_;
  rep.numbers["debug_frames_written"] = static_cast<double>(debug_.size());
  rep.texts["matcher"] =
      matcher_ && matcher_->params().kind == MatcherKind::Bm ? "StereoBM" : "StereoSGBM";
  return rep;
}

}  // namespace strata::omnistereo_points

STRATA_EXPORT_PLUGINS(strata::pluginEntry<strata::omnistereo_points::OmniStereoPointsSensor>(
    "omnistereo_points", "1.0.0",
    "Points with range/direction uncertainty from an omnidirectional stereo pair (indoor paper, "
    "Sec. II-A)"))
