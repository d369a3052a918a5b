#include "voxel_mapper.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace strata::voxel_map {

namespace {
double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
}  // namespace

void MapperOptions::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  require(labeling.voxel > 0 && std::isfinite(labeling.voxel), "voxel: must be positive");
  require(labeling.occupiedSigmas >= 0, "occupied_sigmas: must be >= 0");
  require(labeling.occupiedFraction >= 0 && labeling.occupiedFraction <= 1,
          "occupied_fraction: must be in [0, 1]");
  require(labeling.backWalkStop >= 0, "back_walk_stop: must be >= 0");
  require(labeling.backWalkStop == 0 || labeling.occupiedFraction == 0,
          "back_walk_stop: back walks need occupied_fraction = 0 (they leave the free counts "
          "incomplete)");
  require(rays.maxRange > 0, "max_range: must be positive");
  require(prior > 0 && prior < 1, "prior: must be in (0, 1)");
  require(clampMin > 0 && clampMin < prior && prior < clampMax && clampMax < 1,
          "clamp_min / clamp_max: need 0 < clamp_min < prior < clamp_max < 1");
  require(freeThreshold <= obstacleThreshold, "free_threshold: must not exceed obstacle_threshold");
  require(obstacleThreshold > 0 && obstacleThreshold < 1, "obstacle_threshold: must be in (0, 1)");
  stereo.validate("stereo_p_o_e / stereo_p_o_note");
  lrf.validate("lrf_p_o_e / lrf_p_o_note");
}

VoxelMapper::VoxelMapper(const MapperOptions& options) : options_(options) {
  options_.validate();
  StoreOptions so;
  so.voxel = options_.labeling.voxel;
  so.prior = options_.prior;
  so.clampMin = options_.clampMin;
  so.clampMax = options_.clampMax;
  store_ = options_.backend == Backend::Own ? makeBlockStore(so) : makeOctomapStore(so);
  obstacleL_ = logOdds(options_.obstacleThreshold);
  freeL_ = logOdds(options_.freeThreshold);
}

void VoxelMapper::insertRays(const std::vector<MeasuredRay>& rays, const SensorModel& model) {
  const auto t0 = std::chrono::steady_clock::now();
  labels_.label(rays, options_.labeling);
  const auto t1 = std::chrono::steady_clock::now();
  // eqs. 1 and 2 in log-odds form (bayes.h)
  store_->integrate(labels_, model.occupiedLogOdds(), model.freeLogOdds());
  const auto t2 = std::chrono::steady_clock::now();
  stats_.labelSeconds += seconds(t0, t1);
  stats_.updateSeconds += seconds(t1, t2);
  stats_.labelledFree += labels_.counts().freeVoxels;
  stats_.labelledOccupied += labels_.counts().occupiedVoxels;
}

void VoxelMapper::insertStereo(const mrpt::obs::CObservation3DRangeScan& obs,
                               const mrpt::poses::CPose3D& robot) {
  RayCounts c;
  stereoRays(obs, robot, options_.rays, c, rays_);
  insertRays(rays_, options_.stereo);
  stats_.stereo += c;
  ++stats_.stereoObservations;
}

void VoxelMapper::insertLrf(const mrpt::obs::CObservation2DRangeScan& obs,
                            const mrpt::poses::CPose3D& robot) {
  RayCounts c;
  const auto rays = lrfRays(obs, robot, options_.rays, c);
  insertRays(rays, options_.lrf);
  stats_.lrf += c;
  ++stats_.lrfObservations;
}

VoxelClass VoxelMapper::classOf(float l) const {
  if (l > obstacleL_) return VoxelClass::Obstacle;
  if (l < freeL_) return VoxelClass::Free;
  return VoxelClass::Undecided;
}

VoxelClass VoxelMapper::classify(const VoxelKey& key) const {
  const auto l = store_->logOdds(key);
  return l ? classOf(*l) : VoxelClass::Unknown;
}

double VoxelMapper::probability(const VoxelKey& key) const {
  const auto l = store_->logOdds(key);
  return l ? voxel_map::probability(*l) : options_.prior;
}

std::vector<VoxelKey> VoxelMapper::obstacles() const {
  std::vector<VoxelKey> out;
  store_->forEachKnown([&](const VoxelKey& k, float l) {
    if (l > obstacleL_) out.push_back(k);
  });
  std::sort(out.begin(), out.end(), [](const VoxelKey& a, const VoxelKey& b) {
    if (a.z != b.z) return a.z < b.z;
    if (a.y != b.y) return a.y < b.y;
    return a.x < b.x;
  });
  return out;
}

mrpt::math::TPoint3D VoxelMapper::centre(const VoxelKey& k) const {
  const double r = options_.labeling.voxel;
  return {(k.x + 0.5) * r, (k.y + 0.5) * r, (k.z + 0.5) * r};
}

ClassCounts VoxelMapper::counts() const {
  ClassCounts c;
  store_->forEachKnown([&](const VoxelKey&, float l) {
    ++c.known;
    switch (classOf(l)) {
      case VoxelClass::Obstacle:
        ++c.obstacle;
        break;
      case VoxelClass::Free:
        ++c.free;
        break;
      default:
        ++c.undecided;
        break;
    }
  });
  return c;
}

}  // namespace strata::voxel_map
