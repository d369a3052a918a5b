#include "localizer_params.h"

#include <mrpt/core/bits_math.h>

namespace strata::model_localizer {

LocalizerOptions pluginCoreDefaults() {
  LocalizerOptions o;
  o.geometry.differenceCap = 0.6;
  o.yawSearch = mrpt::DEG2RAD(12.0);
  return o;
}

namespace {

using strata::ParamBinding;

// Sec. VII: the distance distributions of the model and the local map.
ParamBinding<GeometryOptions> geometryKeys() {
  using G = GeometryOptions;
  return ParamBinding<G>()
      .integer("angular_bins", &G::bins)
      .range(8, 7200)
      .describe("angular bins of the distance distributions over 360 deg (orientation step)")
      .real("max_distance", &G::maxDistance)
      .unitIs("m")
      .range(0.1, 50)
      .describe("segments and local points within this distance of the robot (Sec. VII: 3 m)")
      .realAt("layer1_min", &G::layerBounds, 0)
      .unitIs("m")
      .describe("bottom of layer 1; below is layer 0, the LRF's (Sec. IV-A: 60 cm)")
      .realAt("layer2_min", &G::layerBounds, 1)
      .unitIs("m")
      .describe("bottom of layer 2 (Sec. IV-A: 85 cm)")
      .realAt("layer3_min", &G::layerBounds, 2)
      .unitIs("m")
      .describe("bottom of layer 3 (Sec. IV-A: 120 cm)")
      .realAt("layer3_max", &G::layerBounds, 3)
      .unitIs("m")
      .describe("top of layer 3 (Sec. IV-A: 160 cm)")
      .real("min_point_range", &G::minPointRange)
      .unitIs("m")
      .min(0)
      .describe("local points nearer to the robot centre are ignored (the robot itself)")
      .real("bin_quantile", &G::binQuantile)
      .range(0, 1)
      .describe(
          "a local bin's distance is this quantile of its points' distances (0 = nearest point)")
      .real("bin_difference_cap", &G::differenceCap)
      .unitIs("m")
      .min(0)
      .describe(
          "each bin adds at most this much to the geometry SAD (objects the model lacks cost a "
          "bounded amount); 0: the paper's plain SAD")
      .integer("min_points_per_bin", &G::minPointsPerBin)
      .min(1)
      .describe("a local bin with fewer points counts as unobserved (left out of the SAD)");
}

// The texture SAD of the panorama against the model's textures.
ParamBinding<TextureOptions> textureKeys() {
  using X = TextureOptions;
  return ParamBinding<X>()
      .real("texture_max_distance", &X::maxDistance)
      .unitIs("m")
      .min(0.1)
      .describe("segments farther from the candidate are not projected into the panorama")
      .integer("texture_pixel_stride", &X::pixelStride)
      .range(1, 16)
      .describe("texture SAD on every n-th column and row of the panorama")
      .choice("texture_working_size", &X::workingSize,
              {{"16", 16}, {"32", 32}, {"64", 64}, {"128", 128}, {"256", 256}})
      .describe("textures are box-filtered to this side (texels) before matching")
      .real("texture_min_mapped_fraction", &X::minMappedFraction)
      .range(0, 1)
      .describe("candidates mapping less of the panorama get no texture score");
}

// The orientation hypotheses and their yaw search.
ParamBinding<LocalizerSettings> orientationKeys() {
  using S = LocalizerSettings;
  using L = LocalizerOptions;
  return ParamBinding<S>()
      .group(&S::core, ParamBinding<L>()
                           .integer("orientation_hypotheses", &L::hypotheses)
                           .range(1, 36)
                           .describe("orientations per candidate tried by the texture matching: "
                                     "the best SAD shifts, hypothesis_separation apart (1: the "
                                     "geometry's best only)"))
      .real("hypothesis_separation", &S::hypothesisSeparationDeg)
      .unitIs("deg")
      .range(1, 180)
      .describe("minimum angle between two orientation hypotheses of a candidate")
      .group(&S::core, ParamBinding<L>()
                           .angle("texture_yaw_search", &L::yawSearch)
                           .unitIs("deg")
                           .range(0, 180)
                           .describe("each orientation hypothesis is searched +- this much by the "
                                     "texture SAD before the comparison (0: the geometry's "
                                     "orientations only, the paper)")
                           .angle("texture_yaw_search_step", &L::yawSearchStep)
                           .unitIs("deg")
                           .range(0.1, 90)
                           .describe("step of that search")
                           .integer("texture_yaw_search_stride", &L::yawSearchStride)
                           .range(1, 16)
                           .describe("that search compares every n-th pixel column and row"))
      .integer("yaw_refine_bins", &S::yawRefineBins)
      .range(0, 90)
      .describe(
          "the chosen candidate's orientation is refined by texture SAD over +- this many "
          "angular bins, in half-bin steps (0: the geometry's orientation)");
}

// The observations the local map and the panorama come from.
ParamBinding<LocalizerSettings> observationKeys() {
  using S = LocalizerSettings;
  return ParamBinding<S>()
      .string("scan_label", &S::scanLabel)
      .describe("label of the LRF CObservation2DRangeScan (empty: the first)")
      .string("points_label", &S::pointsLabel)
      .describe("label of the omnistereo CObservation3DRangeScan (omnistereo_points' output)")
      .string("image_label", &S::imageLabel)
      .describe(
          "label of the CObservationStereoImages whose leftImage is the upper panorama (empty: "
          "first)")
      .integer("point_stride", &S::pointStride)
      .range(1, 64)
      .describe("use every n-th omnistereo point")
      .boolean("use_lrf", &S::useLrf)
      .describe("LRF points in layer 0 of the local map")
      .boolean("use_stereo", &S::useStereo)
      .describe("omnistereo points in layers 1-3 of the local map")
      .boolean("use_texture", &S::useTexture)
      .describe("texture matching after the geometry (false: the best geometry wins)");
}

}  // namespace

const strata::ParamBinding<LocalizerSettings>& localizerBinding() {
  using S = LocalizerSettings;
  using L = LocalizerOptions;
  static const auto b =
      ParamBinding<S>()
          .path("model_dir", &S::modelDir)
          .required()
          .describe(
              "output folder of the textured_model instance: segments.csv, textures/, "
              "candidates.tum")
          .string("candidates", &S::candidates)
          .describe(
              "candidate points used: 'all' of candidates.tum, or a count N (every n-th, "
              "e.g. 50 of 100; Table I)")
          .integer("kept", &S::kept)
          .min(1)
          .describe(
              "candidates kept after the geometry matching for the texture matching (Table I: "
              "5-20)")
          .group(&S::core, ParamBinding<L>()
                               .real("kept_separation", &L::keptSeparation)
                               .unitIs("m")
                               .range(0, 20)
                               .describe("kept candidates are at least this far apart (0: the "
                                         "plain best k, as the paper)"))
          .integer("local_frames", &S::localFrames)
          .min(1)
          .describe("consecutive frames forming the local 3D map (Sec. VII: 10)")
          .group(&S::core, ParamBinding<L>()
                               .group(&L::geometry, geometryKeys())
                               .group(&L::texture, textureKeys()))
          .append(orientationKeys())
          .real("correct_distance", &S::correctDistance)
          .unitIs("m")
          .min(0)
          .describe(
              "a test position is correct when the chosen candidate is this near (Sec. VII: "
              "1.5 m)")
          .string("table_rows", &S::tableRows)
          .describe("Table I rows as candidates/kept, evaluated from one run")
          .append(observationKeys());
  return b;
}

}  // namespace strata::model_localizer
