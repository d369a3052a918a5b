#include "plugin.h"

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
  // Input and output.
  s.string("input_label", "")
      .describe(
          "Sensor label of the omnistereo pair (CObservationStereoImages, upper = left image, "
          "lower = right image, rig as in camera_models.h); empty: the first such observation");
  s.choice("missing_input", "skip", {"skip", "error"})
      .describe("A frame without the stereo pair: skip it, or stop with a data error");
  s.string("output_label", "OMNI_POINTS")
      .describe("Sensor label of the CObservation3DRangeScan added to the frame");
  s.real("range_units", 0.001)
      .unitIs("m")
      .range(1e-5, 1.0)
      .describe("Metres per unit of the uint16 range image and of the sigma_range layer");
  s.real("min_range", 0.0)
      .unitIs("m")
      .range(0, 1000)
      .describe("Points nearer than this to the upper camera centre are dropped");
  s.real("max_range", 0.0)
      .unitIs("m")
      .range(0, 10000)
      .describe(
          "Points farther than this are dropped; 0: keep all the range image can hold "
          "(65535 range units)");
  // Matching (Sec. II-A: 720 x 100 panoramas, 80 in disparity range).
  s.choice("matcher", "sgbm", {"sgbm", "bm"})
      .describe("OpenCV matcher: semi-global (StereoSGBM) or block matching (StereoBM)");
  s.choice("sgbm_mode", "sgbm_3way", {"sgbm", "hh", "sgbm_3way", "hh4"})
      .describe(
          "StereoSGBM mode: 5 paths (sgbm), 8 paths (hh), 3-way (faster, more accurate on the "
          "office), hh4");
  s.integer("min_disparity", 0).range(0, 1000).describe("Smallest disparity searched (rows)");
  s.integer("num_disparities", 80)
      .range(16, 1024)
      .describe("Disparity range searched (rows, multiple of 16); Sec. II-A: 80");
  s.integer("block_size", 5)
      .range(1, 255)
      .describe("Matched block size (pixels, odd; StereoBM: >= 5)");
  s.integer("p1", 0).range(0, 100000).describe(
      "SGBM penalty of a 1-row disparity change between neighbours; 0: 8 * block_size^2");
  s.integer("p2", 0)
      .range(0, 1000000)
      .describe("SGBM penalty of larger disparity changes (> p1); 0: 32 * block_size^2");
  s.integer("disp12_max_diff", 1)
      .range(-1, 1000)
      .describe(
          "OpenCV's internal left-right check: largest difference (rows); StereoSGBM treats "
          "values < 1 as 1 (always on), StereoBM: -1 off");
  s.integer("prefilter_cap", 63)
      .range(1, 255)
      .describe("Clip of the prefiltered image (OpenCV preFilterCap; StereoBM: 1..63)");
  s.integer("uniqueness_ratio", 10)
      .range(0, 100)
      .describe("Percent by which the best matching cost must beat the second best");
  s.integer("speckle_window_size", 100)
      .range(0, 100000)
      .describe("Largest connected disparity blob (pixels) removed as a speckle; 0: off");
  s.integer("speckle_range", 2)
      .range(0, 1000)
      .describe("Largest disparity variation (rows) inside one connected blob");
  s.integer("bm_texture_threshold", 10)
      .range(0, 100000)
      .describe("StereoBM only: minimum texture of a block (sum of |prefiltered|)");
  s.integer("bm_prefilter_size", 9).range(5, 255).describe("StereoBM only: prefilter window (odd)");
  s.choice("bm_prefilter_type", "xsobel", {"xsobel", "normalized_response"})
      .describe("StereoBM only: prefilter");
  s.real("lr_check_tolerance", 1.0)
      .unitIs("rows")
      .range(-1, 1000)
      .describe(
          "Explicit left-right consistency: also match lower -> upper and keep a pixel when "
          "both disparities agree within this; -1: off");
  s.real("min_valid_disparity", 1.0)
      .unitIs("rows")
      .range(0.0625, 1000)
      .describe("Smaller disparities are reported as no match (range beyond f b / this)");
  s.integer("refine_window", 0)
      .range(0, 31)
      .unitIs("px")
      .describe(
          "Subpixel refinement (zero-mean SSD, Gauss-Newton along the column) window, odd; 0: "
          "off, OpenCV's interpolated disparity is kept");
  s.integer("refine_iterations", 4).range(1, 50).describe("Subpixel refinement: iterations");
  s.real("refine_max_shift", 1.0)
      .unitIs("rows")
      .range(0.01, 10)
      .describe("Subpixel refinement: larger moves from OpenCV's disparity are discarded");
  s.integer("seam_padding", 8)
      .range(0, 1000)
      .describe("Panorama columns wrapped around the azimuth seam before matching");
  s.integer("opencv_threads", -1)
      .range(-1, 256)
      .describe("cv::setNumThreads() at configure (0: no threading); -1: leave OpenCV's setting");
  // Uncertainty (first-order propagation, see triangulation.h U1-U3).
  s.real("sigma_disparity", 0.5)
      .unitIs("rows")
      .range(0.001, 100)
      .describe("1-sigma disparity error; sigma_range = range / d * sigma_disparity (U2)");
  s.real("sigma_pixel", 0.5)
      .unitIs("px")
      .range(0.001, 100)
      .describe("1-sigma pixel localisation for the direction uncertainty (U3)");
  // Pictures.
  s.labels("debug_frames", "")
      .describe(
          "Frame indices whose disparity picture (Fig. 2 of the paper) is written in save(); "
          "'all'; empty: none");
  return s;
}

