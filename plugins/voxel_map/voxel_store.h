/// @file voxel_store.h
/// Where the voxels' log-odds live: the two backends behind `backend = own | octomap`.
/// Both apply the same per-observation labels (labeling.h) with the same float arithmetic:
/// L <- clamp(L + increment) where the increment is eq. 1's (occupied) or eq. 2's (free) in
/// log-odds (bayes.h), and a voxel never updated is *unknown* (it starts at the prior P(E)).
#pragma once

#include "labeling.h"

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace octomap {
class OcTree;
}

namespace strata::voxel_map {

struct StoreOptions {
  double voxel = 0.05;      ///< m
  double prior = 0.5;       ///< P(E) of a voxel never observed
  double clampMin = 0.001;  ///< probabilities are kept within [clampMin, clampMax]
  double clampMax = 0.999;
};

class VoxelStore {
 public:
  virtual ~VoxelStore();
  virtual const char* name() const = 0;
  /// Apply one observation's labels: occupied voxels add `occupiedUpdate` (eq. 1), free ones
  /// `freeUpdate` (eq. 2) to their log-odds.
  virtual void integrate(const ObservationLabels& labels, float occupiedUpdate,
                         float freeUpdate) = 0;
  /// Every voxel updated at least once, with its log-odds.
  virtual void forEachKnown(const std::function<void(const VoxelKey&, float)>& f) const = 0;
  /// The log-odds of a voxel, or nullopt when it was never updated.
  virtual std::optional<float> logOdds(const VoxelKey& key) const = 0;
  virtual std::size_t knownVoxels() const = 0;
  /// Heap bytes the store holds (an estimate for the hash map's nodes).
  virtual std::size_t memoryBytes() const = 0;
  /// The OctoMap tree when this is the octomap backend, else nullptr.
  virtual const octomap::OcTree* octree() const { return nullptr; }
};

/// Ours: a hash map of 8 x 8 x 8 blocks of float log-odds (NaN = never updated).
std::unique_ptr<VoxelStore> makeBlockStore(const StoreOptions& options);
/// octomap::OcTree at the same resolution, updated with OcTree::updateNode(key, log-odds).
std::unique_ptr<VoxelStore> makeOctomapStore(const StoreOptions& options);

/// OctoMap's key of a voxel; throws std::out_of_range beyond OctoMap's +-32768 voxels.
std::array<std::uint16_t, 3> octomapKey(const VoxelKey& key);

}  // namespace strata::voxel_map
