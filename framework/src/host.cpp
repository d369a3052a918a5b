#include "host.h"

#include "failure.h"
#include "interrupt.h"
#include "progress.h"
#include "run_record.h"
#include "text_util.h"

#include <strata/outputs.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

namespace strata {

namespace fs = std::filesystem;

Host::Host(PipelineConfig config, HostOptions options)
    : config_(std::move(config)),
      options_(std::move(options)),
      log_(Log::Options{200, kMaxMessageBytes, !options_.quiet, stderr}) {}

Host::~Host() {
  // Instances go before the registry so that each library outlives its objects.
  instances_.clear();
}

Instance& Host::addInstance(const std::string& name, PluginKind expected,
                            const std::string& listKey) {
  const Section& section = config_.sections.at(name);
  const std::string& pluginName = section.at("plugin");
  const PluginDescriptor& d = registry_.find(pluginName);
  if (d.kind != expected)
    throw ConfigError(config_.file, name, "plugin",
                      "'" + pluginName + "' is a " + pluginKindName(d.kind) +
                          " plugin, but [pipeline] " + listKey + " needs a " +
                          pluginKindName(expected));
  auto inst = std::make_unique<Instance>();
  inst->name = name;
  inst->descriptor = &d;
  inst->params = resolveParams(d.schema, section, name, config_.file, config_.baseDir);
  inst->plugin = registry_.create(pluginName);
  inst->context.instance = name;
  inst->context.configFile = config_.file;
  inst->context.products = &products_;
  inst->context.seed = static_cast<std::uint64_t>(config_.pipeline.getInt("seed"));
  inst->context.log = Logger(&log_, name);
  instances_.push_back(std::move(inst));
  return *instances_.back();
}

void Host::prepare() {
  registry_.loadFolders(Registry::defaultSearchPath(config_.pluginPath()), /*strict=*/true);

  for (const auto& n : config_.instances("sources")) {
    Instance& i = addInstance(n, PluginKind::Sensor, "sources");
    if (!std::static_pointer_cast<Sensor>(i.plugin)->isSource())
      throw ConfigError(config_.file, n, "plugin",
                        "'" + i.descriptor->name + "' is a virtual sensor: list it in sensors");
    sources_.push_back(&i);
  }
  for (const auto& n : config_.instances("sensors")) {
    Instance& i = addInstance(n, PluginKind::Sensor, "sensors");
    if (std::static_pointer_cast<Sensor>(i.plugin)->isSource())
      throw ConfigError(config_.file, n, "plugin",
                        "'" + i.descriptor->name + "' is a source: list it in sources");
    sensors_.push_back(&i);
  }
  for (const auto& n : config_.instances("localizer"))
    localizer_ = &addInstance(n, PluginKind::Localizer, "localizer");
  for (const auto& n : config_.instances("mappers"))
    mappers_.push_back(&addInstance(n, PluginKind::Mapper, "mappers"));
  for (const auto& n : config_.instances("planners"))
    planners_.push_back(&addInstance(n, PluginKind::Planner, "planners"));

  const std::string pose = config_.pipeline.getString("pose_source");
  if (pose == "localizer" && !localizer_)
    throw ConfigError(config_.file, "pipeline", "pose_source",
                      "is 'localizer' but [pipeline] localizer is empty");

  for (auto& inst : instances_) {
    inst->plugin->attach(inst->context);
    try {
      inst->plugin->configure(inst->params);
    } catch (const ConfigError& e) {
      if (!e.file().empty()) throw;
      throw ConfigError(config_.file, e.section().empty() ? inst->name : e.section(), e.key(),
                        e.what());
    } catch (const Error&) {
      throw;
    } catch (...) {
      throw ConfigError(config_.file, inst->name, "",
                        "plugin '" + inst->descriptor->name +
                            "' rejected its configuration: " + currentFailure().message);
    }
  }
  for (auto* p : planners_)  // planners are products too (strata/planner.h)
    products_.put(plannerProductName(p->name),
                  std::shared_ptr<Planner>(p->plugin, static_cast<Planner*>(p->plugin.get())),
                  p->name);
  checkProducts();
  prepared_ = true;
}

void Host::checkProducts() const {
  struct Provider {
    ProductDecl decl;
    const Instance* by;
  };
  std::vector<Provider> provided;
  for (const auto& inst : instances_)
    for (const auto& d : inst->plugin->provides()) {
      for (const auto& p : provided)
        if (p.decl.name == d.name)
          throw ConfigError(config_.file, inst->name, "",
                            "product '" + d.name + "' is also published by [" + p.by->name + "]");
      provided.push_back({d, inst.get()});
    }
  for (const auto* p : planners_)
    provided.push_back(
        {ProductDecl::of<Planner>(plannerProductName(p->name), "strata::Planner"), p});
  std::vector<std::string> names;
  for (const auto& p : provided) names.push_back(p.decl.name);
  for (const auto& inst : instances_)
    for (const auto& need : inst->plugin->needs()) {
      auto it = std::find_if(provided.begin(), provided.end(),
                             [&](const Provider& p) { return p.decl.name == need.name; });
      if (it == provided.end()) {
        std::string available;
        for (const auto& n : names) available += (available.empty() ? "" : ", ") + n;
        throw ConfigError(
            config_.file, inst->name, "",
            "[" + inst->name + "] (" + inst->descriptor->name + ") needs product '" + need.name +
                "' which no instance publishes" + didYouMean(need.name, names) +
                "; published: " + (available.empty() ? std::string("none") : available));
      }
      if (it->decl.type != need.type)
        throw ConfigError(config_.file, inst->name, "",
                          "[" + inst->name + "] (" + inst->descriptor->name + ") needs product '" +
                              need.name + "' as " + need.typeName + ", but [" + it->by->name +
                              "] (" + it->by->descriptor->name + ") publishes it as " +
                              it->decl.typeName);
    }
}

std::string Host::prepareRunFolder() {
  // -o is the command line's (relative to the working directory); the config's key, like every
  // path in a config, is relative to the config file's folder
  std::string dir = options_.outputDir;
  if (dir.empty()) {
    fs::path p(config_.pipeline.getString("output"));
    if (p.is_relative() && !config_.baseDir.empty()) p = fs::path(config_.baseDir) / p;
    dir = p.lexically_normal().string();
  }
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw OutputError(dir, "exists and is not a folder");
    if (!fs::is_empty(dir, ec)) {
      if (!options_.overwrite)
        throw OutputError(dir,
                          "run folder exists and is not empty; choose another with -o or pass "
                          "--overwrite to replace it");
      for (const auto& entry : fs::directory_iterator(dir, ec)) fs::remove_all(entry.path(), ec);
    }
  }
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir, "cannot create the run folder: " + ec.message());
  const std::string probe = joinPath(dir, ".write-test");
  {
    std::ofstream out(probe);
    if (!out) throw OutputError(dir, "the run folder is not writable");
  }
  fs::remove(probe, ec);
  for (auto& inst : instances_) {
    inst->context.outputDir = joinPath(dir, inst->name);
    fs::create_directories(inst->context.outputDir, ec);
    if (ec) throw OutputError(inst->context.outputDir, "cannot create: " + ec.message());
  }
  return fs::absolute(dir).string();
}

