#include "cicp_matcher_params.h"

namespace strata::network_slam {

mrpt::slam::CICP::TConfigParams defaultCicpParams() {
  mrpt::slam::CICP::TConfigParams p;  // MRPT's defaults for what is not set here
  p.ICP_algorithm = mrpt::slam::icpClassic;
  p.maxIterations = 80;
  p.thresholdDist = 0.5;
  p.thresholdAng = mrpt::DEG2RAD(1.0);
  p.ALFA = 0.5;
  p.smallestThresholdDist = 0.05;
  p.onlyUniqueRobust = false;
  p.corresponding_points_decimation = 1;
  p.use_kernel = true;
  p.kernel_rho = 0.07;
  p.skip_quality_calculation = true;  // the quality is computed as for IDC
  return p;
}

namespace {

using TConfigParams = mrpt::slam::CICP::TConfigParams;

const strata::ParamBinding<TConfigParams>& mrptIcpBinding() {
  static const auto b =
      strata::ParamBinding<TConfigParams>()
          .choice("icp_algorithm", &TConfigParams::ICP_algorithm,
                  {{"classic", mrpt::slam::icpClassic},
                   {"levenberg_marquardt", mrpt::slam::icpLevenbergMarquardt}})
          .describe("CICP ICP_algorithm (matcher = icp)")
          .integer("icp_max_iterations", &TConfigParams::maxIterations)
          .range(1, 10000)
          .describe("CICP maxIterations")
          .real("icp_threshold_dist", &TConfigParams::thresholdDist)
          .unitIs("m")
          .range(0.001, 10)
          .describe("CICP thresholdDist: initial maximum pair distance")
          .angle("icp_threshold_ang", &TConfigParams::thresholdAng)
          .unitIs("deg")
          .range(0, 45)
          .describe("CICP thresholdAng: extra pair distance per metre of range")
          .real("icp_alfa", &TConfigParams::ALFA)
          .range(0.01, 0.99)
          .describe("CICP ALFA: threshold reduction factor")
          .real("icp_smallest_threshold_dist", &TConfigParams::smallestThresholdDist)
          .unitIs("m")
          .range(0.001, 10)
          .describe("CICP smallestThresholdDist")
          .boolean("icp_only_unique_robust", &TConfigParams::onlyUniqueRobust)
          .describe("CICP onlyUniqueRobust")
          .integer("icp_decimation", &TConfigParams::corresponding_points_decimation)
          .range(1, 100)
          .describe("CICP corresponding_points_decimation")
          .boolean("icp_use_kernel", &TConfigParams::use_kernel)
          .describe("CICP use_kernel (Cauchy-robust errors)")
          .real("icp_kernel_rho", &TConfigParams::kernel_rho)
          .unitIs("m")
          .range(0.001, 10)
          .describe("CICP kernel_rho");
  return b;
}

}  // namespace

const strata::ParamBinding<CicpOptions>& cicpBinding() {
  static const auto b =
      strata::ParamBinding<CicpOptions>()
          .group(&CicpOptions::icp, mrptIcpBinding())
          .real("icp_fill_spacing", &CicpOptions::fillSpacing)
          .unitIs("m")
          .range(0, 10)
          .describe(
              "matcher = icp: fill gaps between consecutive reference points with points this far "
              "apart (0 = scan points only), so that point-to-point pairs do not snap to samples")
          .real("icp_fill_max_gap", &CicpOptions::fillMaxGap)
          .unitIs("m")
          .range(0, 100)
          .describe(
              "matcher = icp: only gaps up to this long are filled (longer ones are depth jumps)");
  return b;
}

}  // namespace strata::network_slam
