// Three of the four ABI symbols: zmpctl_plugin_create is missing.
#include "dummy_law.hpp"

namespace {
constexpr zmpctl_plugin_descriptor kDescriptor = zmpctl::test::dummy_descriptor("missing_create");
}

ZMPCTL_PLUGIN_EXPORT std::uint32_t zmpctl_plugin_abi_version(void) {
  return zmpctl::kPluginAbiVersion;
}
ZMPCTL_PLUGIN_EXPORT const zmpctl_plugin_descriptor* zmpctl_plugin_describe(void) {
  return &kDescriptor;
}
ZMPCTL_PLUGIN_EXPORT void zmpctl_plugin_destroy(void* object) {
  delete static_cast<zmpctl::ControlLaw*>(object);
}