bool Host::nextFrame(Frame& frame) {
  if (pending_.empty()) {
    pending_.resize(sources_.size());
    state_.assign(sources_.size(), SourceState::Empty);
  }
  // With one source the frame is read in place; with several, one pending frame per source
  // is kept and the earliest is handed out (merge by timestamp).
  if (sources_.size() == 1) {
    if (state_[0] == SourceState::Exhausted) return false;
    auto* src = static_cast<Source*>(sources_[0]->plugin.get());
    if (call(*sources_[0], "reading", [&] { return src->next(frame); })) return true;
    state_[0] = SourceState::Exhausted;
    return false;
  }
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    if (state_[i] != SourceState::Empty) continue;
    pending_[i] = Frame();
    auto* src = static_cast<Source*>(sources_[i]->plugin.get());
    const bool got = call(*sources_[i], "reading", [&] { return src->next(pending_[i]); });
    state_[i] = got ? SourceState::Pending : SourceState::Exhausted;
  }
  std::size_t best = sources_.size();
  for (std::size_t i = 0; i < sources_.size(); ++i)
    if (state_[i] == SourceState::Pending &&
        (best == sources_.size() || pending_[i].timestamp < pending_[best].timestamp))
      best = i;
  if (best == sources_.size()) return false;
  frame = std::move(pending_[best]);
  state_[best] = SourceState::Empty;
  return true;
}

