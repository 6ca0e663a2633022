#pragma once
/// @file Host side of the plugin ABI: finds plugin libraries (next to the executable, in
/// <exe>/../lib/zmpctl, and on ZMPCTL_PLUGIN_PATH), checks the handshake, validates
/// parameters against each plugin's JSON Schema (valijson) and creates objects that keep
/// their library loaded for as long as they live.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "zmpctl/error.hpp"

namespace zmpctl {

struct PluginInfo {
  std::filesystem::path path;
  std::string name;
  std::string kind;
  std::string version;
  std::string summary;
  nlohmann::json params_schema;
  std::vector<std::string> capabilities;
};

/// Deleter that calls the plugin's destroy and then releases the library handle (so that
/// `reset()` unloads the library, not only the PluginPtr's destructor).
struct PluginDeleter {
  using DestroyFn = void (*)(void*);
  DestroyFn destroy = nullptr;
  std::shared_ptr<void> library;  ///< keeps the shared library mapped
  template <class T>
  void operator()(T* p) noexcept {
    if (p && destroy) destroy(static_cast<void*>(p));
    library.reset();
  }
};
template <class T>
using PluginPtr = std::unique_ptr<T, PluginDeleter>;

/// Kind string that each interface is created as.
template <class T>
struct PluginKind;

class Backend;
/// What the host checks of an object right after creating it (throws PluginError): a backend's
/// describe() reports exactly the capabilities its descriptor declares.
void check_created(const PluginInfo& info, const Backend& backend);
template <class T>
void check_created(const PluginInfo& /*info*/, const T& /*object*/) {}

class PluginRegistry {
 public:
  /// Directories searched by default: $ZMPCTL_PLUGIN_PATH entries (':'-separated) first,
  /// then <exe dir>/../lib/zmpctl, then <exe dir>.
  static std::vector<std::filesystem::path> default_search_path();

  /// Scan @p dirs (not recursively) for regular files named zmpctl_*.so; files that are not
  /// valid plugins are recorded in problems() as "<path>: <reason>" (not fatal, so one
  /// broken file cannot hide the others). The first plugin of a name on the path wins.
  explicit PluginRegistry(std::vector<std::filesystem::path> dirs = default_search_path());

  /// Load one file and read its descriptor. Throws PluginError: file missing, not a shared
  /// library, missing symbol, ABI version or descriptor size mismatch, bad schema JSON.
  static PluginInfo inspect(const std::filesystem::path& file);

  const std::vector<PluginInfo>& plugins() const noexcept { return plugins_; }
  const std::vector<std::string>& problems() const noexcept { return problems_; }
  const std::vector<std::filesystem::path>& search_path() const noexcept { return dirs_; }

  /// The plugin of @p kind named @p name; throws ConfigError (with did-you-mean) naming
  /// @p file / @p pointer if there is none.
  const PluginInfo& find(const std::string& kind, const std::string& name, const std::string& file,
                         const std::string& pointer) const;

  /// Validate @p params against the plugin's schema (all issues, with JSON pointers under
  /// @p pointer) and return them with the schema's defaults filled in (fill_defaults). The
  /// schema is the only place a parameter's default is written: plugins read every key.
  static nlohmann::json validate_params(const PluginInfo& info, const nlohmann::json& params, const std::string& file,
                                        const std::string& pointer);
  /// Same, with the issues under @p params_pointer itself (where the parameter object is
  /// written, e.g. "/backends/ode": a backend's block is its parameters, no "params" key).
  static nlohmann::json validate_params_at(const PluginInfo& info, const nlohmann::json& params,
                                           const std::string& file, const std::string& params_pointer);

  /// Add every property's "default" that @p params lacks, recursively into objects that
  /// are given or defaulted and whose schema lists "properties" (not into array items).
  static void fill_defaults(const nlohmann::json& schema, nlohmann::json& params);

  /// Validate and create. Throws ConfigError for invalid parameters and PluginError when
  /// the plugin's constructor fails (its message is included).
  template <class T>
  PluginPtr<T> create(const std::string& name, const nlohmann::json& params, const std::string& file,
                      const std::string& pointer) const {
    const PluginInfo& info = find(PluginKind<T>::value, name, file, pointer);
    PluginDeleter deleter;
    void* raw = create_raw(info, params, file, pointer, deleter);
    PluginPtr<T> object(static_cast<T*>(raw), std::move(deleter));
    check_created(info, *object);
    return object;
  }

  /// Like create(), for a plugin whose parameter object is written at @p params_pointer
  /// (a backend block) rather than at @p pointer + "/params".
  template <class T>
  PluginPtr<T> create_at(const std::string& name, const nlohmann::json& params, const std::string& file,
                         const std::string& pointer, const std::string& params_pointer) const {
    const PluginInfo& info = find(PluginKind<T>::value, name, file, pointer);
    PluginDeleter deleter;
    void* raw = create_raw_at(info, params, file, params_pointer, deleter);
    return PluginPtr<T>(static_cast<T*>(raw), std::move(deleter));
  }

  /// Create from an explicit file (used by tests and by --plugin FILE).
  static void* create_raw(const PluginInfo& info, const nlohmann::json& params, const std::string& file,
                          const std::string& pointer, PluginDeleter& deleter);
  /// Same, parameters at @p params_pointer (see create_at).
  static void* create_raw_at(const PluginInfo& info, const nlohmann::json& params, const std::string& file,
                             const std::string& params_pointer, PluginDeleter& deleter);

 private:
  std::vector<std::filesystem::path> dirs_;
  std::vector<PluginInfo> plugins_;
  std::vector<std::string> problems_;
};

class StateEstimator;
class ControlLaw;
class Interpolator;
template <>
struct PluginKind<Backend> {
  static constexpr const char* value = "backend";
};
template <>
struct PluginKind<StateEstimator> {
  static constexpr const char* value = "estimator";
};
template <>
struct PluginKind<ControlLaw> {
  static constexpr const char* value = "law";
};
template <>
struct PluginKind<Interpolator> {
  static constexpr const char* value = "interpolator";
};

}  // namespace zmpctl
