// Built "against" a future ABI: zmpctl_plugin_abi_version() returns 99. The descriptor layout
// of another ABI is unknown, so the host must refuse before it calls describe; this describe
// aborts the process to prove it is never called.
#include <cstdlib>

#include "dummy_law.hpp"

ZMPCTL_PLUGIN_EXPORT std::uint32_t zmpctl_plugin_abi_version(void) { return 99; }
ZMPCTL_PLUGIN_EXPORT const zmpctl_plugin_descriptor* zmpctl_plugin_describe(void) { std::abort(); }
ZMPCTL_PLUGIN_EXPORT void* zmpctl_plugin_create(const char*, char*, std::size_t) { std::abort(); }
ZMPCTL_PLUGIN_EXPORT void zmpctl_plugin_destroy(void*) { std::abort(); }
