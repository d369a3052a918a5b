#include <strata/errors.h>
#include <strata/params.h>

#include "text_util.h"

#include <mrpt/core/bits_math.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace strata {

const char* paramTypeName(ParamType type) {
  switch (type) {
    case ParamType::Bool:
      return "bool";
    case ParamType::Int:
      return "int";
    case ParamType::Real:
      return "real";
    case ParamType::String:
      return "string";
    case ParamType::Choice:
      return "choice";
    case ParamType::Path:
      return "path";
    case ParamType::Labels:
      return "labels";
    case ParamType::Pose2D:
      return "pose2d";
    case ParamType::Pose3D:
      return "pose3d";
    case ParamType::OutputName:
      return "output_name";
  }
  return "unknown";
}

// ---- schema -----------------------------------------------------------------------------

ParamSpec& ParamSpec::unitIs(std::string u) {
  unit = std::move(u);
  return *this;
}
ParamSpec& ParamSpec::min(double v) {
  minValue = v;
  return *this;
}
ParamSpec& ParamSpec::max(double v) {
  maxValue = v;
  return *this;
}
ParamSpec& ParamSpec::range(double lo, double hi) { return min(lo).max(hi); }
ParamSpec& ParamSpec::describe(std::string text) {
  description = std::move(text);
  return *this;
}

ParamSpec& ParamSchema::add(const std::string& name, ParamType type) {
  if (find(name)) throw Error("parameter '" + name + "' declared twice in a schema");
  specs_.push_back(ParamSpec{});
  specs_.back().name = name;
  specs_.back().type = type;
  return specs_.back();
}

ParamSpec& ParamSchema::boolean(const std::string& name, bool def) {
  auto& s = add(name, ParamType::Bool);
  s.defaultValue = def ? "true" : "false";
  return s;
}
ParamSpec& ParamSchema::integer(const std::string& name, long long def) {
  auto& s = add(name, ParamType::Int);
  s.defaultValue = std::to_string(def);
  return s;
}
ParamSpec& ParamSchema::real(const std::string& name, double def) {
  auto& s = add(name, ParamType::Real);
  s.defaultValue = formatNumber(def);
  return s;
}
ParamSpec& ParamSchema::string(const std::string& name, const std::string& def) {
  auto& s = add(name, ParamType::String);
  s.defaultValue = def;
  return s;
}
ParamSpec& ParamSchema::choice(const std::string& name, const std::string& def,
                               std::vector<std::string> choices) {
  auto& s = add(name, ParamType::Choice);
  s.defaultValue = def;
  s.choices = std::move(choices);
  return s;
}
ParamSpec& ParamSchema::path(const std::string& name, const std::string& def) {
  auto& s = add(name, ParamType::Path);
  s.defaultValue = def;
  return s;
}
ParamSpec& ParamSchema::labels(const std::string& name, const std::string& def) {
  auto& s = add(name, ParamType::Labels);
  s.defaultValue = def;
  return s;
}
ParamSpec& ParamSchema::pose2d(const std::string& name, const std::string& def) {
  auto& s = add(name, ParamType::Pose2D);
  s.defaultValue = def;
  return s;
}
ParamSpec& ParamSchema::pose3d(const std::string& name, const std::string& def) {
  auto& s = add(name, ParamType::Pose3D);
  s.defaultValue = def;
  return s;
}
ParamSpec& ParamSchema::outputName(const std::string& name, const std::string& def) {
  auto& s = add(name, ParamType::OutputName);
  s.defaultValue = def;
  return s;
}
ParamSpec& ParamSchema::required(const std::string& name, ParamType type) {
  auto& s = add(name, type);
  s.required = true;
  return s;
}

const ParamSpec* ParamSchema::find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

// ---- strict parsers -----------------------------------------------------------------------

