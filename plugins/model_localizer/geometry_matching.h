/// @file geometry_matching.h
/// Geometric matching of the indoor paper (Sec. VII): "the distribution of distances in all
/// directions centered at the robot", per layer, from the model's plane segments within
/// `maxDistance` of a candidate point and from the local 3D map of the test data, compared by
/// the sum of absolute differences (SAD) over every orientation shift.
#pragma once

#include "model_files.h"

#include <cstdint>
#include <vector>

namespace strata::model_localizer {

inline constexpr int kLayers = 4;

struct GeometryOptions {
  int bins = 360;            ///< angular bins over 360 deg
  double maxDistance = 3.0;  ///< m; Sec. VII: segments within 3 m of the robot
  /// Height bands of layers 1..3 (Sec. IV-A): [0.60, 0.85), [0.85, 1.20), [1.20, 1.60) m above
  /// the floor; layer 0 (below 0.60 m) is the LRF's (Sec. IV-A: "detected by LRF").
  double layerBounds[4] = {0.60, 0.85, 1.20, 1.60};
  double minPointRange = 0.30;  ///< m; nearer local points (the robot itself) are ignored
  /// A bin's local distance is this quantile of the horizontal distances of its points (0 =
  /// the nearest point; a small quantile ignores isolated stereo outliers).
  double binQuantile = 0.1;
  int minPointsPerBin = 1;  ///< a local bin with fewer points is unobserved
  /// Each bin adds min(|model - local|, differenceCap) to the SAD (m; 0: no cap, the paper's
  /// plain SAD). Objects the model lacks (chairs, the test robot's surroundings changed) then
  /// cost a bounded amount instead of outweighing the bins that agree.
  double differenceCap = 0.0;
  bool layerEnabled[kLayers] = {true, true, true, true};

  /// Layer (1..3) of a stereo point at height z (robot frame), or -1 outside the bands.
  int stereoLayer(double z) const;
  double binWidth() const;
};

/// Distances per layer and angular bin (bin j covers azimuths [j, j+1) * 2 pi / bins,
/// counter-clockwise from the frame's x axis). `value` is capped at maxDistance; `observed`
/// tells whether a local bin holds data (model bins are always observed).
struct DistanceDistribution {
  int bins = 0;
  std::vector<float> value;            ///< kLayers * bins, layer-major
  std::vector<std::uint8_t> observed;  ///< kLayers * bins
  float& at(int layer, int bin) { return value[static_cast<std::size_t>(layer * bins + bin)]; }
  float at(int layer, int bin) const { return value[static_cast<std::size_t>(layer * bins + bin)]; }
  std::size_t observedCount() const;
};

/// The model's distribution at (x, y) in the world frame: per layer, along the centre ray of
/// every bin, the distance to the nearest segment of that layer, capped at maxDistance.
DistanceDistribution modelDistribution(const std::vector<ModelSegment>& segments, double x,
                                       double y, const GeometryOptions& options);

/// One point of the local map in the current robot frame (metres), with its layer (0..3).
struct LocalPoint {
  float x = 0, y = 0;
  std::uint8_t layer = 0;
};

/// The local map's distribution in the robot frame: per layer and bin, the binQuantile of the
/// horizontal distances of its points (points beyond maxDistance count as "observed, free to
/// maxDistance").
DistanceDistribution localDistribution(const std::vector<LocalPoint>& points,
                                       const GeometryOptions& options);

struct GeometryMatch {
  double sad = 0;  ///< sum over observed local bins of |model - local| (m)
  int shift = 0;   ///< bins: model bin = (local bin + shift) mod bins
  double yaw = 0;  ///< rad in [0, 2 pi): robot heading = shift * bin width
  std::size_t comparedBins = 0;
  /// The best shifts as (shift, sad), best first, at least `separation` bins apart (local
  /// minima of the SAD over the orientation): alternatives[0] is (shift, sad) above.
  std::vector<std::pair<int, double>> alternatives;
};

/// SAD of the two distributions minimised over every orientation shift (Sec. VII). The
/// robot-frame azimuth phi is the world azimuth phi + yaw, so local bin i meets model bin
/// (i + shift) mod bins.
GeometryMatch matchDistributions(const DistanceDistribution& model,
                                 const DistanceDistribution& local, int hypotheses = 1,
                                 int separation = 1, double differenceCap = 0);

/// SAD at one given shift.
double sadAtShift(const DistanceDistribution& model, const DistanceDistribution& local, int shift,
                  double differenceCap = 0);

}  // namespace strata::model_localizer
