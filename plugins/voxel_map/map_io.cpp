#include "map_io.h"

#include <mrpt/img/color_maps.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/opengl/COpenGLScene.h>
#include <mrpt/opengl/CPointCloudColoured.h>
#include <mrpt/opengl/CSetOfObjects.h>
#include <mrpt/opengl/stock_objects.h>
#include <mrpt/serialization/CArchive.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <stdexcept>

namespace strata::voxel_map {

std::unique_ptr<octomap::OcTree> toOcTree(const VoxelMapper& map) {
  std::unique_ptr<octomap::OcTree> tree;
  if (const auto* t = map.store().octree()) {
    tree = std::make_unique<octomap::OcTree>(*t);
  } else {
    tree = std::make_unique<octomap::OcTree>(map.options().labeling.voxel);
    tree->setClampingThresMin(map.options().clampMin);
    tree->setClampingThresMax(map.options().clampMax);
    map.store().forEachKnown([&](const VoxelKey& k, float l) {
      const auto a = octomapKey(k);
      tree->setNodeValue(octomap::OcTreeKey(a[0], a[1], a[2]), l, true);
    });
    tree->updateInnerOccupancy();
  }
  tree->setOccupancyThres(map.options().obstacleThreshold);
  return tree;
}

void writeBt(const VoxelMapper& map, const std::string& path) {
  const auto tree = toOcTree(map);
  if (!tree->writeBinaryConst(path)) throw std::runtime_error("OctoMap could not write " + path);
}

void writeOt(const VoxelMapper& map, const std::string& path) {
  const auto tree = toOcTree(map);
  if (!tree->write(path)) throw std::runtime_error("OctoMap could not write " + path);
}

void write3DScene(const VoxelMapper& map, const std::string& path, double floorZ, double colorTop) {
  auto cloud = mrpt::opengl::CPointCloudColoured::Create();
  const auto keys = map.obstacles();
  cloud->reserve(keys.size());
  for (const auto& k : keys) {
    const auto c = map.centre(k);
    const double h = c.z - floorZ;
    float r, g, b;
    mrpt::img::jet2rgb(static_cast<float>(std::clamp(h / colorTop, 0.0, 1.0)), r, g, b);
    cloud->push_back(static_cast<float>(c.x), static_cast<float>(c.y), static_cast<float>(h), r, g,
                     b);
  }
  cloud->setPointSize(4.0f);
  cloud->setName("obstacle_voxels");
  mrpt::opengl::COpenGLScene scene;
  scene.insert(mrpt::opengl::stock_objects::CornerXYZ(0.5f));
  scene.insert(cloud);
  mrpt::io::CFileGZOutputStream f;
  if (!f.open(path)) throw std::runtime_error("cannot open " + path + " for writing");
  mrpt::serialization::archiveFrom(f) << scene;
  f.close();
}

}  // namespace strata::voxel_map
