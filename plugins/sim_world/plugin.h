/// @file plugin.h
/// The simulator's Source plugins: `sim_robot` (one frame per acquisition position with any
/// subset of the sensors), and `sim_lrf`, `sim_rotating_laser`, `sim_omnistereo` (one sensor
/// each). All log odometry and ground truth unless switched off, write the ray label side file,
/// the ground-truth TUM file and the stereo camera model in save(), and publish the world as
/// the product `<instance>.world` (sim_world::World).
#pragma once

#include "robot_simulator.h"
#include "sim_params.h"

#include <strata/params.h>
#include <strata/sensor.h>

#include <memory>
#include <vector>

namespace strata::sim_world {

class SimSourceBase : public Source {
 public:
  void configure(const Params& params) override;
  bool next(Frame& frame) override;
  std::optional<std::size_t> sizeHint() const override;
  std::optional<double> progress() const override;
  std::vector<ProductDecl> provides() const override;
  void save() override;
  Report report() const override;

  const RobotSimulator& simulator() const { return *sim_; }

 protected:
  enum Sensor : unsigned { kLrf = 1, kRotating = 2, kStereo = 4 };
  /// Sensors this plugin may simulate (the bit set) and those switched on by its params.
  virtual unsigned availableSensors() const = 0;
  /// The sensors switched on by the settings' `sensors` names (ConfigError naming `section`).
  virtual unsigned selectedSensors(const std::vector<std::string>& /*names*/,
                                   const std::string& /*section*/) const {
    return availableSensors();
  }
  /// The plugin's keys (its schema() declares them, configure() reads them).
  virtual const ParamBinding<SimSettings>& binding() const = 0;

 private:
  std::string worldPath_;
  std::unique_ptr<RobotSimulator> sim_;
  std::shared_ptr<const Scene> scene_;
  std::vector<LabelImage> labels_;
  std::vector<std::pair<mrpt::Clock::time_point, mrpt::poses::CPose3D>> truth_;
  std::optional<SimFrame> firstFrame_;
  bool pictures_ = false;
  std::size_t frames_ = 0;
  double simSeconds_ = 0;
};

class SimRobotSource : public SimSourceBase {
 public:
  static ParamSchema schema();
  static const ParamBinding<SimSettings>& settings();

 protected:
  const ParamBinding<SimSettings>& binding() const override { return settings(); }
  unsigned availableSensors() const override { return kLrf | kRotating | kStereo; }
  unsigned selectedSensors(const std::vector<std::string>& names,
                           const std::string& section) const override;
};

class SimLrfSource : public SimSourceBase {
 public:
  static ParamSchema schema();
  static const ParamBinding<SimSettings>& settings();

 protected:
  const ParamBinding<SimSettings>& binding() const override { return settings(); }
  unsigned availableSensors() const override { return kLrf; }
};

class SimRotatingLaserSource : public SimSourceBase {
 public:
  static ParamSchema schema();
  static const ParamBinding<SimSettings>& settings();

 protected:
  const ParamBinding<SimSettings>& binding() const override { return settings(); }
  unsigned availableSensors() const override { return kRotating; }
};

class SimOmniStereoSource : public SimSourceBase {
 public:
  static ParamSchema schema();
  static const ParamBinding<SimSettings>& settings();

 protected:
  const ParamBinding<SimSettings>& binding() const override { return settings(); }
  unsigned availableSensors() const override { return kStereo; }
};

}  // namespace strata::sim_world
