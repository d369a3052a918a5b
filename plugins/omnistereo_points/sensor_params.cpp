#include "sensor_params.h"

namespace strata::omnistereo_points {

namespace {

using strata::ParamBinding;

// Sec. II-A: 720 x 100 panoramas, 80 in disparity range; OpenCV's matchers.
ParamBinding<MatcherParams> openCvMatcherKeys() {
  using M = MatcherParams;
  return ParamBinding<M>()
      .choice("matcher", &M::kind, {{"sgbm", MatcherKind::Sgbm}, {"bm", MatcherKind::Bm}})
      .describe("OpenCV matcher: semi-global (StereoSGBM) or block matching (StereoBM)")
      .choice("sgbm_mode", &M::mode,
              {{"sgbm", SgbmMode::Sgbm},
               {"hh", SgbmMode::Hh},
               {"sgbm_3way", SgbmMode::Sgbm3Way},
               {"hh4", SgbmMode::Hh4}})
      .describe(
          "StereoSGBM mode: 5 paths (sgbm), 8 paths (hh), 3-way (faster, more accurate on the "
          "office), hh4")
      .integer("min_disparity", &M::minDisparity)
      .range(0, 1000)
      .describe("Smallest disparity searched (rows)")
      .integer("num_disparities", &M::numDisparities)
      .range(16, 1024)
      .describe("Disparity range searched (rows, multiple of 16); Sec. II-A: 80")
      .integer("block_size", &M::blockSize)
      .range(1, 255)
      .describe("Matched block size (pixels, odd; StereoBM: >= 5)")
      .integer("p1", &M::p1)
      .range(0, 100000)
      .describe("SGBM penalty of a 1-row disparity change between neighbours; 0: 8 * block_size^2")
      .integer("p2", &M::p2)
      .range(0, 1000000)
      .describe("SGBM penalty of larger disparity changes (> p1); 0: 32 * block_size^2")
      .integer("disp12_max_diff", &M::disp12MaxDiff)
      .range(-1, 1000)
      .describe(
          "OpenCV's internal left-right check: largest difference (rows); StereoSGBM treats "
          "values < 1 as 1 (always on), StereoBM: -1 off")
      .integer("prefilter_cap", &M::preFilterCap)
      .range(1, 255)
      .describe("Clip of the prefiltered image (OpenCV preFilterCap; StereoBM: 1..63)")
      .integer("uniqueness_ratio", &M::uniquenessRatio)
      .range(0, 100)
      .describe("Percent by which the best matching cost must beat the second best")
      .integer("speckle_window_size", &M::speckleWindowSize)
      .range(0, 100000)
      .describe("Largest connected disparity blob (pixels) removed as a speckle; 0: off")
      .integer("speckle_range", &M::speckleRange)
      .range(0, 1000)
      .describe("Largest disparity variation (rows) inside one connected blob")
      .integer("bm_texture_threshold", &M::bmTextureThreshold)
      .range(0, 100000)
      .describe("StereoBM only: minimum texture of a block (sum of |prefiltered|)")
      .integer("bm_prefilter_size", &M::bmPreFilterSize)
      .range(5, 255)
      .describe("StereoBM only: prefilter window (odd)")
      .choice("bm_prefilter_type", &M::bmPreFilterXSobel,
              {{"xsobel", true}, {"normalized_response", false}})
      .describe("StereoBM only: prefilter");
}

// Strata's checks and refinement around OpenCV's disparity.
ParamBinding<MatcherParams> disparityCheckKeys() {
  using M = MatcherParams;
  return ParamBinding<M>()
      .real("lr_check_tolerance", &M::lrCheckTolerance)
      .unitIs("rows")
      .range(-1, 1000)
      .describe(
          "Explicit left-right consistency: also match lower -> upper and keep a pixel when "
          "both disparities agree within this; -1: off")
      .real("min_valid_disparity", &M::minValidDisparity)
      .unitIs("rows")
      .range(0.0625, 1000)
      .describe("Smaller disparities are reported as no match (range beyond f b / this)")
      .integer("refine_window", &M::refineWindow)
      .range(0, 31)
      .unitIs("px")
      .describe(
          "Subpixel refinement (zero-mean SSD, Gauss-Newton along the column) window, odd; 0: "
          "off, OpenCV's interpolated disparity is kept")
      .integer("refine_iterations", &M::refineIterations)
      .range(1, 50)
      .describe("Subpixel refinement: iterations")
      .real("refine_max_shift", &M::refineMaxShift)
      .unitIs("rows")
      .range(0.01, 10)
      .describe("Subpixel refinement: larger moves from OpenCV's disparity are discarded")
      .integer("seam_padding", &M::seamPadding)
      .range(0, 1000)
      .describe("Panorama columns wrapped around the azimuth seam before matching");
}

}  // namespace

const strata::ParamBinding<SensorSettings>& sensorBinding() {
  using S = SensorSettings;
  using T = TriangulationParams;
  static const auto b =
      ParamBinding<S>()
          .string("input_label", &S::inputLabel)
          .describe(
              "Sensor label of the omnistereo pair (CObservationStereoImages, upper = left "
              "image, lower = right image, rig as in camera_models.h); empty: the first such "
              "observation")
          .choice("missing_input", &S::missingInput,
                  {{"skip", MissingInput::Skip}, {"error", MissingInput::Error}})
          .describe("A frame without the stereo pair: skip it, or stop with a data error")
          .string("output_label", &S::outputLabel)
          .describe("Sensor label of the CObservation3DRangeScan added to the frame")
          .real("range_units", &S::rangeUnits)
          .unitIs("m")
          .range(1e-5, 1.0)
          .describe("Metres per unit of the uint16 range image and of the sigma_range layer")
          .group(&S::triangulation,
                 ParamBinding<T>()
                     .real("min_range", &T::minRange)
                     .unitIs("m")
                     .range(0, 1000)
                     .describe("Points nearer than this to the upper camera centre are dropped")
                     .real("max_range", &T::maxRange)
                     .unitIs("m")
                     .range(0, 10000)
                     .describe("Points farther than this are dropped; 0: keep all the range "
                               "image can hold (65535 range units)"))
          .group(&S::matcher, openCvMatcherKeys())
          .group(&S::matcher, disparityCheckKeys())
          .integer("opencv_threads", &S::opencvThreads)
          .range(-1, 256)
          .describe(
              "cv::setNumThreads() at configure (0: no threading); -1: leave OpenCV's setting")
          // Uncertainty (first-order propagation, see triangulation.h U1-U3).
          .group(&S::triangulation,
                 ParamBinding<T>()
                     .real("sigma_disparity", &T::sigmaDisparity)
                     .unitIs("rows")
                     .range(0.001, 100)
                     .describe("1-sigma disparity error; sigma_range = range / d * "
                               "sigma_disparity (U2)")
                     .real("sigma_pixel", &T::sigmaPixel)
                     .unitIs("px")
                     .range(0.001, 100)
                     .describe("1-sigma pixel localisation for the direction uncertainty (U3)"))
          .labels("debug_frames", &S::debugFrames)
          .describe(
              "Frame indices whose disparity picture (Fig. 2 of the paper) is written in save(); "
              "'all'; empty: none");
  return b;
}

}  // namespace strata::omnistereo_points
