#include "options.h"

#include "cicp_matcher_params.h"
#include "idc_matcher_params.h"
#include "network_slam_params.h"
#include "scan_params.h"

#include <strata/errors.h>

#include <algorithm>
#include <stdexcept>

namespace strata::network_slam {

namespace {

const strata::ParamBinding<Options>& optionsBinding() {
  // The key order of the docs: scans, nodes, matchers, then the network.
  static const auto b =
      strata::ParamBinding<Options>()
          .string("scan_label", &Options::scanLabel)
          .describe(
              "sensorLabel of the 2D scans to match (LANDMARK_SCAN for the urban pipeline's "
              "virtual landmark scan, the laser's label on a 2D laser log); empty = first 2D scan "
              "of a frame")
          .group(&Options::filter, scanFilterBinding())
          .group(&Options::slam, slamNodeBinding())
          .choice("matcher", &Options::matcher,
                  {{"idc", MatcherKind::Idc}, {"icp", MatcherKind::Cicp}})
          .describe("idc: Lu & Milios' iterative dual correspondence; icp: MRPT's mrpt::slam::CICP")
          .group(&Options::idc, idcBinding())
          .group(&Options::cicp, cicpBinding())
          .group(&Options::slam, slamNetworkBinding())
          .boolean("graph_png", &Options::graphPng)
          .describe("save graph.png: nodes, edges and node scans")
          .real("png_pixels_per_metre", &Options::pngPixelsPerMetre)
          .range(1, 1000)
          .describe("scale of graph.png")
          .boolean("png_scans", &Options::pngScans)
          .describe("draw the node scans (light grey) in graph.png");
  return b;
}

}  // namespace

strata::ParamSchema schema() {
  strata::ParamSchema s;
  optionsBinding().declare(s);
  return s;
}

Options optionsFromParams(const strata::Params& p) {
  Options o = optionsBinding().read(p);
  auto bad = [&](const char* key, const std::string& what) {
    return ConfigError("", p.instance(), key, what);
  };
  // Keys shared across the groups: one key, copied where the other component needs it.
  o.cicp.minPairs = o.idc.minPairs;
  o.cicp.inlierDistance = o.idc.inlierDistance;
  o.cicp.minSigma = o.idc.minSigma;
  SlamOptions& s = o.slam;
  s.minScanPoints = std::max(s.minScanPoints, o.idc.minPairs);
  s.wide.enabled = s.loopClosure && s.wide.enabled;
  s.wide.search.boundRatio = s.wide.maxPeakRatio;

  // Rules across keys.
  if (o.filter.minRange >= o.filter.maxRange) throw bad("min_range", "must be below max_range");
  if (o.idc.minWindow > o.idc.initialWindow)
    throw bad("idc_min_window", "must not exceed idc_initial_window");
  if (o.idc.minPairDistance > o.idc.initialPairDistance)
    throw bad("idc_min_pair_distance", "must not exceed idc_initial_pair_distance");
  if (o.cicp.icp.smallestThresholdDist > o.cicp.icp.thresholdDist)
    throw bad("icp_smallest_threshold_dist", "must not exceed icp_threshold_dist");
  if (s.loopClosure && s.loopMinNodeGap < s.neighbourNodes + 2)
    throw bad("loop_min_node_gap", "must be at least neighbour_nodes + 2 (" +
                                       std::to_string(s.neighbourNodes + 2) + ")");
  const CorrelativeOptions& cs = s.wide.search;
  if (s.wide.enabled && cs.coarseStep < cs.resolution)
    throw bad("wide_coarse_step", "must be at least wide_resolution");
  if (s.wide.enabled && cs.searchXY / cs.resolution > 4000)
    throw bad("wide_resolution", "too fine for wide_search_xy (more than 4000 steps per axis)");
  if (s.solver.kind == SolverKind::MrptSpa && !haveMrptGraphSlam())
    throw bad("solver",
              "this build has no MRPT graph SLAM (libmrpt-graphslam-dev was not found "
              "when it was built); use lu_milios");
  return o;
}

Options defaultOptions(const std::map<std::string, std::string>& overrides) {
  static const strata::ParamSchema s = schema();
  return optionsFromParams(strata::resolveParams(s, overrides, "network_slam", "<defaults>", ""));
}

std::unique_ptr<ScanMatcher> makeMatcher(const Options& o) {
  if (o.matcher == MatcherKind::Cicp) return std::make_unique<CicpMatcher>(o.cicp);
  return std::make_unique<IdcMatcher>(o.idc);
}

std::unique_ptr<NetworkSlam> makeSlam(const Options& o) {
  return std::make_unique<NetworkSlam>(o.slam, makeMatcher(o), makeSolver(o.slam.solver));
}

}  // namespace strata::network_slam
