#pragma once
// A ControlLaw that does nothing, for test plugins whose point is elsewhere (a broken
// handshake, a constructor that throws). Header-only: test plugins link no zmpctl library.
#include <nlohmann/json.hpp>

#include <span>
#include <string_view>

#include "zmpctl/law.hpp"
#include "zmpctl/plugin.hpp"

namespace zmpctl::test {

class DummyLaw : public ControlLaw {
 public:
  explicit DummyLaw(const nlohmann::json& /*params*/) : ControlLaw(LawTraits{"dummy", 0, "no joints", "", {}}) {}

 protected:
  void do_configure() override {}
  void do_start(const State& /*state*/, const JointTorques& /*previous*/) noexcept override {}
  Status do_update(const State& /*state*/, std::span<const RefSample> /*refs*/,
                   JointTorques& /*out*/) noexcept override {
    return Status::ok;
  }
};

/// A descriptor of a law named @p name with an empty schema; tests change one field.
constexpr zmpctl_plugin_descriptor dummy_descriptor(const char* name) {
  return zmpctl_plugin_descriptor{kPluginAbiVersion,
                                  sizeof(zmpctl_plugin_descriptor),
                                  name,
                                  "law",
                                  "0.0.1",
                                  "deliberately broken test plugin",
                                  R"({"type": "object"})",
                                  "[]"};
}

}  // namespace zmpctl::test
