/// @file bayes.h
/// The Bayesian voxel update of the indoor paper (Sec. III-B, eqs. 1-2) and its log-odds form,
/// which both map backends use.
///
/// With O = "an obstacle is detected" and E = "an obstacle exists":
///   eq. 1:  P(E|O) = P(O|E) P(E) / (P(E) P(O|E) + P(~E) P(O|~E))      (occupied voxels)
///   eq. 2:  P(E|~O) = P(~O|E) P(E) / (P(E) P(~O|E) + P(~E) P(~O|~E))  (free voxels)
/// with P(~O|E) = 1 - P(O|E), P(~O|~E) = 1 - P(O|~E), P(~E) = 1 - P(E). In log-odds
/// L = log(P / (1 - P)) both are additions: eq. 1 adds log(P(O|E) / P(O|~E)), eq. 2 adds
/// log(P(~O|E) / P(~O|~E)); the maps store L and add these per observation.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

namespace strata::voxel_map {

/// A sensor's observation model: P(O|E) and P(O|~E) (paper Sec. III-B, from its ref. [8]).
struct SensorModel {
  double pDetectGivenObstacle = 0.6;  ///< P(O|E)
  double pDetectGivenFree = 0.2;      ///< P(O|~E)

  /// Throws std::invalid_argument unless 0 < P(O|~E) < P(O|E) < 1 (a detection must be
  /// evidence for an obstacle, and neither update may be infinite).
  void validate(const std::string& name) const {
    if (!(pDetectGivenFree > 0 && pDetectGivenFree < pDetectGivenObstacle &&
          pDetectGivenObstacle < 1))
      throw std::invalid_argument(name + ": the observation model needs 0 < P(O|~E) < P(O|E) < 1");
  }
  /// Log-odds increment of eq. 1 (an occupied voxel).
  float occupiedLogOdds() const {
    return static_cast<float>(std::log(pDetectGivenObstacle / pDetectGivenFree));
  }
  /// Log-odds increment of eq. 2 (a free voxel); negative.
  float freeLogOdds() const {
    return static_cast<float>(std::log((1 - pDetectGivenObstacle) / (1 - pDetectGivenFree)));
  }
  /// The same increments as OctoMap's prob_hit / prob_miss (logit(prob) = increment).
  double octomapProbHit() const {
    return pDetectGivenObstacle / (pDetectGivenObstacle + pDetectGivenFree);
  }
  double octomapProbMiss() const {
    return (1 - pDetectGivenObstacle) / ((1 - pDetectGivenObstacle) + (1 - pDetectGivenFree));
  }
};

/// Eq. 1: P(E|O) from the prior P(E).
inline double posteriorOccupied(double prior, const SensorModel& m) {
  const double num = m.pDetectGivenObstacle * prior;
  return num / (prior * m.pDetectGivenObstacle + (1 - prior) * m.pDetectGivenFree);
}

/// Eq. 2: P(E|~O) from the prior P(E).
inline double posteriorFree(double prior, const SensorModel& m) {
  const double num = (1 - m.pDetectGivenObstacle) * prior;
  return num / (prior * (1 - m.pDetectGivenObstacle) + (1 - prior) * (1 - m.pDetectGivenFree));
}

/// log(p / (1 - p)) as float, computed like OctoMap's octomap::logodds().
inline float logOdds(double p) { return static_cast<float>(std::log(p / (1 - p))); }
/// 1 / (1 + exp(-l)), like OctoMap's octomap::probability().
inline double probability(float l) { return 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(l))); }

}  // namespace strata::voxel_map
