// An ordinary law plugin, compiled with -D_GLIBCXX_DEBUG (tests/plugins_broken/CMakeLists.txt):
// libstdc++'s debug containers change the layout of std::string/std::vector inside BackendInfo,
// so this plugin must be refused by its ABI info (tag and sizes), not loaded and crashed.
#include "dummy_law.hpp"

namespace {
constexpr zmpctl_plugin_descriptor kDescriptor = zmpctl::test::dummy_descriptor("glibcxx_debug");
}

ZMPCTL_PLUGIN(zmpctl::ControlLaw, zmpctl::test::DummyLaw, kDescriptor)
