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
template <class T> struct PluginKind;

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
  const PluginInfo& find(const std::string& kind, const std::string& name,
                         const std::string& file, const std::string& pointer) const;

  /// Validate @p params against the plugin's schema (all issues, with JSON pointers under
  /// @p pointer) and return them with top-level schema defaults filled in.
  static nlohmann::json validate_params(const PluginInfo& info, const nlohmann::json& params,
                                        const std::string& file, const std::string& pointer);

  /// Validate and create. Throws ConfigError for invalid parameters and PluginError when
  /// the plugin's constructor fails (its message is included).
  template <class T>
  PluginPtr<T> create(const std::string& name, const nlohmann::json& params,
                      const std::string& file, const std::string& pointer) const {
    const PluginInfo& info = find(PluginKind<T>::value, name, file, pointer);
    PluginDeleter deleter;
    void* raw = create_raw(info, params, file, pointer, deleter);
    PluginPtr<T> object(static_cast<T*>(raw), std::move(deleter));
    check_created(info, *object);
    return object;
  }

  /// Create from an explicit file (used by tests and by --plugin FILE).
  static void* create_raw(const PluginInfo& info, const nlohmann::json& params,
                          const std::string& file, const std::string& pointer,
                          PluginDeleter& deleter);

 private:
  std::vector<std::filesystem::path> dirs_;
  std::vector<PluginInfo> plugins_;
  std::vector<std::string> problems_;
};

class StateEstimator;
class ControlLaw;
class Interpolator;
template <> struct PluginKind<Backend> { static constexpr const char* value = "backend"; };
template <> struct PluginKind<StateEstimator> { static constexpr const char* value = "estimator"; };
template <> struct PluginKind<ControlLaw> { static constexpr const char* value = "law"; };
template <> struct PluginKind<Interpolator> { static constexpr const char* value = "interpolator"; };

}  // namespace zmpctl
