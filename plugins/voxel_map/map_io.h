/// @file map_io.h
/// Files of an obstacle map, in formats existing viewers read: OctoMap `.bt` (octovis; the
/// occupied bit = obstacle voxel, P > obstacle threshold), OctoMap `.ot` (full log-odds), and
/// an MRPT `.3Dscene` (SceneViewer3D) with the obstacle voxels as a point cloud coloured by
/// height. Each writes to exactly `path`; failures throw std::runtime_error.
#pragma once

#include "voxel_mapper.h"

#include <memory>
#include <string>

namespace octomap {
class OcTree;
}

namespace strata::voxel_map {

/// The map as an OcTree (a copy for the octomap backend), occupancy threshold = the obstacle
/// threshold.
std::unique_ptr<octomap::OcTree> toOcTree(const VoxelMapper& map);

void writeBt(const VoxelMapper& map, const std::string& path);
void writeOt(const VoxelMapper& map, const std::string& path);
/// Obstacle voxel centres with z shifted by -floorZ, coloured by height (jet, 0..colorTop m).
void write3DScene(const VoxelMapper& map, const std::string& path, double floorZ, double colorTop);

}  // namespace strata::voxel_map
