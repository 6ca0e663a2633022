#pragma once
/// @file The plugin ABI. A plugin library exports exactly these extern "C" symbols:
///
///   std::uint32_t                        zmpctl_plugin_abi_version(void);
///   const zmpctl_plugin_abi_info*        zmpctl_plugin_abi(void);
///   const zmpctl_plugin_descriptor*      zmpctl_plugin_describe(void);
///   void* zmpctl_plugin_create(const char* params_json, char* error, std::size_t error_size);
///   void  zmpctl_plugin_destroy(void* object);
///
/// The boundary passes C++ objects (the interfaces' virtual calls, std::string and std::vector
/// inside BackendInfo), so everything that must match between host and plugin is in
/// zmpctl_plugin_abi_info, filled by this header, never by hand: the SDK version, the SDK's
/// interface hash (zmpctl/version.hpp: changes with any SDK header), the compiler and standard
/// library ABI tag, and the size and alignment of every type that crosses. The host reads
/// zmpctl_plugin_abi_version() first (the layout of the two structs below), then the ABI info,
/// and refuses any mismatch with a message naming both sides; only then does it read the
/// descriptor, validate the parameters against `params_schema` (JSON Schema, draft 7) and call
/// create. `create` returns a pointer to the interface of its kind (Backend, StateEstimator,
/// ControlLaw, Interpolator) or nullptr with a message in @p error (a constructor that throws
/// is reported this way). Plugins include no Boost headers.
///
/// Write a plugin with ZMPCTL_PLUGIN(Interface, Type, descriptor): Type must have a
/// constructor taking `const nlohmann::json& params`. Build it with zmpctl_add_plugin() (CMake),
/// whose KIND is checked here against Interface.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <type_traits>

#include "zmpctl/backend.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/estimator.hpp"
#include "zmpctl/interpolator.hpp"
#include "zmpctl/law.hpp"
#include "zmpctl/version.hpp"

namespace zmpctl {
/// Layout version of zmpctl_plugin_abi_info and zmpctl_plugin_descriptor (the handshake itself).
/// Interface changes are caught by the interface hash, not by this number.
inline constexpr std::uint32_t kPluginAbiVersion = 5;  // 5: zmpctl_plugin_abi (SDK, hash, tag, sizes)
}  // namespace zmpctl

