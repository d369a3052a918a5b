#include "idc_matcher_params.h"

namespace strata::network_slam {

const strata::ParamBinding<IdcOptions>& idcBinding() {
  static const auto b =
      strata::ParamBinding<IdcOptions>()
          .real("inlier_distance", &IdcOptions::inlierDistance)
          .unitIs("m")
          .range(0.001, 10)
          .describe("a point pair closer than this is an inlier (match quality and covariance)")
          .real("min_sigma", &IdcOptions::minSigma)
          .unitIs("m")
          .range(1e-6, 10)
          .describe("floor of the point residual standard deviation in a match covariance")
          .integer("idc_max_iterations", &IdcOptions::maxIterations)
          .range(1, 10000)
          .describe("IDC iterations (both rules)")
          .angle("idc_initial_window", &IdcOptions::initialWindow)
          .unitIs("deg")
          .range(0.01, 180)
          .describe(
              "matching-range-point rule: initial half-width B_w(0) of the rotation search window")
          .angle("idc_min_window", &IdcOptions::minWindow)
          .unitIs("deg")
          .range(0.01, 180)
          .describe("smallest rotation search window the exponential shrinking reaches")
          .real("idc_decay", &IdcOptions::decay)
          .range(0, 10)
          .describe("a in B_w(t) = B_w(0) exp(-a t) and D(t) = D(0) exp(-a t) (per iteration)")
          .real("idc_initial_pair_distance", &IdcOptions::initialPairDistance)
          .unitIs("m")
          .range(0.001, 100)
          .describe("initial outlier distance D(0): pairs farther apart are rejected")
          .real("idc_min_pair_distance", &IdcOptions::minPairDistance)
          .unitIs("m")
          .range(0.001, 100)
          .describe("smallest outlier distance the shrinking reaches")
          .integer("idc_min_pairs", &IdcOptions::minPairs)
          .range(3, 100000)
          .describe("fewer closest-point pairs than this: the match fails")
          .real("idc_stop_translation", &IdcOptions::stopTranslation)
          .unitIs("m")
          .range(0, 1)
          .describe(
              "stop when an iteration moves less than this (and turns less than "
              "idc_stop_rotation)")
          .angle("idc_stop_rotation", &IdcOptions::stopRotation)
          .unitIs("deg")
          .range(0, 10)
          .describe(
              "stop when an iteration turns less than this (and moves less than "
              "idc_stop_translation)")
          .integer("idc_final_cp_iterations", &IdcOptions::finalClosestPointIterations)
          .range(0, 1000)
          .describe(
              "closest-point-only iterations after IDC converges, at the smallest outlier "
              "distance")
          .boolean("idc_reject_free_ends", &IdcOptions::rejectFreeEnds)
          .describe(
              "drop closest-point pairs that fall beyond the free end of a reference polyline "
              "piece");
  return b;
}

}  // namespace strata::network_slam
