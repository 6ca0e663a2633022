// kind is none of backend | estimator | law | interpolator.
#include "dummy_law.hpp"

namespace {
constexpr zmpctl_plugin_descriptor make() {
  zmpctl_plugin_descriptor d = zmpctl::test::dummy_descriptor("unknown_kind");
  d.kind = "controller";
  return d;
}
constexpr zmpctl_plugin_descriptor kDescriptor = make();
}  // namespace

ZMPCTL_PLUGIN(zmpctl::ControlLaw, zmpctl::test::DummyLaw, kDescriptor)
