/// @file param_binding.h
/// Parameters declared once, bound to the member of a settings struct they fill.
///
/// A `ParamBinding<T>` lists the keys of a parameter group, each with the member of `T` it
/// fills, its unit, range and description. `declare()` writes the schema and `read()` fills a `T`
/// from validated `Params`. Defaults live in the settings struct, never in the binding or the
/// schema text: the default of each key is the member's value in `T{}` (its initializer, or that
/// of the member struct it belongs to), which `declare()` writes into the schema as text:
///
/// ```cpp
/// const strata::ParamBinding<CostParams>& costBinding() {
///   static const auto b = strata::ParamBinding<CostParams>()
///       .real("robot_radius", &CostParams::robotRadius).unitIs("m").range(0, 100)
///       .describe("safe zone radius")
///       .choice("unknown", &CostParams::unknown,
///               {{"lethal", UnknownPolicy::Lethal}, {"avoid", UnknownPolicy::Avoid}})
///       .angle("node_angle", &CostParams::nodeAngle);  // degrees in the INI, radians in T
///   return b;
/// }
/// // schema():    costBinding().declare(schema);
/// // configure(): cost_ = costBinding().read(params);  then the cross-key checks
/// ```
///
/// A number or pose key may show its default as the docs have always written it
/// (`.defaultText("0.20 0 0.35 0 0 0")` where the formatter writes `0.2 0 0.35 0 0 0`): the text
/// must read as the member's value in `T{}`, which `declare()` checks, so the two cannot drift.
///
/// The member's type decides the parameter's: binding a `double` as an integer, or an `int` as
/// a real, does not compile. Integer members of any width are filled with a range check (a value
/// the member cannot hold is a ConfigError naming the key). A choice maps names to enum values
/// by a table, checked when the schema is built: duplicate names, or a default value of `T{}`
/// that the table does not name, are errors then, never a silent default at read time.
/// `group()` nests the binding of a member struct; its defaults come from the enclosing
/// `T{}` (the same struct type may be bound twice with different keys and defaults).
///
/// Errors in a binding itself (a programming error of the plugin) are `strata::Error`s thrown by
/// `declare()`, which every plugin runs when its schema is built (`strata describe`, tests).
#pragma once

#include <strata/errors.h>
#include <strata/params.h>

#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace strata {

namespace detail {
/// A default as ParamSchema::real() writes it (shortest text up to 12 significant digits).
std::string formatParamReal(double value);
/// A float default to 7 significant digits (the digits a float holds: 0.1f is "0.1").
std::string formatParamFloat(float value);
/// "x y phi_deg" / "x y z yaw_deg pitch_deg roll_deg", each number as formatParamReal().
std::string formatParamPose(const mrpt::poses::CPose2D& pose);
std::string formatParamPose(const mrpt::poses::CPose3D& pose);
/// A pose text ("x y phi_deg", "x y z yaw pitch roll") read as Params::getPose2D()/getPose3D()
/// read it and written as formatParamPose() writes it; nullopt when it is not a pose.
std::optional<std::string> canonicalPose2D(const std::string& text);
std::optional<std::string> canonicalPose3D(const std::string& text);
/// Degrees <-> radians, the conversions Params::getPose2D() uses.
double degreesToRadians(double degrees);
double radiansToDegrees(double radians);
/// The error of a binding that cannot be declared: names the key.
[[noreturn]] void throwBindingError(const std::string& key, const std::string& what);
/// The ConfigError of a value a member cannot hold.
[[noreturn]] void throwNarrowingError(const Params& params, const std::string& key, long long value,
                                      long double lowest, long double highest);

/// The member types a choice fills: an enum, an integer or bool, or an std::optional of one.
template <class V>
struct isChoiceValue : std::bool_constant<std::is_enum_v<V> || std::is_integral_v<V>> {};
template <class V>
struct isChoiceValue<std::optional<V>> : isChoiceValue<V> {};

/// True when `value` lies within the range of `Int` (signed or unsigned, any width).
template <class Int>
bool fitsIn(long long value) {
  if constexpr (std::is_signed_v<Int>) {
    return value >= static_cast<long long>(std::numeric_limits<Int>::lowest()) &&
           value <= static_cast<long long>(std::numeric_limits<Int>::max());
  } else {
    return value >= 0 && static_cast<unsigned long long>(value) <=
                             static_cast<unsigned long long>(std::numeric_limits<Int>::max());
  }
}
}  // namespace detail

template <class T>
class ParamBinding {
 public:
  static_assert(std::is_default_constructible_v<T>, "T{} holds the defaults");

  /// A choice's names and the enum values they stand for, in the order the docs list them.
  template <class Enum>
  using Choices = std::vector<std::pair<std::string, Enum>>;

