#include "config.h"

#include "text_util.h"

#include <strata/errors.h>

#include <mrpt/config/CConfigFile.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

namespace strata {

namespace fs = std::filesystem;

Override parseOverride(const std::string& text) {
  const auto eq = text.find('=');
  const auto dot = text.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 || dot + 1 == eq)
    throw ConfigError("--set", "", "", "'" + text + "' is not of the form section.key=value");
  return Override{text.substr(0, dot), text.substr(dot + 1, eq - dot - 1), text.substr(eq + 1)};
}

const ParamSchema& pipelineSchema() {
  static const ParamSchema schema = [] {
    ParamSchema s;
    s.labels("sources", "").describe("source sensor instances (sections), read in timestamp order");
    s.labels("sensors", "").describe("virtual sensor instances, applied to each frame in order");
    s.string("localizer", "").describe("localizer instance (empty: poses from pose_source)");
    s.labels("mappers", "").describe("mapper instances, fed each localized frame in order");
    s.labels("planners", "").describe("planner instances, run after the mappers finalize");
    s.string("output", "runs/run")
        .describe(
            "run folder (relative to the config file's folder); -o (relative to the working "
            "directory) overrides it");
    s.labels("plugin_path", "").describe("extra folders searched for plugin libraries (last)");
    s.integer("seed", 1).min(0).describe("seed handed to every plugin, for determinism");
    s.choice("pose_source", "auto", {"auto", "localizer", "ground_truth", "odometry"})
        .describe(
            "where mapper poses come from; auto = localizer, else ground truth, else odometry");
    s.integer("max_frames", 0).min(0).describe("stop after this many frames (0 = all)");
    return s;
  }();
  return schema;
}

std::vector<std::string> PipelineConfig::instances(const std::string& kindKey) const {
  if (kindKey == "localizer") {
    const auto& l = pipeline.getString("localizer");
    return l.empty() ? std::vector<std::string>{} : std::vector<std::string>{l};
  }
  return pipeline.getLabels(kindKey);
}

std::vector<std::string> PipelineConfig::pluginPath() const {
  std::vector<std::string> out;
  for (const auto& p : pipeline.getLabels("plugin_path")) {
    const fs::path folder(p);
    out.push_back(folder.is_relative() ? (fs::path(baseDir) / folder).string() : p);
  }
  return out;
}

namespace {

// MRPT keeps everything after '=' (trimmed); drop a trailing "// comment" or " ; comment".
std::string stripComment(std::string v) {
  for (const char* marker : {" //", "\t//", " ;", "\t;", " #", "\t#"}) {
    const auto p = v.find(marker);
    if (p != std::string::npos) v.erase(p);
  }
  if (v.rfind("//", 0) == 0) v.clear();
  const auto e = v.find_last_not_of(" \t\r");
  return e == std::string::npos ? std::string() : v.substr(0, e + 1);
}

}  // namespace

std::string instanceNameProblem(const std::string& name) {
  // The name becomes the instance's folder in the run folder (and a frames.csv column): plain
  // ASCII keeps it inside the run folder, valid in every file name and free of CSV quoting.
  if (name.empty()) return "is empty";
  auto plain = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
  };
  if (!std::all_of(name.begin(), name.end(), plain) || name[0] == '.' || name[0] == '-')
    return "must be letters, digits, '_', '-' and '.' (not first): it names the instance's "
           "folder in the run folder";
  return {};
}

PipelineConfig loadPipelineConfig(const std::string& path, const std::vector<Override>& overrides) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw ConfigError(path, "", "", fs::exists(path, ec) ? "not a regular file" : "no such file");
  std::map<std::string, Section> sections;
  std::vector<std::string> order;
  try {
    mrpt::config::CConfigFile ini(path);
    std::vector<std::string> names;
    ini.getAllSections(names);
    for (const auto& s : names) {
      if (s.empty()) continue;
      std::vector<std::string> keys;
      ini.getAllKeys(s, keys);
      Section& out = sections[s];
      order.push_back(s);
      for (const auto& k : keys) out[k] = stripComment(ini.read_string(s, k, ""));
    }
  } catch (const std::exception& e) {
    throw ConfigError(path, "", "", std::string("cannot read the config: ") + e.what());
  }
  return buildPipelineConfig(path, fs::absolute(path, ec).parent_path().string(),
                             std::move(sections), std::move(order), overrides);
}

