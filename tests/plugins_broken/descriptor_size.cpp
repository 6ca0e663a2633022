// The descriptor claims a size other than the host's sizeof (layout changed, version not bumped).
#include "dummy_law.hpp"

namespace {
constexpr zmpctl_plugin_descriptor make() {
  zmpctl_plugin_descriptor d = zmpctl::test::dummy_descriptor("descriptor_size");
  d.descriptor_size = 24;
  return d;
}
constexpr zmpctl_plugin_descriptor kDescriptor = make();
}  // namespace

ZMPCTL_PLUGIN(zmpctl::ControlLaw, zmpctl::test::DummyLaw, kDescriptor)