namespace parse {

namespace {
std::string trim(const std::string& t) {
  const auto b = t.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = t.find_last_not_of(" \t\r\n");
  return t.substr(b, e - b + 1);
}
}  // namespace

std::optional<bool> boolean(const std::string& text) {
  const std::string t = trim(text);
  if (t == "true" || t == "1" || t == "yes" || t == "on") return true;
  if (t == "false" || t == "0" || t == "no" || t == "off") return false;
  return std::nullopt;
}

std::optional<long long> integer(const std::string& text) {
  const std::string t = trim(text);
  if (t.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  if (errno == ERANGE || end != t.c_str() + t.size()) return std::nullopt;
  return v;
}

std::optional<double> real(const std::string& text) {
  const std::string t = trim(text);
  if (t.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (errno == ERANGE || end != t.c_str() + t.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<std::vector<double>> reals(const std::string& text, std::size_t count) {
  std::istringstream in(text);
  std::vector<double> out;
  std::string word;
  while (in >> word) {
    auto v = real(word);
    if (!v) return std::nullopt;
    out.push_back(*v);
  }
  if (out.size() != count) return std::nullopt;
  return out;
}

std::vector<std::string> labels(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == ',' || c == ' ' || c == '\t') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

}  // namespace parse

// ---- values -------------------------------------------------------------------------------

Params::Params(std::string instance, std::map<std::string, std::string> values,
               const ParamSchema* schema, std::set<std::string> given)
    : instance_(std::move(instance)),
      values_(std::move(values)),
      schema_(schema),
      given_(std::move(given)) {}

const std::string& Params::raw(const std::string& key, ParamType expected) const {
  auto it = values_.find(key);
  if (it == values_.end())
    throw Error("[" + instance_ + "] plugin asked for undeclared parameter '" + key + "'");
  if (schema_) {
    const ParamSpec* spec = schema_->find(key);
    if (spec && spec->type != expected &&
        !(expected == ParamType::String &&
          (spec->type == ParamType::Choice || spec->type == ParamType::Path ||
           spec->type == ParamType::OutputName)))
      throw Error("[" + instance_ + "] parameter '" + key + "' is declared as " +
                  paramTypeName(spec->type) + " but read as " + paramTypeName(expected));
  }
  return it->second;
}

namespace {
[[noreturn]] void badValue(const std::string& instance, const std::string& key,
                           const std::string& value, const char* what) {
  throw ConfigError("", instance, key, "'" + value + "' is not " + what);
}
}  // namespace

bool Params::getBool(const std::string& key) const {
  const auto& v = raw(key, ParamType::Bool);
  auto b = parse::boolean(v);
  if (!b) badValue(instance_, key, v, "a boolean (true/false)");
  return *b;
}
long long Params::getInt(const std::string& key) const {
  const auto& v = raw(key, ParamType::Int);
  auto i = parse::integer(v);
  if (!i) badValue(instance_, key, v, "an integer");
  return *i;
}
double Params::getReal(const std::string& key) const {
  const auto& v = raw(key, ParamType::Real);
  auto r = parse::real(v);
  if (!r) badValue(instance_, key, v, "a finite number");
  return *r;
}
const std::string& Params::getString(const std::string& key) const {
  return raw(key, ParamType::String);
}
const std::string& Params::getPath(const std::string& key) const {
  return raw(key, ParamType::Path);
}
std::vector<std::string> Params::getLabels(const std::string& key) const {
  return parse::labels(raw(key, ParamType::Labels));
}
mrpt::poses::CPose2D Params::getPose2D(const std::string& key) const {
  const auto& v = raw(key, ParamType::Pose2D);
  auto r = parse::reals(v, 3);
  if (!r) badValue(instance_, key, v, "a 2D pose 'x y phi_deg'");
  return mrpt::poses::CPose2D((*r)[0], (*r)[1], mrpt::DEG2RAD((*r)[2]));
}
mrpt::poses::CPose3D Params::getPose3D(const std::string& key) const {
  const auto& v = raw(key, ParamType::Pose3D);
  auto r = parse::reals(v, 6);
  if (!r) badValue(instance_, key, v, "a 3D pose 'x y z yaw_deg pitch_deg roll_deg'");
  return mrpt::poses::CPose3D((*r)[0], (*r)[1], (*r)[2], mrpt::DEG2RAD((*r)[3]),
                              mrpt::DEG2RAD((*r)[4]), mrpt::DEG2RAD((*r)[5]));
}
bool Params::has(const std::string& key) const {
  auto it = values_.find(key);
  return it != values_.end() && !it->second.empty();
}

}  // namespace strata

// ---- validation ---------------------------------------------------------------------------

namespace strata {

namespace {
std::string boundsText(const ParamSpec& spec) {
  std::ostringstream s;
  s << "[" << (spec.minValue ? formatNumber(*spec.minValue) : "-inf") << ", "
    << (spec.maxValue ? formatNumber(*spec.maxValue) : "inf") << "]";
  return s.str();
}
}  // namespace

std::string checkValue(const ParamSpec& spec, const std::string& value) {
  auto outOfRange = [&](double v) {
    return (spec.minValue && v < *spec.minValue) || (spec.maxValue && v > *spec.maxValue);
  };
  const std::string unit = spec.unit.empty() ? "" : " " + spec.unit;
  switch (spec.type) {
    case ParamType::Bool:
      if (!parse::boolean(value)) return "expected true or false, got '" + value + "'";
      break;
    case ParamType::Int: {
      auto v = parse::integer(value);
      if (!v) return "expected an integer, got '" + value + "'";
      if (outOfRange(static_cast<double>(*v)))
        return value + unit + " is outside the allowed range " + boundsText(spec);
      break;
    }
    case ParamType::Real: {
      auto v = parse::real(value);
      if (!v) return "expected a finite number, got '" + value + "'";
      if (outOfRange(*v)) return value + unit + " is outside the allowed range " + boundsText(spec);
      break;
    }
    case ParamType::Choice:
      if (std::find(spec.choices.begin(), spec.choices.end(), value) == spec.choices.end()) {
        std::string list;
        for (const auto& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
        return "'" + value + "' is not one of: " + list + didYouMean(value, spec.choices);
      }
      break;
    case ParamType::Pose2D:
      if (!parse::reals(value, 3)) return "expected 'x y phi_deg' (3 numbers), got '" + value + "'";
      break;
    case ParamType::Pose3D:
      if (!parse::reals(value, 6))
        return "expected 'x y z yaw_deg pitch_deg roll_deg' (6 numbers), got '" + value + "'";
      break;
    case ParamType::OutputName:
      if (const std::string why = outputNameProblem(value); !why.empty())
        return "'" + value + "' " + why;
      break;
    case ParamType::String:
    case ParamType::Path:
    case ParamType::Labels:
      break;
  }
  return {};
}

std::string outputNameProblem(const std::string& name) {
  if (name.empty()) return "is empty: it must name a file inside the output folder";
  if (name.find('\0') != std::string::npos) return "holds a NUL byte";
  const std::filesystem::path p(name);
  if (p.is_absolute()) return "is an absolute path: it must be relative to the output folder";
  for (const auto& part : p)
    if (part == "..") return "has a '..' component: it must stay inside the output folder";
  return {};
}

Params resolveParams(const ParamSchema& schema, const std::map<std::string, std::string>& given,
                     const std::string& instance, const std::string& file,
                     const std::string& baseDir) {
  std::vector<std::string> known;
  for (const auto& s : schema.specs()) known.push_back(s.name);
  for (const auto& [key, value] : given) {
    if (key == "plugin") continue;
    if (!schema.find(key))
      throw ConfigError(file, instance, key, "unknown key" + didYouMean(key, known));
  }
  std::map<std::string, std::string> values;
  std::set<std::string> givenKeys;
  for (const auto& spec : schema.specs()) {
    auto it = given.find(spec.name);
    std::string value;
    if (it != given.end()) {
      value = it->second;
      givenKeys.insert(spec.name);
    } else if (spec.required) {
      throw ConfigError(file, instance, spec.name,
                        "required " + std::string(paramTypeName(spec.type)) + " is missing (" +
                            spec.description + ")");
    } else {
      value = spec.defaultValue.value_or("");
    }
    if (spec.required && value.empty())
      throw ConfigError(file, instance, spec.name, "required value is empty");
    if (!value.empty() || spec.type == ParamType::Bool || spec.type == ParamType::Int ||
        spec.type == ParamType::Real || spec.type == ParamType::Choice ||
        spec.type == ParamType::OutputName) {
      const std::string problem = checkValue(spec, value);
      if (!problem.empty()) throw ConfigError(file, instance, spec.name, problem);
    }
    if (spec.type == ParamType::Path && !value.empty() && !baseDir.empty()) {
      std::filesystem::path p(value);
      if (p.is_relative()) value = (std::filesystem::path(baseDir) / p).lexically_normal().string();
    }
    values[spec.name] = value;
  }
  return Params(instance, std::move(values), &schema, std::move(givenKeys));
}

}  // namespace strata