void Host::localize(Frame& frame) {
  const std::string mode = config_.pipeline.getString("pose_source");
  if (usesLocalizer()) {
    auto* loc = static_cast<Localizer*>(localizer_->plugin.get());
    call(*localizer_, "processing", [&] { loc->process(frame); });
    return;
  }
  if (mode == "ground_truth" || (mode == "auto" && frame.groundTruth)) {
    frame.pose = frame.groundTruth;
  } else {
    if (frame.odometryIncrement) odometryPose_ = odometryPose_ + frame.odometryIncrement->mean;
    if (frame.odometryAbsolute && !frame.odometryIncrement) odometryPose_ = *frame.odometryAbsolute;
    frame.pose = odometryPose_;
  }
  if (frame.pose) hostTrajectory_.append({frame.index, frame.timestamp, *frame.pose, true});
}

namespace {

/// Record the exception being handled (call inside a catch block): the first failure sets the
/// exit code and status, the message lists them all, each after the step it happened in.
void recordFailure(RunOutcome& outcome, const std::string& step) {
  const Failure f = currentFailure();
  if (outcome.code == ExitCode::Ok) {
    outcome.code = f.code;
    outcome.status = f.status;
  }
  if (!outcome.message.empty()) outcome.message += "; ";
  outcome.message += step.empty() ? f.message : step + ": " + f.message;
}

}  // namespace

std::string Host::activeStep(const Frame& frame, std::size_t frames) const {
  if (!active_) return {};
  std::string s = "[" + active_->name + "] (" + active_->descriptor->name + ") " + activeStage_ +
                  " frame " + std::to_string(frames);
  // a source's record is the one it failed to read; the others name the frame's
  if (std::string(activeStage_) != "reading" && !frame.sourceRecord.empty())
    s += " (" + frame.sourceRecord + ")";
  return s;
}

void Host::runFrames(RunOutcome& outcome) {
  const std::size_t maxFrames = static_cast<std::size_t>(config_.pipeline.getInt("max_frames"));
  std::optional<std::size_t> expected;
  if (sources_.size() == 1) expected = static_cast<Source*>(sources_[0]->plugin.get())->sizeHint();
  Progress progress(options_.progress);
  std::optional<FrameLog> frameLog;
  Frame frame;
  try {
    frameLog.emplace(joinPath(outcome.runDir, "frames.csv"), instances_);
    while (maxFrames == 0 || outcome.frames < maxFrames) {
      if (interruptSignal()) break;  // at a frame boundary: nothing is cut short
      if (!nextFrame(frame)) break;
      frame.index = outcome.frames;
      for (auto* s : sensors_) {
        auto* vs = static_cast<VirtualSensor*>(s->plugin.get());
        call(*s, "processing", [&] { vs->process(frame); });
      }
      if (frame.groundTruth)
        groundTruth_.push_back({toSeconds(frame.timestamp), *frame.groundTruth});
      localize(frame);
      const Trajectory& traj = trajectory();
      for (auto* m : mappers_) {
        auto* mapper = static_cast<Mapper*>(m->plugin.get());
        call(*m, "processing", [&] { mapper->process(frame, traj); });
      }
      active_ = nullptr;
      ++outcome.frames;  // every stage saw it, whether or not its frames.csv line gets written
      frameLog->add(frame, instances_);
      if (options_.onFrame) options_.onFrame(frame, outcome.frames);
      std::optional<double> fraction;
      if (expected && *expected > 0)
        fraction = double(outcome.frames) / *expected;
      else if (sources_.size() == 1)
        fraction = static_cast<Source*>(sources_[0]->plugin.get())->progress();
      progress.update(outcome.frames, fraction);
      frame = Frame();
    }
  } catch (...) {
    // Stop reading, but keep and save what was built from the frames before the failure.
    recordFailure(outcome, activeStep(frame, outcome.frames));
  }
  active_ = nullptr;
  progress.finish(outcome.frames);
  try {
    if (frameLog) frameLog->close();
  } catch (...) {
    recordFailure(outcome, "");
  }
}