  ParamBinding& boolean(const std::string& key, bool T::*member) {
    return add(
        key, ParamType::Bool,
        [member](const T& t) { return std::string(t.*member ? "true" : "false"); },
        [member, key](const Params& p, T& t) { t.*member = p.getBool(key); });
  }

  /// Any integral member but bool (int, unsigned, std::size_t, std::uint32_t, ...).
  template <class Int>
  ParamBinding& integer(const std::string& key, Int T::*member) {
    static_assert(std::is_integral_v<Int> && !std::is_same_v<Int, bool>,
                  "integer() binds an integral member (a bool is bound with boolean())");
    add(
        key, ParamType::Int,
        [member, key](const T& t) {
          const Int v = t.*member;
          if constexpr (!std::is_signed_v<Int>)
            if (static_cast<unsigned long long>(v) >
                static_cast<unsigned long long>(std::numeric_limits<long long>::max()))
              detail::throwBindingError(key, "the default does not fit in a long long");
          return std::to_string(static_cast<long long>(v));
        },
        [member, key](const Params& p, T& t) {
          const long long v = p.getInt(key);
          if (!detail::fitsIn<Int>(v))
            detail::throwNarrowingError(p, key, v, std::numeric_limits<Int>::lowest(),
                                        std::numeric_limits<Int>::max());
          t.*member = static_cast<Int>(v);
        });
    entries_.back().check = [key](const ParamSpec& s) {
      const long double lowest = std::numeric_limits<Int>::lowest();
      const long double highest = std::numeric_limits<Int>::max();
      if ((s.minValue && (*s.minValue < lowest || *s.minValue > highest)) ||
          (s.maxValue && (*s.maxValue < lowest || *s.maxValue > highest)))
        detail::throwBindingError(key, "its range does not fit in the member's integer type");
    };
    return *this;
  }

  /// A double or float member.
  template <class Real>
  ParamBinding& real(const std::string& key, Real T::*member) {
    static_assert(std::is_same_v<Real, double> || std::is_same_v<Real, float>,
                  "real() binds a double or float member");
    return add(
        key, ParamType::Real,
        [member](const T& t) {
          if constexpr (std::is_same_v<Real, float>) return detail::formatParamFloat(t.*member);
          return detail::formatParamReal(t.*member);
        },
        [member, key](const Params& p, T& t) { t.*member = static_cast<Real>(p.getReal(key)); },
        [](const std::string& text) -> std::optional<std::string> {
          const auto v = parse::real(text);
          if (!v) return std::nullopt;
          if constexpr (std::is_same_v<Real, float>)
            return detail::formatParamFloat(static_cast<float>(*v));
          return detail::formatParamReal(*v);
        });
  }

  /// A real key filling what a member pointer cannot name (an array element, several members):
  /// `get(const T&) -> double` gives the default from T{}, `set(T&, double)` stores a value.
  template <class Get, class Set>
  ParamBinding& real(const std::string& key, Get get, Set set) {
    static_assert(
        std::is_invocable_r_v<double, Get, const T&> && std::is_invocable_v<Set, T&, double>,
        "real(key, get, set): get(const T&) -> double, set(T&, double)");
    return add(
        key, ParamType::Real, [get](const T& t) { return detail::formatParamReal(get(t)); },
        [set, key](const Params& p, T& t) { set(t, p.getReal(key)); });
  }

  /// A real key filling element `index` of an array member (std::array<double, N> or
  /// double[N]): one key per layer bound, say.
  template <class Array>
  ParamBinding& realAt(const std::string& key, Array T::*member, std::size_t index) {
    static_assert(std::is_same_v<std::decay_t<decltype((std::declval<T&>().*member)[0])>, double>,
                  "realAt() binds an element of an array of doubles");
    return real(
        key, [member, index](const T& t) { return (t.*member)[index]; },
        [member, index](T& t, double v) { (t.*member)[index] = v; });
  }

  /// An angle: degrees in the INI (and the docs' default), radians in the member. Declare the
  /// unit ("deg", "deg/m") with unitIs(); the range is in degrees.
  ParamBinding& angle(const std::string& key, double T::*member) {
    return add(
        key, ParamType::Real,
        [member](const T& t) {
          return detail::formatParamReal(detail::radiansToDegrees(t.*member));
        },
        [member, key](const Params& p, T& t) {
          t.*member = detail::degreesToRadians(p.getReal(key));
        });
  }