extern "C" {
/// Size and alignment of one type that crosses the boundary, as the plugin was compiled.
struct zmpctl_plugin_type_size {
  const char* name;
  std::uint32_t size;
  std::uint32_t align;
};

/// What must match between host and plugin (filled by zmpctl::plugin_abi_info()).
struct zmpctl_plugin_abi_info {
  std::uint32_t info_size;               ///< sizeof(zmpctl_plugin_abi_info) as compiled
  std::uint32_t sdk_major;               ///< zmpctl::kSdkVersionMajor: must equal the host's
  std::uint32_t sdk_minor;               ///< zmpctl::kSdkVersionMinor: must not exceed the host's
  const char* interface_hash;            ///< zmpctl::kSdkInterfaceHash: must equal the host's
  const char* abi_tag;                   ///< compiler and C++ library ABI: must equal the host's
  std::uint32_t type_count;              ///< entries in @c types
  const zmpctl_plugin_type_size* types;  ///< every crossing type, same order in host and plugin
};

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

namespace zmpctl {

#define ZMPCTL_DETAIL_STR2(x) #x
#define ZMPCTL_DETAIL_STR(x) ZMPCTL_DETAIL_STR2(x)

/// The compiler and C++ standard library ABI this translation unit is compiled for.
inline constexpr const char* kPluginAbiTag =
#if defined(_LIBCPP_VERSION)
    "libc++ abi " ZMPCTL_DETAIL_STR(_LIBCPP_ABI_VERSION)
#elif defined(__GLIBCXX__)
    "libstdc++ cxx11abi=" ZMPCTL_DETAIL_STR(_GLIBCXX_USE_CXX11_ABI)
#else
    "unknown C++ library"
#endif
#if defined(__GXX_ABI_VERSION)
        " itanium " ZMPCTL_DETAIL_STR(__GXX_ABI_VERSION)
#endif
#if defined(_GLIBCXX_DEBUG)
            " debug-containers"
#endif
#if defined(__x86_64__)
            " x86_64"
#elif defined(__aarch64__)
        " aarch64"
#endif
    ;

#define ZMPCTL_DETAIL_TYPE(T) \
  zmpctl_plugin_type_size { #T, sizeof(T), alignof(T) }
/// Every type that crosses the boundary by value or by reference, in a fixed order.
inline constexpr zmpctl_plugin_type_size kPluginCrossingTypes[] = {
    ZMPCTL_DETAIL_TYPE(RobotModel),     ZMPCTL_DETAIL_TYPE(Environment),     ZMPCTL_DETAIL_TYPE(SetupContext),
    ZMPCTL_DETAIL_TYPE(SensorFrame),    ZMPCTL_DETAIL_TYPE(State),           ZMPCTL_DETAIL_TYPE(RefSample),
    ZMPCTL_DETAIL_TYPE(JointTorques),   ZMPCTL_DETAIL_TYPE(ActuatorCommand), ZMPCTL_DETAIL_TYPE(ContactRequest),
    ZMPCTL_DETAIL_TYPE(InitialState),   ZMPCTL_DETAIL_TYPE(LinkPoses),       ZMPCTL_DETAIL_TYPE(BackendInfo),
    ZMPCTL_DETAIL_TYPE(Status),         ZMPCTL_DETAIL_TYPE(ConfigIssue),     ZMPCTL_DETAIL_TYPE(ControlLaw),
    ZMPCTL_DETAIL_TYPE(StateEstimator), ZMPCTL_DETAIL_TYPE(Interpolator),    ZMPCTL_DETAIL_TYPE(Backend),
};
#undef ZMPCTL_DETAIL_TYPE

/// The ABI info of this translation unit (what ZMPCTL_PLUGIN exports, and what the host expects).
constexpr zmpctl_plugin_abi_info plugin_abi_info() {
  return zmpctl_plugin_abi_info{sizeof(zmpctl_plugin_abi_info),
                                kSdkVersionMajor,
                                kSdkVersionMinor,
                                kSdkInterfaceHash,
                                kPluginAbiTag,
                                static_cast<std::uint32_t>(std::size(kPluginCrossingTypes)),
                                kPluginCrossingTypes};
}

namespace detail {
/// zmpctl_add_plugin(... KIND k ...) defines ZMPCTL_PLUGIN_KIND_k; the plugin's interface must match.
template <class Interface>
constexpr bool kind_matches_build() {
#if defined(ZMPCTL_PLUGIN_KIND_law)
  return std::is_same_v<Interface, ControlLaw>;
#elif defined(ZMPCTL_PLUGIN_KIND_estimator)
  return std::is_same_v<Interface, StateEstimator>;
#elif defined(ZMPCTL_PLUGIN_KIND_interpolator)
  return std::is_same_v<Interface, Interpolator>;
#elif defined(ZMPCTL_PLUGIN_KIND_backend)
  return std::is_same_v<Interface, Backend>;
#else
  return true;
#endif
}
}  // namespace detail

}  // namespace zmpctl

#define ZMPCTL_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

/// Define the five ABI symbols for @p Type implementing @p Interface, with the ABI info
/// @p abi_expr (tests use this to build deliberately mismatched plugins).
#define ZMPCTL_PLUGIN_WITH_ABI(Interface, Type, descriptor_expr, abi_expr)                                        \
  static_assert(::zmpctl::detail::kind_matches_build<Interface>(),                                                \
                "zmpctl_add_plugin(... KIND ...) names another kind than the interface "                          \
                "ZMPCTL_PLUGIN implements");                                                                      \
  ZMPCTL_PLUGIN_EXPORT std::uint32_t zmpctl_plugin_abi_version(void) { return ::zmpctl::kPluginAbiVersion; }      \
  ZMPCTL_PLUGIN_EXPORT const zmpctl_plugin_abi_info* zmpctl_plugin_abi(void) {                                    \
    static const zmpctl_plugin_abi_info info = abi_expr;                                                          \
    return &info;                                                                                                 \
  }                                                                                                               \
  ZMPCTL_PLUGIN_EXPORT const zmpctl_plugin_descriptor* zmpctl_plugin_describe(void) {                             \
    static const zmpctl_plugin_descriptor d = descriptor_expr;                                                    \
    return &d;                                                                                                    \
  }                                                                                                               \
  ZMPCTL_PLUGIN_EXPORT void* zmpctl_plugin_create(const char* params_json, char* error, std::size_t error_size) { \
    try {                                                                                                         \
      Interface* object = new Type(nlohmann::json::parse(params_json));                                           \
      return static_cast<void*>(object);                                                                          \
    } catch (const std::exception& e) {                                                                           \
      if (error && error_size > 0) {                                                                              \
        std::strncpy(error, e.what(), error_size - 1);                                                            \
        error[error_size - 1] = '\0';                                                                             \
      }                                                                                                           \
    } catch (...) {                                                                                               \
      if (error && error_size > 0) std::strncpy(error, "unknown exception", error_size - 1);                      \
    }                                                                                                             \
    return nullptr;                                                                                               \
  }                                                                                                               \
  ZMPCTL_PLUGIN_EXPORT void zmpctl_plugin_destroy(void* object) { delete static_cast<Interface*>(object); }

/// Define the five ABI symbols for @p Type implementing @p Interface.
#define ZMPCTL_PLUGIN(Interface, Type, descriptor_expr) \
  ZMPCTL_PLUGIN_WITH_ABI(Interface, Type, descriptor_expr, ::zmpctl::plugin_abi_info())
