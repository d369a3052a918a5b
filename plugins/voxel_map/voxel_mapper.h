/// @file voxel_mapper.h
/// The indoor paper's 3D obstacle map (Sec. III): per observation, voxel attributes from the
/// stereo points or the LRF scan (Fig. 3, labeling.h), a Bayesian update of each labelled voxel
/// with that sensor's observation model (eqs. 1-2, bayes.h), and the obstacle voxels, those
/// with P(E) above a threshold (Sec. III-C: 0.8). World frame, metres.
#pragma once

#include "bayes.h"
#include "labeling.h"
#include "observations.h"
#include "voxel_store.h"

#include <mrpt/math/TPoint3D.h>

#include <cstddef>
#include <memory>
#include <vector>

namespace strata::voxel_map {

enum class Backend { Own, Octomap };

/// A voxel's state: never observed, free (P < freeThreshold), undecided, or an obstacle
/// (P > obstacleThreshold).
enum class VoxelClass : std::uint8_t { Unknown = 0, Free = 1, Undecided = 2, Obstacle = 3 };

struct MapperOptions {
  Backend backend = Backend::Own;
  LabelingOptions labeling;  ///< voxel size and uncertainty volume
  RayOptions rays;           ///< range limit and sensor uncertainties
  double prior = 0.5;        ///< P(E) before any observation
  double clampMin = 0.001, clampMax = 0.999;
  SensorModel stereo{0.6, 0.2};    ///< P(O|E), P(O|~E) of the omnidirectional stereo
  SensorModel lrf{0.9, 0.05};      ///< P(O|E), P(O|~E) of the LRF
  double obstacleThreshold = 0.8;  ///< Sec. III-C
  double freeThreshold = 0.5;

  /// Throws std::invalid_argument naming the offending option.
  void validate() const;
};

struct ClassCounts {
  std::size_t known = 0, free = 0, undecided = 0, obstacle = 0;
};

struct MapperStats {
  std::size_t stereoObservations = 0, lrfObservations = 0;
  RayCounts stereo, lrf;
  std::size_t labelledFree = 0, labelledOccupied = 0;  ///< summed over observations
  double labelSeconds = 0, updateSeconds = 0;          ///< CPU time of the two phases
};

class VoxelMapper {
 public:
  explicit VoxelMapper(const MapperOptions& options);

  /// Integrate one stereo range observation / LRF scan taken at robot pose `robot`.
  /// Throws ObservationError on bad content (nothing is integrated then).
  void insertStereo(const mrpt::obs::CObservation3DRangeScan& obs,
                    const mrpt::poses::CPose3D& robot);
  void insertLrf(const mrpt::obs::CObservation2DRangeScan& obs, const mrpt::poses::CPose3D& robot);
  /// Integrate one observation given as rays, with its sensor model.
  void insertRays(const std::vector<MeasuredRay>& rays, const SensorModel& model);

  VoxelClass classify(const VoxelKey& key) const;
  VoxelClass classOf(float logOdds) const;
  /// P(E) of a voxel (the prior when never observed).
  double probability(const VoxelKey& key) const;
  /// Obstacle voxel keys, sorted (z, y, x).
  std::vector<VoxelKey> obstacles() const;
  /// The centre of a voxel (m).
  mrpt::math::TPoint3D centre(const VoxelKey& key) const;
  ClassCounts counts() const;

  const MapperOptions& options() const { return options_; }
  const VoxelStore& store() const { return *store_; }
  const MapperStats& stats() const { return stats_; }
  const ObservationLabels& lastLabels() const { return labels_; }

 private:
  MapperOptions options_;
  std::unique_ptr<VoxelStore> store_;
  ObservationLabels labels_;
  std::vector<MeasuredRay> rays_;  ///< the current stereo observation's (memory reused)
  MapperStats stats_;
  float obstacleL_, freeL_;
};

}  // namespace strata::voxel_map
