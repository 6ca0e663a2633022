// params_schema is valid JSON but not an object.
#include "dummy_law.hpp"

namespace {
constexpr zmpctl_plugin_descriptor make() {
  zmpctl_plugin_descriptor d = zmpctl::test::dummy_descriptor("schema_not_object");
  d.params_schema = R"(["kp", "kd"])";
  return d;
}
constexpr zmpctl_plugin_descriptor kDescriptor = make();
}  // namespace

ZMPCTL_PLUGIN(zmpctl::ControlLaw, zmpctl::test::DummyLaw, kDescriptor)
