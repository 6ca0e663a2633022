// Four of the five ABI symbols: zmpctl_plugin_create is missing.
#include "dummy_law.hpp"

namespace {
constexpr zmpctl_plugin_descriptor kDescriptor = zmpctl::test::dummy_descriptor("missing_create");
constexpr zmpctl_plugin_abi_info kAbi = zmpctl::plugin_abi_info();
}  // namespace

ZMPCTL_PLUGIN_EXPORT std::uint32_t zmpctl_plugin_abi_version(void) { return zmpctl::kPluginAbiVersion; }
ZMPCTL_PLUGIN_EXPORT const zmpctl_plugin_abi_info* zmpctl_plugin_abi(void) { return &kAbi; }
ZMPCTL_PLUGIN_EXPORT const zmpctl_plugin_descriptor* zmpctl_plugin_describe(void) { return &kDescriptor; }
ZMPCTL_PLUGIN_EXPORT void zmpctl_plugin_destroy(void* object) { delete static_cast<zmpctl::ControlLaw*>(object); }
