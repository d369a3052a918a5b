/// @file params.h
/// Parameter schemas (declared once per plugin) and the validated values a plugin receives.
///
/// A plugin declares each parameter with its type, default, unit, range or choices, whether it is
/// required, and a one-line description. The host validates a config section against the schema
/// (strict parsing, ranges, choices, unknown keys with a did-you-mean) and hands the plugin a
/// `Params` holding a value for every declared key. Plugins declare their keys through a
/// `ParamBinding` (param_binding.h, which says where the defaults live).
#pragma once

#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace strata {

enum class ParamType {
  Bool,
  Int,
  Real,
  String,
  Choice,
  Path,
  Labels,
  Pose2D,
  Pose3D,
  OutputName,  ///< a file (or stem) inside the instance's output folder: outputNameProblem()
};

/// Name of a type as written in docs and `strata describe` ("real", "pose2d", ...).
const char* paramTypeName(ParamType type);

/// One declared parameter. Built fluently: `schema.real("max_range", 80).unitIs("m").min(0)`.
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::String;
  std::optional<std::string> defaultValue;  ///< textual, as it would appear in an INI file
  std::string unit;
  std::optional<double> minValue, maxValue;  ///< inclusive bounds (Int, Real)
  std::vector<std::string> choices;          ///< allowed values (Choice)
  bool required = false;
  std::string description;

  ParamSpec& unitIs(std::string u);
  ParamSpec& min(double v);
  ParamSpec& max(double v);
  ParamSpec& range(double lo, double hi);
  ParamSpec& describe(std::string text);
};

/// The ordered list of parameters of one plugin.
class ParamSchema {
 public:
  ParamSpec& boolean(const std::string& name, bool def);
  ParamSpec& integer(const std::string& name, long long def);
  ParamSpec& real(const std::string& name, double def);
  ParamSpec& string(const std::string& name, const std::string& def);
  ParamSpec& choice(const std::string& name, const std::string& def,
                    std::vector<std::string> choices);
  /// A file or folder path; relative paths are resolved against the config file's folder.
  ParamSpec& path(const std::string& name, const std::string& def);
  /// A comma- or space-separated list of sensor labels or names.
  ParamSpec& labels(const std::string& name, const std::string& def);
  /// "x y phi_deg" (metres, degrees).
  ParamSpec& pose2d(const std::string& name, const std::string& def);
  /// "x y z yaw_deg pitch_deg roll_deg" (metres, degrees).
  ParamSpec& pose3d(const std::string& name, const std::string& def);
  /// The name (or stem) of an output file, relative to the instance's output folder, that must
  /// stay inside it: not empty, not absolute, no ".." component, no NUL (outputNameProblem()).
  /// Read with Params::getString(); a config that breaks the rule is a ConfigError naming the
  /// section and key.
  ParamSpec& outputName(const std::string& name, const std::string& def);
  /// A parameter with no default that the config must give.
  ParamSpec& required(const std::string& name, ParamType type);

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(const std::string& name) const;

 private:
  ParamSpec& add(const std::string& name, ParamType type);
  std::vector<ParamSpec> specs_;
};

/// Validated parameter values of one plugin instance, one per declared key.
class Params {
 public:
  Params() = default;
  /// `given`: the keys the section itself gave (resolveParams()); the others hold defaults.
  Params(std::string instance, std::map<std::string, std::string> values, const ParamSchema* schema,
         std::set<std::string> given = {});

  bool getBool(const std::string& key) const;
  long long getInt(const std::string& key) const;
  double getReal(const std::string& key) const;
  const std::string& getString(const std::string& key) const;
  /// Absolute path (already resolved against the config folder); empty when unset.
  const std::string& getPath(const std::string& key) const;
  std::vector<std::string> getLabels(const std::string& key) const;
  mrpt::poses::CPose2D getPose2D(const std::string& key) const;
  mrpt::poses::CPose3D getPose3D(const std::string& key) const;

  /// True when the key has a non-empty value.
  bool has(const std::string& key) const;
  /// True when the config section gave the key, whatever its value (even the default's text);
  /// false when the value is the schema's default. For keys that do not apply to the
  /// configuration other keys chose: giving one is an error, not a silently unused value.
  bool given(const std::string& key) const { return given_.count(key) != 0; }
  const std::string& instance() const { return instance_; }
  const std::map<std::string, std::string>& values() const { return values_; }

 private:
  const std::string& raw(const std::string& key, ParamType expected) const;
  std::string instance_;
  std::map<std::string, std::string> values_;
  const ParamSchema* schema_ = nullptr;
  std::set<std::string> given_;
};

/// Validate the keys an instance's section gives against its schema and fill in defaults.
///
/// Unknown keys are rejected with a did-you-mean, values are parsed strictly and checked
/// against ranges and choices, required keys must be present, and relative paths are resolved
/// against `baseDir` (the config file's folder). Every error is a ConfigError naming `file`,
/// `instance` (the section) and the key.
Params resolveParams(const ParamSchema& schema, const std::map<std::string, std::string>& given,
                     const std::string& instance, const std::string& file,
                     const std::string& baseDir);

/// Check one textual value against its spec; returns an explanation of what is wrong, or "".
std::string checkValue(const ParamSpec& spec, const std::string& value);

/// Why `name` cannot name a file inside an output folder ("" when it can): it is empty, holds a
/// NUL, is absolute, or has a ".." component (it would escape the folder).
std::string outputNameProblem(const std::string& name);

/// Strict parsers shared by the validator and the typed getters. Each returns nullopt when the
/// whole text is not a valid value of the type (no trailing garbage, no NaN, no overflow).
namespace parse {
std::optional<bool> boolean(const std::string& text);
std::optional<long long> integer(const std::string& text);
std::optional<double> real(const std::string& text);
std::optional<std::vector<double>> reals(const std::string& text, std::size_t count);
std::vector<std::string> labels(const std::string& text);
}  // namespace parse

}  // namespace strata
