/// @file contour_params.h
/// The parameters of `layered_contours`, one group per component of the core (layer maps,
/// initial segments, active contours), each key bound to the option it fills; the defaults are
/// the core's option structs' initializers.
#pragma once

#include "contours.h"

#include <strata/param_binding.h>

#include <string>

namespace strata::layered_contours {

/// Unit of eq. 8's D_1 and between_range.
enum class BetweenUnit { Pixel, Centimetre };

/// Everything the mapper reads.
struct MapperSettings {
  std::string voxels = "voxels.obstacles";  ///< product of obstacle voxel centres
  std::string grid = "grid.grid";           ///< product of the LRF grid
  std::string product = "segments";         ///< published as <instance>.<product>
  ContourOptions contours;
  BetweenUnit betweenUnit = BetweenUnit::Centimetre;  ///< sets contours.acm.betweenUnit
  std::string basename = "contours";                  ///< output stem
  int pngCellPixels = 2;                              ///< pixels per cell in the pictures
};

const strata::ParamBinding<MapperSettings>& mapperBinding();

/// The settings of validated parameters, checked across keys; throws ConfigError naming
/// `configFile`, the section and the key.
MapperSettings readMapperSettings(const strata::Params& params, const std::string& configFile);

}  // namespace strata::layered_contours
