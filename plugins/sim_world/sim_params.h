/// @file sim_params.h
/// The parameters of the simulator's sources (sim_robot, sim_lrf, sim_rotating_laser,
/// sim_omnistereo), each bound once to the setting it fills (strata::ParamBinding). The defaults
/// are the initializers of SimSettings and of the core's configs it holds; where the sources
/// depart from the core (the odometry error model, perfect in the core), SimSettings says so.
#pragma once

#include "robot_simulator.h"

#include <strata/param_binding.h>
#include <strata/params.h>

#include <string>
#include <vector>

namespace strata::sim_world {

/// Everything a simulated source reads. Each sensor's config is filled whether or not the
/// sensor is selected; configure() keeps those of the selected sensors.
struct SimSettings {
  std::string world;             ///< .world file (required)
  SimulationOptions simulation;  ///< seed: the config's, combined with the run's in configure()
  long long lastPosition = -1;   ///< inclusive; -1: to the end of the route
  SensorSuite sensors = [] {     // lrf, rotatingLaser, omniStereo: set from the fields below
    SensorSuite s;
    // A slightly worn differential drive, so that odometry needs correcting by default.
    s.odometryErrors.scaleError = 0.01;
    s.odometryErrors.turnScaleError = 0.02;
    s.odometryErrors.headingBiasDegPerM = 0.2;
    s.odometryErrors.sigmaTranslation = 0.01;
    s.odometryErrors.sigmaHeadingDegPerSqrtM = 0.2;
    s.odometryErrors.sigmaTurnFraction = 0.01;
    return s;
  }();
  bool pictures = false;
  std::vector<std::string> sensorNames{"lrf", "omnistereo"};  ///< sim_robot's `sensors`
  LrfConfig lrf;
  RotatingLaserConfig rotatingLaser;
  OmniStereoConfig omniStereo;
};

/// The keys every simulated source declares, in the documented order.
const ParamBinding<SimSettings>& commonBinding();
/// sim_robot's `sensors` (names checked in configure()).
const ParamBinding<SimSettings>& sensorNamesBinding();
/// Each sensor's keys (lrf_*, rot_*, stereo_*).
const ParamBinding<SimSettings>& lrfBinding();
const ParamBinding<SimSettings>& rotatingLaserBinding();
const ParamBinding<SimSettings>& omniStereoBinding();

}  // namespace strata::sim_world