void OmniStereoPointsSensor::configure(const Params& p) {
  const std::string& file = context().configFile;
  inputLabel_ = p.getString("input_label");
  missingIsError_ = p.getString("missing_input") == "error";
  outputLabel_ = p.getString("output_label");
  if (outputLabel_.empty())
    throw ConfigError(file, p.instance(), "output_label", "the output label must not be empty");
  if (!inputLabel_.empty() && inputLabel_ == outputLabel_)
    throw ConfigError(file, p.instance(), "output_label",
                      "output_label must differ from input_label");
  rangeUnits_ = static_cast<float>(p.getReal("range_units"));

  MatcherParams m;
  m.kind = p.getString("matcher") == "bm" ? MatcherKind::Bm : MatcherKind::Sgbm;
  const std::string& mode = p.getString("sgbm_mode");
  m.mode = mode == "hh"          ? SgbmMode::Hh
           : mode == "sgbm_3way" ? SgbmMode::Sgbm3Way
           : mode == "hh4"       ? SgbmMode::Hh4
                                 : SgbmMode::Sgbm;
  m.minDisparity = static_cast<int>(p.getInt("min_disparity"));
  m.numDisparities = static_cast<int>(p.getInt("num_disparities"));
  m.blockSize = static_cast<int>(p.getInt("block_size"));
  m.p1 = static_cast<int>(p.getInt("p1"));
  m.p2 = static_cast<int>(p.getInt("p2"));
  m.disp12MaxDiff = static_cast<int>(p.getInt("disp12_max_diff"));
  m.preFilterCap = static_cast<int>(p.getInt("prefilter_cap"));
  m.uniquenessRatio = static_cast<int>(p.getInt("uniqueness_ratio"));
  m.speckleWindowSize = static_cast<int>(p.getInt("speckle_window_size"));
  m.speckleRange = static_cast<int>(p.getInt("speckle_range"));
  m.bmTextureThreshold = static_cast<int>(p.getInt("bm_texture_threshold"));
  m.bmPreFilterSize = static_cast<int>(p.getInt("bm_prefilter_size"));
  m.bmPreFilterXSobel = p.getString("bm_prefilter_type") == "xsobel";
  m.lrCheckTolerance = p.getReal("lr_check_tolerance");
  m.minValidDisparity = p.getReal("min_valid_disparity");
  m.seamPadding = static_cast<int>(p.getInt("seam_padding"));
  m.refineWindow = static_cast<int>(p.getInt("refine_window"));
  m.refineIterations = static_cast<int>(p.getInt("refine_iterations"));
  m.refineMaxShift = p.getReal("refine_max_shift");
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
  const long long threads = p.getInt("opencv_threads");
  if (threads >= 0) cv::setNumThreads(static_cast<int>(threads));

  triangulation_.sigmaDisparity = p.getReal("sigma_disparity");
  triangulation_.sigmaPixel = p.getReal("sigma_pixel");
  triangulation_.minRange = p.getReal("min_range");
  const double maxRange = p.getReal("max_range");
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
  for (const std::string& t : p.getLabels("debug_frames")) {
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
