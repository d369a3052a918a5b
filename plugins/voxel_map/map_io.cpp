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
#include <cctype>
#include <cstdio>
#include <stdexcept>

#include <unistd.h>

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

namespace {

/// Debian's liboctomap is built with its debug output on: a write prints "Writing N nodes to
/// output stream... done." on stderr (fprintf, inside the library). Keep that out of the run's
/// log (and of --quiet) by pointing file descriptor 2 at a temporary file for the write, and
/// quote what OctoMap said when the write fails. The host is single-threaded, so no other
/// message can fall into the window. Without a temporary file nothing is captured.
class StderrCapture {
 public:
  StderrCapture() : file_(std::tmpfile()) {
    std::fflush(stderr);
    if (file_) saved_ = ::dup(2);
    if (saved_ >= 0 && ::dup2(::fileno(file_), 2) < 0) {
      ::close(saved_);
      saved_ = -1;
    }
  }
  ~StderrCapture() {
    restore();
    if (file_) std::fclose(file_);
  }
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;

  /// Restores stderr and returns what was written to it meanwhile.
  std::string finish() {
    restore();
    std::string said;
    if (!file_) return said;
    std::rewind(file_);
    char buffer[512];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, file_)) > 0;)
      said.append(buffer, n);
    return said;
  }

 private:
  void restore() {
    if (saved_ < 0) return;
    std::fflush(stderr);
    ::dup2(saved_, 2);
    ::close(saved_);
    saved_ = -1;
  }
  std::FILE* file_ = nullptr;
  int saved_ = -1;
};

template <class Write>
void writeQuietly(const std::string& path, Write&& write) {
  StderrCapture capture;
  const bool ok = write();
  std::string said = capture.finish();
  if (ok) return;
  while (!said.empty() && std::isspace(static_cast<unsigned char>(said.back()))) said.pop_back();
  throw std::runtime_error("OctoMap could not write " + path +
                           (said.empty() ? std::string() : " (" + said + ")"));
}

}  // namespace

void writeBt(const VoxelMapper& map, const std::string& path) {
  const auto tree = toOcTree(map);
  writeQuietly(path, [&] { return tree->writeBinaryConst(path); });
}

void writeOt(const VoxelMapper& map, const std::string& path) {
  const auto tree = toOcTree(map);
  writeQuietly(path, [&] { return tree->write(path); });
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
