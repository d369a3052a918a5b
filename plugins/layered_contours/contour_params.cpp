#include "contour_params.h"

#include <strata/errors.h>

namespace strata::layered_contours {

namespace {

using strata::ParamBinding;

// Sec. IV-A: the layer maps from the voxels and the LRF grid.
ParamBinding<LayerOptions> layerMapKeys() {
  using L = LayerOptions;
  return ParamBinding<L>()
      .real("cell", &L::cell)
      .unitIs("m")
      .range(0.005, 1)
      .describe("Layer map cell; every pixel distance below is in these cells (Sec. IV-C: 5 cm)")
      .realAt("layer1_bottom", &L::bounds, 0)
      .unitIs("m")
      .describe("Layer 1 from here (Sec. IV-A: 60 cm); layer 0 (LRF) is below")
      .realAt("layer2_bottom", &L::bounds, 1)
      .unitIs("m")
      .describe("Layer 1 / layer 2 bound (Sec. IV-A: 85 cm)")
      .realAt("layer3_bottom", &L::bounds, 2)
      .unitIs("m")
      .describe("Layer 2 / layer 3 bound (Sec. IV-A: 120 cm)")
      .realAt("layer3_top", &L::bounds, 3)
      .unitIs("m")
      .describe("Top of layer 3 (Sec. IV-A: 160 cm)")
      .integer("min_voxels", &L::minVoxels)
      .range(1, 1000)
      .describe("A layer cell holding at least this many obstacle voxels is an obstacle cell")
      .integer("min_cluster_cells", &L::minClusterCells)
      .range(0, 100000)
      .describe(
          "Obstacle clusters lying in free space with fewer cells are removed (Sec. IV-A; size "
          "not given in the paper)")
      .integer("min_hole_cells", &L::minHoleCells)
      .range(0, 100000)
      .describe(
          "Layers 1-3: holes of fewer cells enclosed by obstacle cells are filled (pores of "
          "stereo voxels; 100 cells = 0.25 m2, under a 30 cm robot's footprint; not in the paper)")
      .real("grid_occupied", &L::gridOccupied)
      .range(0.5, 1)
      .describe("LRF grid: p(occupied) at or above this is a layer-0 obstacle cell")
      .real("grid_free", &L::gridFree)
      .range(0, 0.5)
      .describe("LRF grid: p(occupied) at or below this is free");
}

// Eq. 7 and eq. 9: the external image and the free space of each layer.
ParamBinding<LayerOptions> layerImageKeys() {
  using L = LayerOptions;
  return ParamBinding<L>()
      .real(
          "sigma_layer0", [](const L& o) { return o.sigma[0]; },
          [](L& o, double v) { o.sigma[0] = v; })
      .unitIs("px")
      .range(0.1, 100)
      .describe("Eq. 7 Gaussian sigma in layer 0 (paper: 4.0 pixels)")
      .real(
          "sigma", [](const L& o) { return o.sigma[1]; },
          [](L& o, double v) { o.sigma[1] = o.sigma[2] = o.sigma[3] = v; })
      .unitIs("px")
      .range(0.1, 100)
      .describe("Eq. 7 Gaussian sigma in layers 1-3 (paper: 6.0 pixels)")
      .choice("gaussian_scale", &L::gaussianScale,
              {{"unit_sum", GaussianScale::UnitSum}, {"unit_peak", GaussianScale::UnitPeak}})
      .describe("Eq. 7 Gaussian: normalised (unit_sum) or peak 1 (not given in the paper)")
      .choice("external_image", &L::externalImage,
              {{"cells", ExternalImage::Cells},
               {"faces", ExternalImage::Faces},
               {"visible", ExternalImage::Visible}})
      .describe(
          "Eq. 7 I_obs: every obstacle cell (paper), those adjacent to the layer's free space "
          "(faces), or those a horizontal ray from an acquisition position meets first "
          "(visible)")
      .real("visible_range", &L::visibleRange)
      .unitIs("m")
      .range(0.1, 50)
      .describe("external_image = visible: reach of the rays (the data used is within 3 m)")
      .choice("free_space", &L::freeSpace,
              {{"per_layer", FreeSpace::PerLayer},
               {"combined", FreeSpace::Combined},
               {"layer_only", FreeSpace::LayerOnly}})
      .describe(
          "Eq. 9 free space of layers 1-3: cells without this layer's obstacles connected to the "
          "LRF's free space (layer_only), LRF-free minus this layer's (per_layer) or any layer's "
          "obstacles (combined)");
}

// Sec. IV-B: the initial segments along the route.
ParamBinding<InitialOptions> initialSegmentKeys() {
  using I = InitialOptions;
  return ParamBinding<I>()
      .real("interval", &I::interval)
      .unitIs("m")
      .range(0.05, 100)
      .describe("Initial segments: search every this much travel (Sec. IV-B: 3 m)")
      .real("segment_length", &I::segmentLength)
      .unitIs("m")
      .range(0.05, 10)
      .describe("Initial segments: about this long (Sec. IV-B: 75 cm)")
      .real("search_range", &I::searchRange)
      .unitIs("m")
      .range(0.1, 50)
      .describe("Initial segments: lateral search reach (Sec. IV-B: range data within 3 m)")
      .real("search_step", &I::step)
      .unitIs("m")
      .range(0.005, 1)
      .describe("Initial segments: travel between two lateral boundary searches")
      .boolean("search_tail", &I::searchTail)
      .describe(
          "Initial segments: also search the stretch after the last full interval at the run's "
          "end")
      .real("gap_free_fraction", &I::gapFreeFraction)
      .range(0, 1)
      .describe(
          "Initial segments: an edge with more than this fraction of its length deep in free "
          "space (a doorway, the gap between two obstacles) ends its contour; 1: never")
      .real("gap_clearance", &I::gapClearance)
      .unitIs("m")
      .range(0, 10)
      .describe(
          "Initial segments: 'deep in free space' = farther than this from any non-free cell");
}

// Eq. 3's weights of one minimisation (`n` = 1 or 2).
ParamBinding<Weights> weightKeys(const std::string& n, const std::string& which) {
  const std::string eq = "Eq. 3 " + which + " minimisation: ";
  const Weights paper = n == "1" ? AcmOptions{}.first : AcmOptions{}.second;
  const auto paperText = [](double v) { return detail::formatParamReal(v); };
  return ParamBinding<Weights>()
      .real("alpha" + n, &Weights::alpha)
      .min(0)
      .describe(eq + "alpha (paper " + paperText(paper.alpha) + ")")
      .real("beta" + n, &Weights::beta)
      .min(0)
      .describe(eq + "beta (paper " + paperText(paper.beta) + ")")
      .real("gamma" + n, &Weights::gamma)
      .min(0)
      .describe(eq + "gamma (paper " + paperText(paper.gamma) + ")")
      .real("epsilon" + n, &Weights::epsilon)
      .min(0)
      .describe(eq + "epsilon (paper " + paperText(paper.epsilon) + ")");
}

// Sec. IV-C: the active contour model (eqs. 3-8).
ParamBinding<AcmOptions> activeContourKeys() {
  using A = AcmOptions;
  return ParamBinding<A>()
      .real("k", &A::k)
      .unitIs("px")
      .min(0)
      .describe(
          "Eq. 6 constant k (not given in the paper: the 75 cm segment length in 5 cm pixels)")
      .group(&A::first, weightKeys("1", "first"))
      .group(&A::second, weightKeys("2", "second"))
      .real("between_range", &A::betweenRange)
      .unitIs("px")
      .min(0)
      .describe("Eq. 8: E_between is 0 for D_1 at or beyond this (paper 10)")
      .real("between_scale", &A::betweenScale)
      .min(0)
      .describe("Eq. 8: E_between = -scale / (D_1 + 1) (paper 100)");
}

}  // namespace

const strata::ParamBinding<MapperSettings>& mapperBinding() {
  using M = MapperSettings;
  static const auto b =
      ParamBinding<M>()
          .string("voxels", &M::voxels)
          .describe(
              "Product of obstacle voxel centres (CSimplePointsMap, world frame, z above floor)")
          .string("grid", &M::grid)
          .describe("Product of the LRF's 2D free-space map (COccupancyGridMap2D)")
          .string("product", &M::product)
          .describe(
              "Published as <instance>.<product>: vector<TPolygon3D>, one vertical quad a segment")
          .group(&M::contours, ParamBinding<ContourOptions>()
                                   .group(&ContourOptions::layers, layerMapKeys())
                                   .group(&ContourOptions::initial, initialSegmentKeys())
                                   .group(&ContourOptions::layers, layerImageKeys())
                                   .group(&ContourOptions::acm, activeContourKeys()))
          .choice("between_unit", &M::betweenUnit,
                  {{"pixel", BetweenUnit::Pixel}, {"cm", BetweenUnit::Centimetre}})
          .describe("Eq. 8: unit of D_1 and between_range (not given in the paper)")
          .group(&M::contours, ParamBinding<ContourOptions>().group(
                                   &ContourOptions::acm,
                                   ParamBinding<AcmOptions>()
                                       .integer("max_rounds", &AcmOptions::maxRounds)
                                       .range(1, 10000000)
                                       .describe("Safety stop of each minimisation when points "
                                                 "keep moving (not in the paper)")))
          .outputName("basename", &M::basename)
          .describe("Output stem: <basename>.csv, <basename>_layer<i>.png")
          .integer("png_cell_pixels", &M::pngCellPixels)
          .range(1, 16)
          .describe("Pixels per cell in the pictures");
  return b;
}

MapperSettings readMapperSettings(const strata::Params& p, const std::string& file) {
  MapperSettings m = mapperBinding().read(p);
  const std::string& section = p.instance();
  if (m.voxels.empty())
    throw ConfigError(file, section, "voxels",
                      "must name the voxel product, e.g. voxels.obstacles");
  if (m.grid.empty())
    throw ConfigError(file, section, "grid", "must name the grid product, e.g. grid.grid");
  if (m.product.empty()) throw ConfigError(file, section, "product", "must name the product");
  if (m.basename.empty() || m.basename.find('/') != std::string::npos)
    throw ConfigError(file, section, "basename", "must be a plain file name stem, e.g. contours");

  LayerOptions& lo = m.contours.layers;
  const char* keys[4] = {"layer1_bottom", "layer2_bottom", "layer3_bottom", "layer3_top"};
  if (!(lo.bounds[0] > 0))
    throw ConfigError(file, section, keys[0], "must be above the floor (> 0)");
  for (int i = 1; i < 4; ++i)
    if (!(lo.bounds[i] > lo.bounds[i - 1]))
      throw ConfigError(
          file, section, keys[i],
          std::string("must be above ") + keys[i - 1] + " (" + p.values().at(keys[i - 1]) + ")");
  if (!(lo.gridFree < lo.gridOccupied))
    throw ConfigError(file, section, "grid_free", "must be below grid_occupied");
  if (m.contours.initial.segmentLength > m.contours.initial.interval)
    throw ConfigError(file, section, "segment_length", "must not exceed interval");
  m.contours.acm.betweenUnit = m.betweenUnit == BetweenUnit::Centimetre ? 0.01 / lo.cell : 1.0;
  return m;
}

}  // namespace strata::layered_contours
