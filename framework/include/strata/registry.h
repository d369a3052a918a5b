/// @file registry.h
/// The C entry point every plugin library exports, and the host's registry of loaded plugins.
///
/// A library exports exactly one symbol, `strata_manifest`, returning a `StrataManifest` that
/// the host checks (ABI version, MRPT version, struct sizes) before calling any factory. Nothing
/// is registered from static initialisers. Write it with STRATA_EXPORT_PLUGINS:
///
/// @code
///   STRATA_EXPORT_PLUGINS(
///       strata::pluginEntry<MySource>("my_source", "1.0.0", "Reads my sensor's logs"))
/// @endcode
#pragma once

#include <strata/errors.h>
#include <strata/localizer.h>
#include <strata/mapper.h>
#include <strata/params.h>
#include <strata/planner.h>
#include <strata/plugin.h>
#include <strata/sensor.h>
#include <strata/version.h>

#include <mrpt/version.h>

#include <cstdint>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

/// Bumped on any change of the manifest layout or of the SDK's class layouts.
#define STRATA_ABI_VERSION 3u

extern "C" {

/// One plugin in a library. Function pointers never let an exception through.
struct StrataPluginInfo {
  std::uint32_t structSize;  ///< sizeof(StrataPluginInfo)
  const char* name;
  int kind;  ///< strata::PluginKind
  const char* version;
  const char* summary;
  /// Fill `schema`; returns 0, or 1 with a message in `error`.
  int (*describe)(strata::ParamSchema* schema, char* error, std::size_t errorSize);
  /// Create an instance; returns nullptr with a message in `error` on failure.
  strata::Plugin* (*create)(char* error, std::size_t errorSize);
};

struct StrataManifest {
  std::uint32_t abiVersion;   ///< STRATA_ABI_VERSION the library was built with
  std::uint32_t structSize;   ///< sizeof(StrataManifest)
  std::uint32_t mrptVersion;  ///< MRPT_VERSION the library was built with (e.g. 0x258)
  const char* strataVersion;  ///< SDK version string the library was built with
  std::uint32_t pluginCount;
  const StrataPluginInfo* plugins;
};

typedef const StrataManifest* (*StrataManifestFn)();
}

namespace strata {

/// Version of the SDK and host ("0.1.0").
const char* sdkVersion();

namespace detail {
inline void copyError(const char* what, char* error, std::size_t size) {
  if (size == 0) return;
  std::strncpy(error, what, size - 1);
  error[size - 1] = '\0';
}
template <class T>
int describeTrampoline(ParamSchema* schema, char* error, std::size_t size) {
  try {
    *schema = T::schema();
    return 0;
  } catch (const std::exception& e) {
    copyError(e.what(), error, size);
  } catch (...) {
    copyError("unknown exception", error, size);
  }
  return 1;
}
template <class T>
Plugin* createTrampoline(char* error, std::size_t size) {
  try {
    return new T();
  } catch (const std::exception& e) {
    copyError(e.what(), error, size);
  } catch (...) {
    copyError("unknown exception", error, size);
  }
  return nullptr;
}
template <class T>
constexpr PluginKind kindOf() {
  static_assert(std::is_base_of_v<Sensor, T> || std::is_base_of_v<Mapper, T> ||
                    std::is_base_of_v<Localizer, T> || std::is_base_of_v<Planner, T>,
                "a plugin derives from Sensor, Mapper, Localizer or Planner");
  if constexpr (std::is_base_of_v<Sensor, T>) return PluginKind::Sensor;
  if constexpr (std::is_base_of_v<Mapper, T>) return PluginKind::Mapper;
  if constexpr (std::is_base_of_v<Localizer, T>) return PluginKind::Localizer;
  return PluginKind::Planner;
}
}  // namespace detail

/// The manifest row of plugin class T (which has a static `ParamSchema schema()`).
template <class T>
StrataPluginInfo pluginEntry(const char* name, const char* version, const char* summary) {
  return StrataPluginInfo{sizeof(StrataPluginInfo),
                          name,
                          static_cast<int>(detail::kindOf<T>()),
                          version,
                          summary,
                          &detail::describeTrampoline<T>,
                          &detail::createTrampoline<T>};
}

/// A plugin known to the host: where it comes from and how to make one.
struct PluginDescriptor {
  std::string name, version, summary, library;
  PluginKind kind = PluginKind::Sensor;
  ParamSchema schema;
  const StrataPluginInfo* info = nullptr;
  std::shared_ptr<void> libraryHandle;  ///< keeps the library loaded while anything uses it
};

/// A created plugin instance that keeps its library loaded for as long as it lives.
using PluginPtr = std::shared_ptr<Plugin>;

/// A folder plugins are loaded from, and what declared it.
struct PluginFolder {
  std::string path;    ///< absolute, canonical where it exists
  std::string origin;  ///< "host", "STRATA_PLUGIN_PATH" or "[pipeline] plugin_path"
};

/// The plugins found on the search path. Libraries are loaded only from the declared folders
/// (searchFolders()); a config names plugins, never library files.
class Registry {
 public:
  /// The host's own plugin folder: `<exe>/../lib/strata/plugins` when it exists (build tree or
  /// install), else the install prefix's `lib/strata/plugins`.
  static std::vector<std::string> builtinFolders();
  /// Folders searched, in order: builtinFolders(), STRATA_PLUGIN_PATH, then `extra`.
  static std::vector<std::string> defaultSearchPath(const std::vector<std::string>& extra = {});
  /// defaultSearchPath() with the origin of each folder (`extra` comes from a config's
  /// [pipeline] plugin_path); a folder named twice is listed once, where it first appears.
  static std::vector<PluginFolder> searchFolders(const std::vector<std::string>& extra = {});

  /// Load every `libstrata_*.so` (or `*.so` named on the path) in `folders`. A broken library is
  /// a PluginLoadError naming it; with `strict == false` it is recorded in `problems()` instead.
  void loadFolders(const std::vector<std::string>& folders, bool strict);
  /// Load one library file; throws PluginLoadError.
  void loadLibrary(const std::string& path);

  /// The descriptor of `name`; PluginLoadError listing the folders searched and the nearest
  /// names when unknown.
  const PluginDescriptor& find(const std::string& name) const;
  PluginPtr create(const std::string& name) const;

  const std::vector<PluginDescriptor>& plugins() const { return plugins_; }
  const std::vector<std::string>& searchedFolders() const { return folders_; }
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<PluginDescriptor> plugins_;
  std::vector<std::string> folders_;
  std::vector<std::string> problems_;
};

}  // namespace strata

/// Define the library's `strata_manifest` entry point from a list of pluginEntry<T>(...) rows.
#define STRATA_EXPORT_PLUGINS(...)                                                            \
  extern "C" __attribute__((visibility("default"))) const StrataManifest* strata_manifest() { \
    static const StrataPluginInfo rows[] = {__VA_ARGS__};                                     \
    static const StrataManifest manifest{                                                     \
        STRATA_ABI_VERSION,        sizeof(StrataManifest),         MRPT_VERSION,              \
        STRATA_SDK_VERSION_STRING, sizeof(rows) / sizeof(rows[0]), rows};                     \
    return &manifest;                                                                         \
  }
