// A plugin of the SDK before 1.0: the four symbols of ABI 4, no zmpctl_plugin_abi. Its version
// function answers the host's number (as a plugin assembled from mixed headers might), so only
// the missing ABI info can tell; describe aborts to prove the host never calls it.
#include <cstdlib>

#include "dummy_law.hpp"

ZMPCTL_PLUGIN_EXPORT std::uint32_t zmpctl_plugin_abi_version(void) { return zmpctl::kPluginAbiVersion; }
ZMPCTL_PLUGIN_EXPORT const zmpctl_plugin_descriptor* zmpctl_plugin_describe(void) { std::abort(); }
ZMPCTL_PLUGIN_EXPORT void* zmpctl_plugin_create(const char*, char*, std::size_t) { std::abort(); }
ZMPCTL_PLUGIN_EXPORT void zmpctl_plugin_destroy(void*) { std::abort(); }
