// params_schema is a JSON object but not a JSON Schema valijson accepts.
#include "dummy_law.hpp"

namespace {
constexpr zmpctl_plugin_descriptor make() {
  zmpctl_plugin_descriptor d = zmpctl::test::dummy_descriptor("invalid_schema");
  d.params_schema = R"({"type": "object", "properties": {"kp": {"type": "fast"}}})";
  return d;
}
constexpr zmpctl_plugin_descriptor kDescriptor = make();
}  // namespace

ZMPCTL_PLUGIN(zmpctl::ControlLaw, zmpctl::test::DummyLaw, kDescriptor)
