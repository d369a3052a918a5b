#include "plugin.h"

#include "random.h"
#include "render.h"
#include "sim_params.h"
#include "world_parser.h"

#include <strata/errors.h>
#include <strata/outputs.h>
#include <strata/registry.h>

#include <chrono>
#include <filesystem>

namespace strata::sim_world {

namespace {

void checkLabel(const std::string& v, const std::string& section, const std::string& key,
                const Context& ctx) {
  if (v.empty() || v.find_first_of(" \t,;#") != std::string::npos)
    throw ConfigError(ctx.configFile, section, key,
                      "a sensor label must be a non-empty word without spaces, got '" + v + "'");
}

}  // namespace

void SimSourceBase::configure(const Params& p) {
  const Context& ctx = context();
  const std::string& section = p.instance();
  SimSettings set = binding().read(p);
  worldPath_ = set.world;
  std::error_code ec;
  if (!std::filesystem::exists(worldPath_, ec))
    throw ConfigError(ctx.configFile, section, "world", "no such file: " + worldPath_);
  World world = loadWorld(worldPath_);  // DataError naming file, line and field

  SimulationOptions& so = set.simulation;
  so.seed = mixSeed(ctx.seed, so.seed);
  if (const long long last = set.lastPosition; last >= 0) {
    if (static_cast<std::size_t>(last) < so.first)
      throw ConfigError(
          ctx.configFile, section, "last_position",
          std::to_string(last) + " is before first_position = " + std::to_string(so.first));
    so.last = static_cast<std::size_t>(last);
  }
  if (!world.route(so.route)) {
    std::string names;
    for (const auto& r : world.routes) names += (names.empty() ? "" : ", ") + r.name;
    throw ConfigError(ctx.configFile, section, "route",
                      "world '" + worldPath_ + "' has no route '" + so.route + "'" +
                          (names.empty() ? " (it has none)" : " (routes: " + names + ")"));
  }

  SensorSuite& suite = set.sensors;
  checkLabel(suite.groundTruthLabel, section, "ground_truth_label", ctx);

  const unsigned sensors = selectedSensors(set.sensorNames, section);
  std::vector<std::pair<std::string, std::string>> labels;  // (label, key)
  if (sensors & kLrf) {
    const LrfConfig& c = set.lrf;
    checkLabel(c.label, section, "lrf_label", ctx);
    if (c.minRange >= c.maxRange)
      throw ConfigError(ctx.configFile, section, "lrf_min_range", "must be below lrf_max_range");
    labels.emplace_back(c.label, "lrf_label");
    suite.lrf = c;
  }
  if (sensors & kRotating) {
    const RotatingLaserConfig& c = set.rotatingLaser;
    checkLabel(c.label, section, "rot_label", ctx);
    if (c.elevationMaxDeg <= c.elevationMinDeg)
      throw ConfigError(ctx.configFile, section, "rot_elevation_max",
                        "must be above rot_elevation_min");
    if (c.minRange >= c.maxRange)
      throw ConfigError(ctx.configFile, section, "rot_min_range", "must be below rot_max_range");
    if (c.maxRange > 65535 * c.rangeUnits)
      throw ConfigError(ctx.configFile, section, "rot_max_range",
                        "exceeds what the 16-bit range image holds (65535 * rot_range_units = " +
                            std::to_string(65535 * c.rangeUnits) + " m); raise rot_range_units");
    const double cols = 360.0 / c.azimuthStepDeg;
    if (std::abs(cols - std::round(cols)) > 1e-6)
      throw ConfigError(ctx.configFile, section, "rot_azimuth_step", "must divide 360 deg");
    const double rows = (c.elevationMaxDeg - c.elevationMinDeg) / c.elevationStepDeg;
    if (std::abs(rows - std::round(rows)) > 1e-6)
      throw ConfigError(ctx.configFile, section, "rot_elevation_step",
                        "must divide the vertical opening rot_elevation_max - rot_elevation_min");
    labels.emplace_back(c.label, "rot_label");
    suite.rotatingLaser = c;
  }
  if (sensors & kStereo) {
    const OmniStereoConfig& c = set.omniStereo;
    checkLabel(c.label, section, "stereo_label", ctx);
    labels.emplace_back(c.label, "stereo_label");
    suite.omniStereo = c;
  }
  labels.emplace_back(suite.groundTruthLabel, "ground_truth_label");
  for (std::size_t i = 0; i < labels.size(); ++i)
    for (std::size_t j = i + 1; j < labels.size(); ++j)
      if (labels[i].first == labels[j].first)
        throw ConfigError(ctx.configFile, section, labels[j].second,
                          "'" + labels[j].first + "' is also the label of " + labels[i].second +
                              ": observations are routed by label, so labels must differ");
  pictures_ = set.pictures;

  scene_ = std::make_shared<const Scene>(std::move(world));
  // The world for other plugins (e.g. to check a planned path against the true 3D geometry).
  if (ctx.products)
    ctx.products->put<World>(ctx.instance + ".world", std::make_shared<World>(scene_->world()),
                             ctx.instance);
  try {
    sim_ = std::make_unique<RobotSimulator>(scene_, std::move(suite), so);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(ctx.configFile, section, "first_position", e.what());
  }
}

bool SimSourceBase::next(Frame& frame) {
  SimFrame f;
  const auto t0 = std::chrono::steady_clock::now();
  if (!sim_->next(f)) return false;
  simSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  frame.timestamp = f.timestamp;
  frame.sourceRecord = worldPath_ + "#" + std::to_string(f.position);
  frame.observations = f.observations;
  frame.actions = f.actions;
  frame.odometryIncrement = f.odometryIncrement;
  frame.odometryAbsolute = f.odometryAbsolute;
  if (sim_->sensors().groundTruth) frame.groundTruth = f.truePose;
  for (auto& l : f.labels) {
    l.frame = frames_;  // the source's frame number (the host's index when it is the only source)
    labels_.push_back(std::move(l));
  }
  truth_.emplace_back(f.timestamp, f.truePose);
  if (pictures_ && !firstFrame_) firstFrame_ = f;
  ++frames_;
  return true;
}

std::optional<std::size_t> SimSourceBase::sizeHint() const { return sim_->size(); }

std::optional<double> SimSourceBase::progress() const {
  return sim_->size() ? static_cast<double>(sim_->produced()) / sim_->size() : 1.0;
}

std::vector<ProductDecl> SimSourceBase::provides() const {
  return {ProductDecl::of<World>(context().instance + ".world", "sim_world::World")};
}

void SimSourceBase::save() {
  const std::string& dir = context().outputDir;
  if (sim_->sensors().lrf || sim_->sensors().rotatingLaser)
    writeRayLabels(joinPath(dir, "ray_labels.bin"), labels_);
  Trajectory truth;
  for (std::size_t i = 0; i < truth_.size(); ++i)
    truth.append({i, truth_[i].first, truth_[i].second, true});
  truth.saveTum(joinPath(dir, "ground_truth.tum"));
  if (const auto& st = sim_->sensors().omniStereo)
    writeTextFile(joinPath(dir, st->label + "_camera.json"), rigJson(st->rig, st->label));
  if (pictures_) {
    TopDownOptions top;
    for (const auto& p : scene_->world().primitives)
      if (p.cls == kCeiling) top.cutHeight = 2.0;  // indoors: below door lintels
    savePng(renderTopDown(*scene_, top), joinPath(dir, "world_top.png"));
    if (firstFrame_) {
      const auto& sensors = sim_->sensors();
      const auto labelOf = [&](const std::string& l) -> const LabelImage* {
        for (const auto& li : labels_)
          if (li.frame == 0 && li.sensorLabel == l) return &li;
        return nullptr;
      };
      for (const auto& o : firstFrame_->observations) {
        if (auto s = std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(o))
          savePng(renderScan(*scene_, firstFrame_->truePose, *s, labelOf(s->sensorLabel)),
                  joinPath(dir, s->sensorLabel + "_frame0.png"));
        if (auto s = std::dynamic_pointer_cast<mrpt::obs::CObservation3DRangeScan>(o))
          savePng(renderRangeImage(*s, labelOf(s->sensorLabel)),
                  joinPath(dir, s->sensorLabel + "_frame0.png"));
      }
      if (sensors.omniStereo) {
        const StereoPair pair = simulateOmniStereo(*scene_, firstFrame_->truePose,
                                                   *sensors.omniStereo, 0, firstFrame_->timestamp);
        savePng(renderPanoramaPair(pair, sensors.omniStereo->rig),
                joinPath(dir, sensors.omniStereo->label + "_frame0.png"));
      }
    }
  }
}

Report SimSourceBase::report() const {
  Report r;
  r.numbers["frames"] = static_cast<double>(frames_);
  r.numbers["route_positions"] = static_cast<double>(sim_->positions().size());
  r.numbers["primitives"] = static_cast<double>(scene_->primitives().size());
  r.numbers["bvh_nodes"] = static_cast<double>(scene_->bvh().nodes().size());
  r.numbers["simulation_seconds"] = simSeconds_;
  if (frames_) r.numbers["simulation_ms_per_frame"] = 1000.0 * simSeconds_ / frames_;
  r.texts["world"] = worldPath_;
  r.texts["world_name"] = scene_->world().name;
  return r;
}

namespace {
ParamSchema schemaOf(const ParamBinding<SimSettings>& binding) {
  ParamSchema s;
  binding.declare(s);
  return s;
}
}  // namespace

const ParamBinding<SimSettings>& SimRobotSource::settings() {
  static const auto b = ParamBinding<SimSettings>()
                            .append(commonBinding())
                            .append(sensorNamesBinding())
                            .append(lrfBinding())
                            .append(rotatingLaserBinding())
                            .append(omniStereoBinding());
  return b;
}
ParamSchema SimRobotSource::schema() { return schemaOf(settings()); }

unsigned SimRobotSource::selectedSensors(const std::vector<std::string>& names,
                                         const std::string& section) const {
  unsigned bits = 0;
  for (const auto& name : names) {
    if (name == "lrf")
      bits |= kLrf;
    else if (name == "rotating_laser")
      bits |= kRotating;
    else if (name == "omnistereo")
      bits |= kStereo;
    else if (name != "none")
      throw ConfigError(
          context().configFile, section, "sensors",
          "unknown sensor '" + name + "' (expected lrf, rotating_laser, omnistereo or none)");
  }
  return bits;
}

const ParamBinding<SimSettings>& SimLrfSource::settings() {
  static const auto b = ParamBinding<SimSettings>().append(commonBinding()).append(lrfBinding());
  return b;
}
ParamSchema SimLrfSource::schema() { return schemaOf(settings()); }

const ParamBinding<SimSettings>& SimRotatingLaserSource::settings() {
  static const auto b =
      ParamBinding<SimSettings>().append(commonBinding()).append(rotatingLaserBinding());
  return b;
}
ParamSchema SimRotatingLaserSource::schema() { return schemaOf(settings()); }

const ParamBinding<SimSettings>& SimOmniStereoSource::settings() {
  static const auto b =
      ParamBinding<SimSettings>().append(commonBinding()).append(omniStereoBinding());
  return b;
}
ParamSchema SimOmniStereoSource::schema() { return schemaOf(settings()); }

}  // namespace strata::sim_world

STRATA_EXPORT_PLUGINS(
    strata::pluginEntry<strata::sim_world::SimRobotSource>(
        "sim_robot", "1.0.0",
        "Simulated robot on a .world route: any of LRF, rotating laser, omnistereo per frame, "
        "with odometry and ground truth"),
    strata::pluginEntry<strata::sim_world::SimLrfSource>(
        "sim_lrf", "1.0.0",
        "Simulated 2D laser range finder (CObservation2DRangeScan) on a .world route"),
    strata::pluginEntry<strata::sim_world::SimRotatingLaserSource>(
        "sim_rotating_laser", "1.0.0",
        "Simulated rotating 2D laser: organised 3D range images (CObservation3DRangeScan)"),
    strata::pluginEntry<strata::sim_world::SimOmniStereoSource>(
        "sim_omnistereo", "1.0.0",
        "Simulated omnidirectional stereo: panoramic pairs (CObservationStereoImages)"))
