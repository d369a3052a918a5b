#include "cicp_params.h"

#include "icp_odometry.h"

namespace strata::icp_odometry {

mrpt::slam::CICP::TConfigParams defaultCicpParams() {
  mrpt::slam::CICP::TConfigParams p;  // MRPT's defaults for what is not set here
  p.ICP_algorithm = mrpt::slam::icpClassic;
  p.maxIterations = 80;
  p.minAbsStep_trans = 1e-3;
  p.minAbsStep_rot = mrpt::DEG2RAD(0.05);
  p.thresholdDist = 0.3;
  p.thresholdAng = mrpt::DEG2RAD(1.0);
  p.ALFA = 0.5;
  p.smallestThresholdDist = 0.05;
  p.onlyUniqueRobust = false;
  p.corresponding_points_decimation = 2;
  p.use_kernel = true;
  p.kernel_rho = 0.07;
  p.Axy_aprox_derivatives = 0.05;
  p.LM_initial_lambda = 1e-4;
  // The pose covariance and the quality figure are not used: skip their cost.
  p.skip_cov_calculation = true;
  p.skip_quality_calculation = true;
  return p;
}

const strata::ParamBinding<mrpt::slam::CICP::TConfigParams>& cicpBinding() {
  using P = mrpt::slam::CICP::TConfigParams;
  static const auto b =
      strata::ParamBinding<P>()
          .choice("icp_algorithm", &P::ICP_algorithm,
                  {{"classic", mrpt::slam::icpClassic},
                   {"levenberg_marquardt", mrpt::slam::icpLevenbergMarquardt}})
          .describe(
              "CICP ICP_algorithm: icpClassic or icpLevenbergMarquardt (LM takes small damped "
              "steps: lower min_abs_step_trans/rot to about 1e-6 m / 1e-4 deg with it)")
          .integer("max_iterations", &P::maxIterations)
          .range(1, 10000)
          .describe("CICP maxIterations: iterations before the thresholds are forced down")
          .real("min_abs_step_trans", &P::minAbsStep_trans)
          .unitIs("m")
          .range(0, 1)
          .describe("CICP minAbsStep_trans: a translation step below this counts as converged")
          .angle("min_abs_step_rot", &P::minAbsStep_rot)
          .unitIs("deg")
          .range(0, 10)
          .describe("CICP minAbsStep_rot: a rotation step below this counts as converged")
          .real("threshold_dist", &P::thresholdDist)
          .unitIs("m")
          .range(0.001, 10)
          .describe("CICP thresholdDist: initial maximum distance of a point correspondence")
          .angle("threshold_ang", &P::thresholdAng)
          .unitIs("deg")
          .range(0, 45)
          .describe(
              "CICP thresholdAng: extra correspondence distance per metre of range (as an angle)")
          .real("alfa", &P::ALFA)
          .range(0.01, 0.99)
          .describe("CICP ALFA: factor applied to the thresholds at each convergence")
          .real("smallest_threshold_dist", &P::smallestThresholdDist)
          .unitIs("m")
          .range(0.001, 10)
          .describe("CICP smallestThresholdDist: ICP stops when the threshold falls below this")
          .boolean("only_unique_robust", &P::onlyUniqueRobust)
          .describe("CICP onlyUniqueRobust: keep only mutually unique correspondences")
          .integer("corresponding_points_decimation", &P::corresponding_points_decimation)
          .range(1, 100)
          .describe("CICP corresponding_points_decimation: use every N-th scan point per iteration")
          .boolean("use_kernel", &P::use_kernel)
          .describe("CICP use_kernel: Cauchy-robust errors (Levenberg-Marquardt and covariance)")
          .real("kernel_rho", &P::kernel_rho)
          .unitIs("m")
          .range(0.001, 10)
          .describe("CICP kernel_rho: scale of the Cauchy kernel")
          .real("lm_axy_aprox_derivatives", &P::Axy_aprox_derivatives)
          .unitIs("m")
          .range(1e-6, 1)
          .describe(
              "CICP Axy_aprox_derivatives: finite-difference step of the Levenberg-Marquardt "
              "Jacobians")
          .real("lm_initial_lambda", &P::LM_initial_lambda)
          .range(0, 1e6)
          .describe("CICP LM_initial_lambda: initial damping of the Levenberg-Marquardt method");
  return b;
}

}  // namespace strata::icp_odometry