  ParamBinding& string(const std::string& key, std::string T::*member) {
    return text(key, ParamType::String, member);
  }
  /// A path, resolved against the config file's folder by the host (Params::getPath()).
  ParamBinding& path(const std::string& key, std::string T::*member) {
    return text(key, ParamType::Path, member);
  }
  /// An output file name inside the instance's folder (ParamSchema::outputName()).
  ParamBinding& outputName(const std::string& key, std::string T::*member) {
    return text(key, ParamType::OutputName, member);
  }
  /// Sensor labels; the default is the member's labels joined by ", ".
  ParamBinding& labels(const std::string& key, std::vector<std::string> T::*member) {
    return add(
        key, ParamType::Labels,
        [member](const T& t) {
          std::string joined;
          for (const auto& l : t.*member) joined += (joined.empty() ? "" : ", ") + l;
          return joined;
        },
        [member, key](const Params& p, T& t) { t.*member = p.getLabels(key); });
  }
  ParamBinding& pose2d(const std::string& key, mrpt::poses::CPose2D T::*member) {
    return add(
        key, ParamType::Pose2D, [member](const T& t) { return detail::formatParamPose(t.*member); },
        [member, key](const Params& p, T& t) { t.*member = p.getPose2D(key); },
        [](const std::string& text) { return detail::canonicalPose2D(text); });
  }
  ParamBinding& pose3d(const std::string& key, mrpt::poses::CPose3D T::*member) {
    return add(
        key, ParamType::Pose3D, [member](const T& t) { return detail::formatParamPose(t.*member); },
        [member, key](const Params& p, T& t) { t.*member = p.getPose3D(key); },
        [](const std::string& text) { return detail::canonicalPose3D(text); });
  }

  /// An optional pose: empty in the INI (and by default when T{} holds none) leaves it unset.
  ParamBinding& pose2d(const std::string& key, std::optional<mrpt::poses::CPose2D> T::*member) {
    return optionalPose(key, ParamType::Pose2D, member,
                        [](const Params& p, const std::string& k) { return p.getPose2D(k); });
  }
  ParamBinding& pose3d(const std::string& key, std::optional<mrpt::poses::CPose3D> T::*member) {
    return optionalPose(key, ParamType::Pose3D, member,
                        [](const Params& p, const std::string& k) { return p.getPose3D(k); });
  }

  /// A choice filling an enum (or integer, or bool) member through `table` (names in
  /// documentation order), e.g. {{"16", 16}, {"32", 32}} for a size from a fixed set. An
  /// std::optional of one takes a name for "none" too: {{"auto", std::nullopt}, {"pcd", Pcd}}.
  template <class Enum>
  ParamBinding& choice(const std::string& key, Enum T::*member, Choices<Enum> table) {
    static_assert(detail::isChoiceValue<Enum>::value,
                  "choice() binds an enum, integer or bool member (or an std::optional of one) "
                  "through its table");
    auto names = std::make_shared<const Choices<Enum>>(std::move(table));
    add(
        key, ParamType::Choice,
        [member, names, key](const T& t) {
          for (const auto& [name, value] : *names)
            if (value == t.*member) return name;
          detail::throwBindingError(key,
                                    "the default value of its member has no name in the table");
        },
        [member, names, key](const Params& p, T& t) {
          const std::string& given = p.getString(key);
          for (const auto& [name, value] : *names)
            if (name == given) {
              t.*member = value;
              return;
            }
          detail::throwBindingError(key, "'" + given + "' has no enum value");
        });
    for (const auto& entry : *names) entries_.back().spec.choices.push_back(entry.first);
    entries_.back().check = [key](const ParamSpec& s) {
      if (s.choices.empty()) detail::throwBindingError(key, "its table of choices is empty");
      for (std::size_t i = 0; i < s.choices.size(); ++i)
        for (std::size_t j = i + 1; j < s.choices.size(); ++j)
          if (s.choices[i] == s.choices[j])
            detail::throwBindingError(key, "the choice '" + s.choices[i] + "' is listed twice");
    };
    return *this;
  }

  /// The keys of `sub`, filling the member struct `member` (defaults from `T{}.*member`).
  template <class Sub>
  ParamBinding& group(Sub T::*member, const ParamBinding<Sub>& sub) {
    for (const auto& e : sub.entries_) {
      Entry nested;
      nested.spec = e.spec;
      nested.defaultText = [member, f = e.defaultText](const T& t) { return f(t.*member); };
      nested.read = [member, f = e.read](const Params& p, T& t) { f(p, t.*member); };
      nested.check = e.check;
      nested.canonical = e.canonical;
      nested.shownDefault = e.shownDefault;
      entries_.push_back(std::move(nested));
    }
    return *this;
  }

  /// The keys of another binding of the same struct (to compose groups in a given key order).
  ParamBinding& append(const ParamBinding& other) {
    entries_.insert(entries_.end(), other.entries_.begin(), other.entries_.end());
    return *this;
  }