void Host::noticeInterrupt(RunRecord& record, RunOutcome& outcome, const char* when) {
  const int signal = interruptSignal();
  if (!signal || outcome.signal) return;
  outcome.signal = signal;
  const std::string text = std::string("interrupted by ") + interruptSignalName(signal) + when +
                           " (" + std::to_string(outcome.frames) + " frames processed)";
  if (outcome.code == ExitCode::Ok) {
    outcome.code = ExitCode::Interrupted;
    outcome.status = statusName(ExitCode::Interrupted);
    outcome.message = text;
  } else {
    outcome.message += "; " + text;
  }
  try {
    record.checkpoint(outcome);
  } catch (...) {
    recordFailure(outcome, "");
  }
}

void Host::finishPlugins(RunRecord& record, RunOutcome& outcome) {
  // Each step runs even when an earlier one failed, so every plugin saves what it has. A signal
  // that arrives meanwhile is written to run.json before the next step (a second one ends the
  // process at once).
  auto step = [&](const std::string& what, const std::function<void()>& fn) {
    noticeInterrupt(record, outcome, " while finalising");
    try {
      fn();
    } catch (...) {
      recordFailure(outcome, what);
    }
  };
  if (localizer_)
    step("[" + localizer_->name + "] finalize", [&] { localizer_->plugin->finalize(); });
  for (auto* m : mappers_)
    step("[" + m->name + "] finalize", [&] {
      auto* mapper = static_cast<Mapper*>(m->plugin.get());
      mapper->trajectoryFinal(trajectory());
      mapper->finalize();
    });
  for (auto* s : sources_) step("[" + s->name + "] finalize", [&] { s->plugin->finalize(); });
  for (auto* s : sensors_) step("[" + s->name + "] finalize", [&] { s->plugin->finalize(); });
  for (auto* p : planners_)
    step("[" + p->name + "] plan", [&] {
      auto* planner = static_cast<Planner*>(p->plugin.get());
      planner->finalize();
      PlanResult result =
          p->timer.time([&] { return planner->plan(planner->configuredRequest()); });
      record.addPlan(p->name, result);
    });
  for (auto& inst : instances_) step("[" + inst->name + "] save", [&] { inst->plugin->save(); });
  step("trajectory.tum", [&] { trajectory().saveTum(joinPath(outcome.runDir, "trajectory.tum")); });
  noticeInterrupt(record, outcome, " while finalising");
}

RunOutcome Host::run() {
  if (!prepared_) throw Error("Host::run() called before prepare()");
  RunRecord record(config_, resolvedConfig(), &log_);
  RunOutcome outcome;
  outcome.runDir = prepareRunFolder();
  record.begin(outcome.runDir);

  runFrames(outcome);
  // How the frames ended goes to run.json before finalising: it is what stays when a second
  // signal (or anything else) ends the process during finalisation.
  noticeInterrupt(record, outcome, "");
  if (!outcome.signal) {
    try {
      record.checkpoint(outcome);
    } catch (...) {
      recordFailure(outcome, "");
    }
  }
  finishPlugins(record, outcome);
  try {
    record.finish(outcome, instances_, trajectory(), groundTruth_);
  } catch (...) {
    // run.json keeps its last version (the checkpoint); the command reports the failure
    recordFailure(outcome, "");
  }
  return outcome;
}

bool Host::usesLocalizer() const {
  const std::string mode = config_.pipeline.getString("pose_source");
  return localizer_ && (mode == "auto" || mode == "localizer");
}

const Trajectory& Host::trajectory() const {
  return usesLocalizer() ? static_cast<Localizer*>(localizer_->plugin.get())->trajectory()
                         : hostTrajectory_;
}

std::string Host::resolvedConfig() const {
  std::ostringstream out;
  out << "; resolved by strata " << sdkVersion() << " from " << config_.file << "\n";
  out << formatSection("pipeline", pipelineSchema(), config_.pipeline.values()) << "\n";
  for (const auto& inst : instances_) {
    std::map<std::string, std::string> values = inst->params.values();
    out << formatSection(inst->name, inst->descriptor->schema, values,
                         "plugin = " + inst->descriptor->name, inst->plugin->unusedKeys())
        << "\n";
  }
  return out.str();
}

}  // namespace strata
