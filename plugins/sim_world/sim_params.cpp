#include "sim_params.h"

namespace strata::sim_world {

const ParamBinding<SimSettings>& commonBinding() {
  using S = SimSettings;
  using O = SimulationOptions;
  using E = OdometryErrorModel;
  static const auto b =
      ParamBinding<S>()
          .path("world", &S::world)
          .required()
          .describe("world file (.world, see docs/world-format.md)")
          .group(&S::simulation,
                 ParamBinding<O>()
                     .string("route", &O::route)
                     .describe("route of the world the robot drives")
                     .integer("seed", &O::seed)
                     .min(0)
                     .describe("noise seed, combined with the run's [pipeline] seed (same seeds: "
                               "identical data)")
                     .real("speed", &O::speed)
                     .unitIs("m/s")
                     .range(0.01, 20)
                     .describe("driving speed along the route: sets the timestamps")
                     .real("dwell", &O::dwell)
                     .unitIs("s")
                     .range(0, 3600)
                     .describe("time spent at each acquisition position (e.g. 4.8 s for a 3D "
                               "scan, urban paper)")
                     .real("start_time", &O::startTime)
                     .unitIs("s")
                     .min(0)
                     .describe("timestamp of the first position (seconds since the UNIX epoch)")
                     .integer("first_position", &O::first)
                     .min(0)
                     .describe("first route position produced (0-based)"))
          .integer("last_position", &S::lastPosition)
          .min(-1)
          .describe("last route position produced, inclusive (-1: to the end)")
          .group(
              &S::sensors,
              ParamBinding<SensorSuite>()
                  .boolean("odometry", &SensorSuite::odometry)
                  .describe(
                      "log odometry (CActionRobotMovement2D and the frame's odometry increment)")
                  .group(&SensorSuite::odometryErrors,
                         ParamBinding<E>()
                             .real("odo_scale_error", &E::scaleError)
                             .range(-0.5, 0.5)
                             .describe("systematic: measured distance = true * (1 + this)")
                             .real("odo_turn_scale_error", &E::turnScaleError)
                             .range(-0.5, 0.5)
                             .describe("systematic: measured turn = true * (1 + this) (wheel-base "
                                       "error)")
                             .real("odo_heading_bias", &E::headingBiasDegPerM)
                             .unitIs("deg/m")
                             .range(-30, 30)
                             .describe("systematic heading drift per metre travelled (unequal "
                                       "wheel radii)")
                             .real("odo_sigma_xy", &E::sigmaTranslation)
                             .unitIs("m/sqrt(m)")
                             .range(0, 1)
                             .describe("random translation error per axis, grows with the square "
                                       "root of the distance")
                             .real("odo_sigma_heading", &E::sigmaHeadingDegPerSqrtM)
                             .unitIs("deg/sqrt(m)")
                             .range(0, 30)
                             .describe("random heading error, grows with the square root of the "
                                       "distance")
                             .real("odo_sigma_turn", &E::sigmaTurnFraction)
                             .range(0, 1)
                             .describe("random heading error as a fraction of the angle turned"))
                  .boolean("ground_truth", &SensorSuite::groundTruth)
                  .describe(
                      "log the true pose (CObservationRobotPose and the frame's ground truth)")
                  .string("ground_truth_label", &SensorSuite::groundTruthLabel)
                  .describe("sensor label of the true pose"))
          .boolean("pictures", &S::pictures)
          .describe(
              "save(): also write PNGs of the world from above and of the first frame's "
              "observations");
  return b;
}

const ParamBinding<SimSettings>& sensorNamesBinding() {
  static const auto b =
      ParamBinding<SimSettings>()
          .labels("sensors", &SimSettings::sensorNames)
          .describe("sensors in every frame: any of lrf, rotating_laser, omnistereo (or none)");
  return b;
}

const ParamBinding<SimSettings>& lrfBinding() {
  using C = LrfConfig;
  static const auto b = ParamBinding<SimSettings>().group(
      &SimSettings::lrf,
      ParamBinding<C>()
          .string("lrf_label", &C::label)
          .describe("sensor label of the 2D laser range finder")
          .real("lrf_fov", &C::fovDeg)
          .unitIs("deg")
          .range(1, 360)
          .describe("field of view")
          .integer("lrf_beams", &C::beams)
          .range(2, 100000)
          .describe("number of beams")
          .real("lrf_max_range", &C::maxRange)
          .unitIs("m")
          .range(0.1, 1000)
          .describe("maximum range")
          .real("lrf_min_range", &C::minRange)
          .unitIs("m")
          .range(0, 100)
          .describe("minimum range")
          .real("lrf_range_sigma", &C::rangeSigma)
          .unitIs("m")
          .range(0, 10)
          .describe("Gaussian range noise (standard deviation)")
          .pose3d("lrf_pose", &C::sensorPose)
          .defaultText("0.20 0 0.35 0 0 0")
          .describe("sensor pose on the robot (x y z yaw pitch roll); 35 cm above the floor "
                    "in the indoor paper"));
  return b;
}

const ParamBinding<SimSettings>& rotatingLaserBinding() {
  using C = RotatingLaserConfig;
  static const auto b = ParamBinding<SimSettings>().group(
      &SimSettings::rotatingLaser,
      ParamBinding<C>()
          .string("rot_label", &C::label)
          .describe("sensor label of the rotating 2D laser (3D scans)")
          .real("rot_azimuth_step", &C::azimuthStepDeg)
          .unitIs("deg")
          .range(0.05, 45)
          .describe("horizontal resolution: angle between vertical raw scans (urban paper: "
                    "1.0)")
          .real("rot_elevation_step", &C::elevationStepDeg)
          .unitIs("deg")
          .range(0.05, 45)
          .describe("vertical resolution within a raw scan (urban paper: 0.5)")
          .real("rot_elevation_min", &C::elevationMinDeg)
          .unitIs("deg")
          .range(-90, 90)
          .describe("lowest beam elevation (urban paper: 90 deg opening)")
          .real("rot_elevation_max", &C::elevationMaxDeg)
          .unitIs("deg")
          .range(-90, 90)
          .describe("highest beam elevation")
          .real("rot_max_range", &C::maxRange)
          .unitIs("m")
          .range(0.1, 1000)
          .describe("maximum range")
          .real("rot_min_range", &C::minRange)
          .unitIs("m")
          .range(0, 100)
          .describe("minimum range")
          .real("rot_range_sigma", &C::rangeSigma)
          .unitIs("m")
          .range(0, 10)
          .describe("Gaussian range noise (SICK LMS 291: 0.01)")
          .real("rot_range_units", &C::rangeUnits)
          .unitIs("m")
          .range(1e-4, 0.1)
          .describe("metres per unit of the 16-bit range image (max range <= 65535 units)")
          .pose3d("rot_pose", &C::sensorPose)
          .defaultText("0 0 1.10 0 0 0")
          .describe("sensor pose on the robot")
          .boolean("rot_store_points", &C::storePoints)
          .describe("also store the 3D points (points3D_*) beside the range image"));
  return b;
}

const ParamBinding<SimSettings>& omniStereoBinding() {
  using C = OmniStereoConfig;
  using R = OmniStereoRig;
  using P = CylindricalPanorama;
  static const auto b = ParamBinding<SimSettings>().group(
      &SimSettings::omniStereo,
      ParamBinding<C>()
          .string("stereo_label", &C::label)
          .describe("sensor label of the omnidirectional stereo pair")
          .group(&C::rig,
                 ParamBinding<R>()
                     .group(&R::camera, ParamBinding<P>()
                                            .integer("stereo_width", &P::width)
                                            .range(16, 8192)
                                            .describe("panorama width (indoor paper: 720)")
                                            .integer("stereo_height", &P::height)
                                            .range(8, 4096)
                                            .describe("panorama height (indoor paper: 100)")
                                            .real("stereo_vfov", &P::vfovDeg)
                                            .unitIs("deg")
                                            .range(5, 170)
                                            .describe("vertical field of view of each panorama, "
                                                      "symmetric about the horizon"))
                     .real("stereo_baseline", &R::baseline)
                     .unitIs("m")
                     .range(0.01, 5)
                     .describe("vertical distance between the two cameras")
                     .real("stereo_mount_height", &R::height)
                     .unitIs("m")
                     .range(0, 10)
                     .describe("height of the lower camera above the floor"))
          .real("stereo_pixel_noise", &C::pixelNoiseSigma)
          .range(0, 100)
          .describe("Gaussian pixel noise per channel (grey levels, 0-255)")
          .real("stereo_max_range", &C::maxRange)
          .unitIs("m")
          .range(0.1, 1000)
          .describe("rays beyond this see the background"));
  return b;
}

}  // namespace strata::sim_world