  // Attributes of the key added last.
  ParamBinding& unitIs(std::string unit) {
    last().unitIs(std::move(unit));
    return *this;
  }
  ParamBinding& min(double v) {
    last().min(v);
    return *this;
  }
  ParamBinding& max(double v) {
    last().max(v);
    return *this;
  }
  ParamBinding& range(double lo, double hi) {
    last().range(lo, hi);
    return *this;
  }
  ParamBinding& describe(std::string text) {
    last().describe(std::move(text));
    return *this;
  }
  /// Show the default of a real or pose key as `text` (e.g. "0 0 1.10 0 0 0", the digits the
  /// docs have always shown) instead of the formatter's text. `declare()` refuses a text that
  /// does not read as the member's value in T{}, and the attribute on any other kind of key.
  ParamBinding& defaultText(std::string text) {
    if (entries_.empty()) detail::throwBindingError("", "an attribute was given before any key");
    entries_.back().shownDefault = std::move(text);
    return *this;
  }
  /// The config must give this key (no default; the member's value in T{} is not used).
  ParamBinding& required() {
    last().required = true;
    return *this;
  }

  /// Append every key to `schema`, in binding order, with its default from `T{}`. Throws
  /// strata::Error for a binding that is wrong (see the file comment) or a key declared twice.
  void declare(ParamSchema& schema) const {
    // On the heap: GCC 12 warns of a maybe-uninitialized vector in MRPT option structs
    // value-initialized on the stack (-Wmaybe-uninitialized, a false positive).
    const auto defaults = std::make_unique<const T>();
    for (const auto& e : entries_) {
      ParamSpec spec = e.spec;
      if (e.check) e.check(spec);
      if (!spec.required) spec.defaultValue = shownDefault(e, *defaults);
      // The schema appends a key by its type (refusing a name declared twice); the binding's
      // spec then replaces the new entry whole.
      schema.required(spec.name, spec.type) = std::move(spec);
    }
  }

  /// A `T` with every bound member filled from `params` (validated against a schema this
  /// binding declared); members not bound keep their `T{}` values.
  T read(const Params& params) const {
    T t{};
    readInto(params, t);
    return t;
  }
  /// Fill the bound members of `t` from `params`.
  void readInto(const Params& params, T& t) const {
    for (const auto& e : entries_) e.read(params, t);
  }

  /// The bound keys, in order.
  std::vector<std::string> keys() const {
    std::vector<std::string> k;
    for (const auto& e : entries_) k.push_back(e.spec.name);
    return k;
  }

 private:
  template <class>
  friend class ParamBinding;

  struct Entry {
    ParamSpec spec;  ///< everything but the default
    std::function<std::string(const T&)> defaultText;
    std::function<void(const Params&, T&)> read;
    std::function<void(const ParamSpec&)> check;  ///< schema-time check of the binding
    /// A value's text as defaultText() writes it (nullopt: not a value); unset for kinds of key
    /// whose default cannot be given as text.
    std::function<std::optional<std::string>(const std::string&)> canonical;
    std::optional<std::string> shownDefault;  ///< defaultText()'s text
  };

  template <class DefaultText, class Read>
  ParamBinding& add(const std::string& key, ParamType type, DefaultText defaultText, Read read,
                    std::function<std::optional<std::string>(const std::string&)> canonical = {}) {
    Entry e;
    e.spec.name = key;
    e.spec.type = type;
    e.defaultText = std::move(defaultText);
    e.read = std::move(read);
    e.canonical = std::move(canonical);
    entries_.push_back(std::move(e));
    return *this;
  }
  // The default the schema shows: defaultText()'s text once it is checked, else the formatter's.
  static std::string shownDefault(const Entry& e, const T& defaults) {
    const std::string formatted = e.defaultText(defaults);
    if (!e.shownDefault) return formatted;
    if (!e.canonical)
      detail::throwBindingError(e.spec.name, "defaultText() is for real and pose keys");
    if (e.canonical(*e.shownDefault) != formatted)
      detail::throwBindingError(e.spec.name, "defaultText '" + *e.shownDefault +
                                                 "' does not read as the member's default '" +
                                                 formatted + "'");
    return *e.shownDefault;
  }
  ParamBinding& text(const std::string& key, ParamType type, std::string T::*member) {
    return add(
        key, type, [member](const T& t) { return t.*member; },
        [member, key, type](const Params& p, T& t) {
          t.*member = type == ParamType::Path ? p.getPath(key) : p.getString(key);
        });
  }
  template <class Pose, class Get>
  ParamBinding& optionalPose(const std::string& key, ParamType type, std::optional<Pose> T::*member,
                             Get get) {
    return add(
        key, type,
        [member](const T& t) {
          return t.*member ? detail::formatParamPose(*(t.*member)) : std::string();
        },
        [member, key, get](const Params& p, T& t) {
          if (p.has(key))
            t.*member = get(p, key);
          else
            (t.*member).reset();
        });
  }
  ParamSpec& last() {
    if (entries_.empty()) detail::throwBindingError("", "an attribute was given before any key");
    return entries_.back().spec;
  }

  std::vector<Entry> entries_;
};

}  // namespace strata
