// A good handshake, but the constructor throws: create must report the plugin's message.
#include <stdexcept>

#include "dummy_law.hpp"

namespace {
class ThrowingLaw : public zmpctl::test::DummyLaw {
 public:
  explicit ThrowingLaw(const nlohmann::json& params) : DummyLaw(params) {
    throw std::runtime_error("deliberate failure in constructor");
  }
};
constexpr zmpctl_plugin_descriptor kDescriptor = zmpctl::test::dummy_descriptor("ctor_throws");
}  // namespace

ZMPCTL_PLUGIN(zmpctl::ControlLaw, ThrowingLaw, kDescriptor)
