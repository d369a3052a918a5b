/// @file office_scene.h
/// Ground truth inputs for the layered contours from the simulated office (office.world, route
/// `acquisition`): obstacle voxels from the true 3D occupancy (5 cm, surface voxels within the
/// sensing range of the route), an LRF-like free-space grid ray cast over the true occupancy at
/// the LRF height, the route poses, and the true per-layer occupancy to score contours against.
/// Shared by the tests and the benchmark.
#pragma once

#include "layered_contours/contours.h"
#include "sim_world/occupancy.h"
#include "sim_world/route.h"
#include "sim_world/world.h"
#include "sim_world/world_parser.h"

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <opencv2/imgproc.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace strata::layered_contours::testing {

struct OfficeScene {
  sim_world::World world;
  std::vector<Pose2> route;
  std::vector<Point3> voxels;
  mrpt::maps::COccupancyGridMap2D lrf;
  double x0 = -0.5, y0 = -0.5, x1 = 14.5, y1 = 10.0, cell = 0.05;
};

/// `sensingRange`: voxels farther than this (horizontally) from every route position are left
/// out, as are voxels without a free 6-neighbour (not visible); `lrfRange`: ray length.
inline OfficeScene makeOfficeScene(const std::string& worldFile, double sensingRange = 4.0,
                                   double lrfHeight = 0.35, double lrfRange = 6.0) {
  using namespace sim_world;
  OfficeScene s;
  s.world = loadWorld(worldFile);
  const Route* r = s.world.route("acquisition");
  for (const auto& p : samplePositions(*r)) s.route.push_back(Pose2{p.x, p.y, p.yaw});

  // Obstacle voxels (layers 1-3 need 0.60-1.60 m; a margin of one voxel either side).
  Aabb region;
  region.min = Vec3(s.x0, s.y0, 0.55);
  region.max = Vec3(s.x1, s.y1, 1.65);
  const VoxelGrid g = trueOccupancy3D(s.world, region, s.cell);
  const double range2 = sensingRange * sensingRange;
  for (int iz = 0; iz < g.nz; ++iz)
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix) {
        if (g.at(ix, iy, iz) == kNone) continue;
        bool visible = false;
        const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (const auto& o : d) {
          const int jx = ix + o[0], jy = iy + o[1], jz = iz + o[2];
          if (jx < 0 || jy < 0 || jz < 0 || jx >= g.nx || jy >= g.ny || jz >= g.nz ||
              g.at(jx, jy, jz) == kNone)
            visible = true;
        }
        if (!visible) continue;
        const double x = g.origin.x + (ix + 0.5) * g.voxel, y = g.origin.y + (iy + 0.5) * g.voxel;
        bool near = false;
        for (const auto& p : s.route)
          if ((p.x - x) * (p.x - x) + (p.y - y) * (p.y - y) < range2) {
            near = true;
            break;
          }
        if (near) s.voxels.push_back(Point3{x, y, g.origin.z + (iz + 0.5) * g.voxel});
      }

  // An LRF-like grid: rays from every route position over the true occupancy at lrfHeight.
  const CellGrid2D t = trueOccupancy2D(s.world, s.x0, s.y0, s.x1, s.y1, s.cell, lrfHeight - 0.02,
                                       lrfHeight + 0.02, true);
  s.lrf.setSize(s.x0, s.x0 + t.nx * s.cell, s.y0, s.y0 + t.ny * s.cell, s.cell, 0.5f);
  std::vector<signed char> state(t.cls.size(), 0);  // 0 unknown, 1 free, 2 occupied
  for (const auto& p : s.route)
    for (int a = 0; a < 720; ++a) {
      const double ang = a * M_PI / 360, dx = std::cos(ang), dy = std::sin(ang);
      for (double d = 0; d <= lrfRange; d += s.cell / 4) {
        const int ix = static_cast<int>(std::floor((p.x + d * dx - s.x0) / s.cell));
        const int iy = static_cast<int>(std::floor((p.y + d * dy - s.y0) / s.cell));
        if (ix < 0 || iy < 0 || ix >= t.nx || iy >= t.ny) break;
        const std::size_t i = static_cast<std::size_t>(iy) * t.nx + ix;
        if (t.cls[i] != kNone) {
          state[i] = 2;
          break;
        }
        if (state[i] == 0) state[i] = 1;
      }
    }
  for (int iy = 0; iy < t.ny; ++iy)
    for (int ix = 0; ix < t.nx; ++ix) {
      const signed char st = state[static_cast<std::size_t>(iy) * t.nx + ix];
      if (st) s.lrf.setCell(ix, iy, st == 1 ? 0.95f : 0.05f);
    }
  return s;
}

/// The true obstacle boundary of each layer's height band (occupied cells with a free
/// 4-neighbour) as a distance map: metres from any cell centre to the nearest boundary cell.
struct TruthBoundary {
  Raster raster;
  std::array<cv::Mat, kLayers> distance;  ///< CV_32F metres

  double at(int layer, const Point2& p) const {
    const int ix = raster.col(p.x), iy = raster.row(p.y);
    if (!raster.inside(ix, iy)) return std::numeric_limits<double>::infinity();
    return distance[layer].at<float>(iy, ix);
  }
};

inline TruthBoundary makeTruthBoundary(const OfficeScene& s, const LayerOptions& o) {
  TruthBoundary b;
  for (int l = 0; l < kLayers; ++l) {
    auto band = layerBand(o, l);
    if (l == 0) band.first = 0.02;  // the ground is not an obstacle of layer 0
    const sim_world::CellGrid2D t = sim_world::trueOccupancy2D(
        s.world, s.x0, s.y0, s.x1, s.y1, s.cell, band.first, band.second, true);
    b.raster = Raster{s.x0, s.y0, s.cell, t.nx, t.ny};
    cv::Mat notBoundary(t.ny, t.nx, CV_8U, cv::Scalar(1));
    for (int iy = 0; iy < t.ny; ++iy)
      for (int ix = 0; ix < t.nx; ++ix) {
        if (t.at(ix, iy) == sim_world::kNone) continue;
        const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (const auto& o4 : d) {
          const int jx = ix + o4[0], jy = iy + o4[1];
          if (jx >= 0 && jy >= 0 && jx < t.nx && jy < t.ny && t.at(jx, jy) == sim_world::kNone)
            notBoundary.at<unsigned char>(iy, ix) = 0;
        }
      }
    cv::Mat d;
    cv::distanceTransform(notBoundary, d, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    b.distance[l] = d * s.cell;
  }
  return b;
}

/// Mean distance (m) from the control points of `chains` to the true boundary of `layer`.
inline double meanBoundaryDistance(const TruthBoundary& b, int layer, const Raster& r,
                                   const Chains& chains, std::size_t* count = nullptr) {
  double sum = 0;
  std::size_t n = 0;
  for (const auto& ch : chains)
    for (const auto& p : ch) {
      sum += b.at(layer, toWorld(r, p));
      ++n;
    }
  if (count) *count = n;
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace strata::layered_contours::testing
