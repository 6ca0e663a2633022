#pragma once
/// @file The plugin ABI. A plugin library exports exactly these extern "C" symbols:
///
///   std::uint32_t                      zmpctl_plugin_abi_version(void);
///   const zmpctl_plugin_descriptor*    zmpctl_plugin_describe(void);
///   void* zmpctl_plugin_create(const char* params_json, char* error, std::size_t error_size);
///   void  zmpctl_plugin_destroy(void* object);
///
/// The host (core, Boost.DLL) checks the ABI version and the descriptor size before it uses
/// anything else, validates the parameters against `params_schema` (JSON Schema, draft 7),
/// then calls create. `create` returns a pointer to the interface of its kind (Backend,
/// StateEstimator, ControlLaw, Interpolator) or nullptr with a message in @p error (a
/// constructor that throws is reported this way). Plugins include no Boost headers.
///
/// Write a plugin with ZMPCTL_PLUGIN(Interface, Type, descriptor): Type must have a
/// constructor taking `const nlohmann::json& params`.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>

namespace zmpctl {
/// Bumped whenever an interface header or the descriptor layout changes.
inline constexpr std::uint32_t kPluginAbiVersion = 5;  // 2: Backend::fault_message; 3: BackendInfo cells/mass/CoM/counters; 4: State::cop_static_m; 5: Backend::activate, non-virtual plugin bases (law/estimator/interpolator do_*)
}  // namespace zmpctl

extern "C" {
struct zmpctl_plugin_descriptor {
  std::uint32_t abi_version;      ///< must equal zmpctl::kPluginAbiVersion
  std::uint32_t descriptor_size;  ///< sizeof(zmpctl_plugin_descriptor) as compiled
  const char* name;               ///< unique plugin name, e.g. "cop_balance"
  const char* kind;               ///< "backend" | "estimator" | "law" | "interpolator"
  const char* version;            ///< semantic version of the plugin
  const char* summary;            ///< one line, for `zmpctl plugins`
  const char* params_schema;      ///< JSON Schema of the params object
  const char* capabilities;       ///< JSON array of strings
};
}

#define ZMPCTL_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

/// Define the four ABI symbols for @p Type implementing @p Interface.
#define ZMPCTL_PLUGIN(Interface, Type, descriptor_expr)                                       \
  ZMPCTL_PLUGIN_EXPORT std::uint32_t zmpctl_plugin_abi_version(void) {                         \
    return ::zmpctl::kPluginAbiVersion;                                                        \
  }                                                                                            \
  ZMPCTL_PLUGIN_EXPORT const zmpctl_plugin_descriptor* zmpctl_plugin_describe(void) {          \
    static const zmpctl_plugin_descriptor d = descriptor_expr;                                 \
    return &d;                                                                                 \
  }                                                                                            \
  ZMPCTL_PLUGIN_EXPORT void* zmpctl_plugin_create(const char* params_json, char* error,       \
                                                  std::size_t error_size) {                    \
    try {                                                                                      \
      Interface* object = new Type(nlohmann::json::parse(params_json));                        \
      return static_cast<void*>(object);                                                       \
    } catch (const std::exception& e) {                                                        \
      if (error && error_size > 0) {                                                           \
        std::strncpy(error, e.what(), error_size - 1);                                         \
        error[error_size - 1] = '\0';                                                          \
      }                                                                                        \
    } catch (...) {                                                                            \
      if (error && error_size > 0) std::strncpy(error, "unknown exception", error_size - 1);   \
    }                                                                                          \
    return nullptr;                                                                            \
  }                                                                                            \
  ZMPCTL_PLUGIN_EXPORT void zmpctl_plugin_destroy(void* object) {                              \
    delete static_cast<Interface*>(object);                                                    \
  }
