/// @file active_contour.h
/// Sec. IV-C of the indoor omnistereo paper: refinement of the layered contours by an active
/// contour model (eqs. 3-9) minimised greedily, control point by control point, layers 3 -> 0.
/// Positions are pixel (cell) coordinates of the layer raster; every distance in the energies
/// is in pixels (one pixel = one 5 cm cell).
#pragma once

#include "layers.h"

#include <opencv2/core.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace strata::layered_contours {

/// The weights of eq. 3.
struct Weights {
  double alpha = 0.5, beta = 250.0, gamma = 0.0, epsilon = 300.0;
};

struct AcmOptions {
  Weights first{0.5, 250.0, 0.0, 300.0};   ///< Sec. IV-C: minimisation without E_between
  Weights second{0.5, 250.0, 5.0, 300.0};  ///< Sec. IV-C: then with it
  double k = 15.0;                         ///< eq. 6 constant, pixels (not given: 75 cm segments)
  double betweenRange = 10.0;              ///< eq. 8: D_1 at or beyond this gives 0, pixels
  double betweenScale = 100.0;             ///< eq. 8: -scale / (D_1 + 1)
  /// Pixels per unit of eq. 8's D_1 (and of betweenRange): 1 = pixels; 0.2 = centimetres with
  /// 5 cm pixels (the paper does not say; the default: centimetres, see README).
  double betweenUnit = 0.2;
  std::size_t maxRounds = 2000;  ///< safety stop of each minimisation (not in the paper)
};

/// A layer's contour: chains of control points (pixel coordinates), each a polyline.
using Chains = std::vector<std::vector<cv::Point>>;

struct AcmStats {
  std::array<std::size_t, 2> rounds{};  ///< rounds of each minimisation
  std::array<std::size_t, 2> moves{};
  std::array<bool, 2> converged{};  ///< stopped because no point moved
  std::array<bool, 2> cycled{};     ///< stopped because a configuration repeated
  double seconds = 0;
};

struct ApplyOutcome {
  std::size_t rounds = 0, moves = 0;
  bool converged = false, cycled = false;
};

/// The energy terms of eqs. 4-9 for one control point (each unweighted).
struct EnergyTerms {
  double internal = 0;  ///< eqs. 4 + 5 + 6
  double external = 0;  ///< eq. 7
  double between = 0;   ///< eq. 8 (summed over the neighbouring layers)
  double free = 0;      ///< eq. 9
};

/// Eqs. 4-6 for v_c with the previous and next points (either may be absent at a chain end).
double internalEnergy(const cv::Point2d& c, const cv::Point2d* prev, const cv::Point2d* next,
                      double k);

/// Eq. 8 for a distance D_1 (pixels).
double betweenEnergy(double d1, double range, double scale);

/// Distance (pixels) from p to the nearest segment of any chain (or lone point) of `chains`.
double distanceToChains(const cv::Point2d& p, const Chains& chains);

class ActiveContours {
 public:
  /// `maps` holds each layer's eq. 7 and eq. 9 images (LayerMaps::external, freeDistance).
  ActiveContours(const LayerMaps& maps, const AcmOptions& options);

  std::array<Chains, kLayers>& layers() { return layers_; }
  const std::array<Chains, kLayers>& layers() const { return layers_; }

  /// Every layer starts from the same chains (Sec. IV-B: all layers use the same segments).
  void setAll(const Chains& chains);

  /// Eq. 3 at candidate position `at` for control point (layer, chain, index).
  double energy(int layer, std::size_t chain, std::size_t index, const cv::Point& at,
                const Weights& w, EnergyTerms* terms = nullptr) const;
  /// Sum of eq. 3 over every control point of every layer.
  double totalEnergy(const Weights& w) const;

  /// One round of apply_acm: layers 3 -> 0, each point moved to the best of its 8 neighbours
  /// when that lowers its energy. Returns the number of points moved.
  std::size_t round(const Weights& w);
  /// apply_acm: rounds until no point has moved, a configuration repeats (a cycle of greedy
  /// moves) or maxRounds. Returns the rounds run.
  std::size_t apply(const Weights& w, ApplyOutcome* outcome = nullptr);
  /// refine_contour: apply(first) then apply(second).
  AcmStats refine();

 private:
  std::uint64_t stateHash() const;

  const LayerMaps& maps_;
  AcmOptions options_;
  std::array<Chains, kLayers> layers_;
};

}  // namespace strata::layered_contours
