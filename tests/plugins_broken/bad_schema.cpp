// params_schema is not JSON at all.
#include "dummy_law.hpp"

namespace {
constexpr zmpctl_plugin_descriptor make() {
  zmpctl_plugin_descriptor d = zmpctl::test::dummy_descriptor("bad_schema");
  d.params_schema = R"({"type": "object", "properties": {kp: 1}})";
  return d;
}
constexpr zmpctl_plugin_descriptor kDescriptor = make();
}  // namespace

ZMPCTL_PLUGIN(zmpctl::ControlLaw, zmpctl::test::DummyLaw, kDescriptor)
