/// @file map_params.h
/// The parameters of `voxel_map`: sensors, the labelling and ray options, the Bayesian update
/// (MapperOptions) and the outputs. Each key is bound to the member it fills; the defaults are
/// the structs' initializers.
#pragma once

#include "voxel_mapper.h"

#include <strata/param_binding.h>

#include <string>
#include <vector>

namespace strata::voxel_map {

/// Everything the mapper plugin reads.
struct MapSettings {
  std::vector<std::string> stereoLabels{"OMNI_POINTS"};
  std::vector<std::string> lrfLabels{"LRF"};
  MapperOptions mapper;
  double floorZ = 0;                  ///< m, world z of the floor
  std::string product = "obstacles";  ///< published as <instance>.<product>
  long long publishEvery = 0;         ///< frames; 0: at finalize only
  std::string basename = "obstacle_map";
  bool writeOt = true;
  double colorTop = 2.6;  ///< m, top of the .3Dscene colour scale
};

const strata::ParamBinding<MapSettings>& mapBinding();

}  // namespace strata::voxel_map
