/// @file plugin.h
/// `voxel_map`: the Mapper glue around VoxelMapper (voxel_mapper.h) and its writers.
#pragma once

#include "voxel_mapper.h"

#include <strata/mapper.h>
#include <strata/params.h>

#include <mrpt/maps/CSimplePointsMap.h>

#include <memory>
#include <optional>
#include <set>
#include <string>

namespace strata::voxel_map {

/// Integrates, per frame at `frame.pose`, the stereo range observations (CObservation3DRangeScan
/// labelled `stereo_labels`) and the LRF scans (CObservation2DRangeScan labelled `lrf_labels`)
/// into the Bayesian voxel map, and publishes the obstacle voxel centres as
/// `<instance>.<product>` (CSimplePointsMap, world frame, z = height above `floor_z`) at
/// finalize() (and every `publish_every` frames). Trajectory revisions are counted but the map
/// keeps the poses it was built with (no per-frame data is kept).
class VoxelMapPlugin : public Mapper {
 public:
  static ParamSchema schema();

  void configure(const Params& params) override;
  std::vector<ProductDecl> provides() const override;
  void process(const Frame& frame, const Trajectory& trajectory) override;
  void finalize() override;
  void save() override;
  Report report() const override;

  const VoxelMapper& mapper() const { return *mapper_; }
  const std::string& productName() const { return productName_; }

 private:
  void publish();

  MapperOptions options_;
  std::set<std::string> stereoLabels_, lrfLabels_;
  std::string productName_, basename_;
  double floorZ_ = 0, colorTop_ = 3;
  bool writeOt_ = true;
  long long publishEvery_ = 0;
  std::unique_ptr<VoxelMapper> mapper_;
  std::shared_ptr<mrpt::maps::CSimplePointsMap> obstacles_;
  std::optional<std::size_t> seenRevision_;
  std::size_t frames_ = 0, framesWithoutPose_ = 0, framesWithoutData_ = 0, revisions_ = 0;
  double integrateSeconds_ = 0;
};

}  // namespace strata::voxel_map
