// Loading a pipeline config: MRPT INI file + command-line overrides -> sections and the
// validated [pipeline] section. Instance sections are validated later against plugin schemas.
#pragma once

#include <strata/params.h>

#include <map>
#include <string>
#include <vector>

namespace strata {

using Section = std::map<std::string, std::string>;

/// A `--set section.key=value` override.
struct Override {
  std::string section, key, value;
};

/// Parse "section.key=value"; ConfigError("--set", ...) when malformed.
Override parseOverride(const std::string& text);

/// Why `name` cannot name an instance ("" when it can). Instance names are the sections'
/// names and their folders in the run folder: ASCII letters, digits, '_', '-' and '.', not
/// starting with '.' or '-' (so none escapes the run folder: no '/', no "..", no NUL).
std::string instanceNameProblem(const std::string& name);

/// The schema of the [pipeline] section (documented like a plugin's).
const ParamSchema& pipelineSchema();

struct PipelineConfig {
  std::string file;     ///< the config file as given
  std::string baseDir;  ///< its folder (relative paths in plugin parameters resolve here)
  std::map<std::string, Section> sections;  ///< every section, overrides applied
  std::vector<std::string> sectionOrder;    ///< as in the file, then sections added by --set
  Params pipeline;                          ///< the validated [pipeline] section

  /// Instance names listed under [pipeline] for one kind key ("sources", "mappers", ...).
  std::vector<std::string> instances(const std::string& kindKey) const;
  /// [pipeline] plugin_path's folders, relative ones resolved against the config's folder.
  std::vector<std::string> pluginPath() const;
};

/// Read `path` with mrpt::config::CConfigFile (so @define, ${VAR} and $env{} work), apply the
/// overrides and validate [pipeline]. ConfigError naming file, section and key on any problem.
PipelineConfig loadPipelineConfig(const std::string& path, const std::vector<Override>& overrides);

/// Validate sections built in code (e.g. by `strata simulate`); `file` names them in messages
/// and `baseDir` resolves relative paths.
PipelineConfig buildPipelineConfig(std::string file, std::string baseDir,
                                   std::map<std::string, Section> sections,
                                   std::vector<std::string> order,
                                   const std::vector<Override>& overrides);

/// One INI section with a comment line per key (type, unit, range, description). The keys in
/// `unused` are left out, named in one comment line instead (Plugin::unusedKeys()).
std::string formatSection(const std::string& name, const ParamSchema& schema,
                          const std::map<std::string, std::string>& values,
                          const std::string& header = {},
                          const std::vector<std::string>& unused = {});

}  // namespace strata
