/// @file plugin.h
/// The base of every plugin and the lifecycle the host enforces:
/// construct -> configure(params, context) -> work (per frame) -> finalize -> save(outputs).
#pragma once

#include <strata/log.h>
#include <strata/params.h>
#include <strata/products.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace strata {

enum class PluginKind { Sensor, Mapper, Localizer, Planner };

/// "sensor", "mapper", "localizer", "planner".
const char* pluginKindName(PluginKind kind);

/// Numbers and short texts a plugin reports for run.json (metrics, counts, figures).
struct Report {
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> texts;
};

/// What the host gives a plugin instance for its whole life.
struct Context {
  std::string instance;    ///< the config section naming this instance
  std::string configFile;  ///< the config file the instance comes from (for messages)
  std::string outputDir;   ///< this instance's run subfolder (exists before save())
  Products* products = nullptr;
  std::uint64_t seed = 0;  ///< the run's seed (`[pipeline] seed`), for deterministic plugins
  /// Messages for the user while the plugin works, with the instance name (log.h): to stderr
  /// and run.json's "log". Warnings that an output is degraded go here, not into report().
  Logger log;
};

/// Base class of the four plugin kinds. Non-copyable; the host owns instances.
class Plugin {
 public:
  Plugin() = default;
  Plugin(const Plugin&) = delete;
  Plugin& operator=(const Plugin&) = delete;
  virtual ~Plugin();

  virtual PluginKind kind() const = 0;

  /// Called by the host before configure(); the context outlives the plugin.
  void attach(Context& c) { context_ = &c; }

  /// Receive the validated parameters. Throw ConfigError for combinations the schema cannot
  /// express (an empty file or section is filled in by the host).
  virtual void configure(const Params& params) = 0;

  /// Keys of the schema that this configured instance does not use (a planner's cost keys when
  /// it plans on a published cost grid), known right after configure(). The run folder's
  /// config.ini leaves them out, so it shows only what applies and runs again.
  virtual std::vector<std::string> unusedKeys() const { return {}; }

  /// Products this instance publishes and needs, known right after configure().
  virtual std::vector<ProductDecl> provides() const { return {}; }
  virtual std::vector<ProductDecl> needs() const { return {}; }

  /// Called once after the last frame: complete the work (global optimisation, planning input).
  virtual void finalize() {}

  /// Write products into `context.outputDir` (atomically: see outputs.h).
  virtual void save() {}

  /// Figures for run.json (called after save()).
  virtual Report report() const { return {}; }

 protected:
  /// The context given by attach(); valid for the plugin's life.
  Context& context() const;

 private:
  Context* context_ = nullptr;
};

}  // namespace strata
