// capabilities is a JSON array, but not of strings.
#include "dummy_law.hpp"

namespace {
constexpr zmpctl_plugin_descriptor make() {
  zmpctl_plugin_descriptor d = zmpctl::test::dummy_descriptor("bad_capabilities");
  d.capabilities = R"(["torque", 2])";
  return d;
}
constexpr zmpctl_plugin_descriptor kDescriptor = make();
}  // namespace

ZMPCTL_PLUGIN(zmpctl::ControlLaw, zmpctl::test::DummyLaw, kDescriptor)
