// One plugin per way the ABI info can disagree with the host, chosen by ZMPCTL_TEST_MISMATCH
// (tests/plugins_broken/CMakeLists.txt): the SDK major version, a newer SDK minor version, the
// interface hash, the C++ ABI tag, the size of one crossing type. Each library is named after its
// case, and describe() aborts: the host must refuse from the ABI info alone.
#include <array>
#include <cstdlib>

#include "dummy_law.hpp"

namespace {
#define ZMPCTL_TEST_STR2(x) #x
#define ZMPCTL_TEST_STR(x) ZMPCTL_TEST_STR2(x)

constexpr auto kTypes = [] {
  std::array<zmpctl_plugin_type_size, std::size(zmpctl::kPluginCrossingTypes)> t{};
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = zmpctl::kPluginCrossingTypes[i];
#if ZMPCTL_TEST_MISMATCH == 5
  for (auto& e : t)
    if (std::string_view(e.name) == "State") e.size += 8;  // a State with one more double
#endif
  return t;
}();

constexpr zmpctl_plugin_abi_info make() {
  zmpctl_plugin_abi_info a = zmpctl::plugin_abi_info();
  a.types = kTypes.data();
#if ZMPCTL_TEST_MISMATCH == 1
  a.sdk_major += 1;
#elif ZMPCTL_TEST_MISMATCH == 2
  a.sdk_minor += 1;
#elif ZMPCTL_TEST_MISMATCH == 3
  a.interface_hash = "0000000000000000";
#elif ZMPCTL_TEST_MISMATCH == 4
  a.abi_tag = "libc++ abi 1 itanium 1002 x86_64";
#endif
  return a;
}
constexpr zmpctl_plugin_abi_info kAbi = make();
}  // namespace

ZMPCTL_PLUGIN_EXPORT std::uint32_t zmpctl_plugin_abi_version(void) { return zmpctl::kPluginAbiVersion; }
ZMPCTL_PLUGIN_EXPORT const zmpctl_plugin_abi_info* zmpctl_plugin_abi(void) { return &kAbi; }
ZMPCTL_PLUGIN_EXPORT const zmpctl_plugin_descriptor* zmpctl_plugin_describe(void) { std::abort(); }
ZMPCTL_PLUGIN_EXPORT void* zmpctl_plugin_create(const char*, char*, std::size_t) { std::abort(); }
ZMPCTL_PLUGIN_EXPORT void zmpctl_plugin_destroy(void*) { std::abort(); }
