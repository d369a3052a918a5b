/// @file simulated_lrf_grid.h
/// The office's LRF grid as the pipeline makes it: sim_world's SICK-like LRF (180 deg, 35 cm,
/// 1 cm noise) at every route position, integrated by occupancy_grid_2d's GridBuilder (MRPT's
/// occupancy update with that plugin's defaults).
#pragma once

#include "office_scene.h"

#include "occupancy_grid_2d/grid_builder.h"
#include "sim_world/lrf.h"
#include "sim_world/route.h"
#include "sim_world/scene.h"

#include <mrpt/system/datetime.h>

namespace strata::layered_contours::testing {

inline mrpt::maps::COccupancyGridMap2D simulatedLrfGrid(const OfficeScene& s) {
  sim_world::Scene scene(s.world);
  occupancy_grid_2d::GridOptions go;
  go.xMin = s.x0;
  go.xMax = s.x1;
  go.yMin = s.y0;
  go.yMax = s.y1;
  go.autoGrow = false;
  go.keepScans = false;
  go.insertion.maxDistanceInsertion = 15;
  occupancy_grid_2d::GridBuilder b(go);
  sim_world::LrfConfig lc;
  for (std::size_t i = 0; i < s.route.size(); ++i) {
    const auto& p = s.route[i];
    const auto pose = sim_world::robotPoseOnGround(s.world, p.x, p.y, p.yaw);
    const auto scan = sim_world::simulateLrf(scene, pose, lc, 1000 + i, mrpt::Clock::now());
    b.insert(i, *scan.obs, pose);
  }
  return *b.result();
}

}  // namespace strata::layered_contours::testing