PipelineConfig buildPipelineConfig(std::string file, std::string baseDir,
                                   std::map<std::string, Section> sections,
                                   std::vector<std::string> order,
                                   const std::vector<Override>& overrides) {
  PipelineConfig cfg;
  cfg.file = std::move(file);
  cfg.baseDir = std::move(baseDir);
  cfg.sections = std::move(sections);
  cfg.sectionOrder = std::move(order);
  const std::string& path = cfg.file;

  for (const auto& o : overrides) {
    if (!cfg.sections.count(o.section)) cfg.sectionOrder.push_back(o.section);
    cfg.sections[o.section][o.key] = o.value;
  }

  if (!cfg.sections.count("pipeline"))
    throw ConfigError(path, "pipeline", "",
                      "missing section: a pipeline config names its instances in [pipeline]");
  cfg.pipeline = resolveParams(pipelineSchema(), cfg.sections["pipeline"], "pipeline", path, "");

  // Every listed instance must have a section with a plugin key; every section must be used.
  std::vector<std::string> listed;
  for (const char* key : {"sources", "sensors", "localizer", "mappers", "planners"}) {
    for (const auto& name : cfg.instances(key)) {
      if (const std::string why = instanceNameProblem(name); !why.empty())
        throw ConfigError(path, "pipeline", key, "instance name '" + name + "' " + why);
      if (std::find(listed.begin(), listed.end(), name) != listed.end())
        throw ConfigError(path, "pipeline", key, "instance '" + name + "' is listed twice");
      listed.push_back(name);
      if (!cfg.sections.count(name))
        throw ConfigError(path, "pipeline", key,
                          "lists '" + name + "' but there is no [" + name + "] section" +
                              didYouMean(name, cfg.sectionOrder));
      if (cfg.sections[name]["plugin"].empty())
        throw ConfigError(path, name, "plugin", "missing: each instance names its plugin");
    }
  }
  if (cfg.instances("sources").empty())
    throw ConfigError(path, "pipeline", "sources", "at least one source is needed");
  for (const auto& s : cfg.sectionOrder) {
    if (s == "pipeline") continue;
    if (std::find(listed.begin(), listed.end(), s) == listed.end())
      throw ConfigError(path, s, "",
                        "section is not listed in [pipeline] (sources, sensors, localizer, "
                        "mappers or planners)" +
                            didYouMean(s, listed));
  }
  return cfg;
}

std::string formatSection(const std::string& name, const ParamSchema& schema,
                          const std::map<std::string, std::string>& values,
                          const std::string& header, const std::vector<std::string>& unused) {
  std::ostringstream out;
  out << "[" << name << "]\n";
  if (!header.empty()) out << header << "\n";
  if (!unused.empty()) {
    out << "; not used by this configuration (left out):";
    for (const auto& key : unused) out << " " << key;
    out << "\n";
  }
  for (const auto& spec : schema.specs()) {
    if (std::find(unused.begin(), unused.end(), spec.name) != unused.end()) continue;
    out << "; " << spec.description << " (" << paramTypeName(spec.type);
    if (!spec.unit.empty()) out << ", " << spec.unit;
    if (spec.minValue || spec.maxValue) {
      out << ", range ";
      out << (spec.minValue ? formatNumber(*spec.minValue) : std::string("-inf")) << ".."
          << (spec.maxValue ? formatNumber(*spec.maxValue) : std::string("inf"));
    }
    if (!spec.choices.empty()) {
      out << ", one of";
      for (const auto& c : spec.choices) out << " " << c;
    }
    if (spec.required) out << ", required";
    out << ")\n";
    auto it = values.find(spec.name);
    const std::string v =
        it != values.end() ? it->second : spec.defaultValue.value_or(std::string());
    out << spec.name << " = " << v << "\n";
  }
  return out.str();
}

}  // namespace strata
