// The one good plugin in this directory: a law τ_0 = −kp·θ_0 − kd·θ'_0 whose parameters
// exercise the schema checks (types, ranges, enums, nested objects, arrays, defaults), plus
// two extra exports through which the loader tests observe it:
//   int         zmpctl_test_ok_live_objects(void)  objects constructed and not yet destroyed
//   const char* zmpctl_test_ok_last_params(void)   the params JSON the last create received
#include <atomic>
#include <string>

#include "dummy_law.hpp"

namespace {

std::atomic<int> g_live_objects{0};
std::string g_last_params;

class TestOkLaw : public zmpctl::ControlLaw {
 public:
  explicit TestOkLaw(const nlohmann::json& params)
      : ControlLaw(zmpctl::LawTraits{"test_ok", 1, "one joint", "", {}}),
        kp_(params.at("kp").get<double>()),
        kd_(params.at("kd").get<double>()) {
    g_last_params = params.dump();
    ++g_live_objects;
  }
  ~TestOkLaw() override { --g_live_objects; }
  TestOkLaw(const TestOkLaw&) = delete;
  TestOkLaw& operator=(const TestOkLaw&) = delete;

 protected:
  void do_configure() override {}
  void do_start(const zmpctl::State& /*state*/, const zmpctl::JointTorques& /*previous*/) noexcept override {}
  zmpctl::Status do_update(const zmpctl::State& state, std::span<const zmpctl::RefSample> /*refs*/,
                           zmpctl::JointTorques& out) noexcept override {
    const std::size_t j = joint();
    out.tau_nm[j] = -kp_ * state.theta_rad[j] - kd_ * state.theta_dot_radps[j];
    out.driven[j] = true;
    return zmpctl::Status::ok;
  }

 private:
  double kp_;
  double kd_;
};

constexpr const char* kSchema = R"({
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "kp": {"type": "number", "minimum": 0, "default": 1},
    "kd": {"type": "number", "minimum": 0, "maximum": 100, "default": 0.1},
    "mode": {"type": "string", "enum": ["torque", "position"], "default": "torque"},
    "gains": {"type": "array", "items": {"type": "number"}},
    "limits": {
      "type": "object",
      "additionalProperties": false,
      "properties": {"tau_max_nm": {"type": "number", "exclusiveMinimum": 0}}
    },
    "labels": {"type": "object", "additionalProperties": {"type": "string"}}
  }
})";

}  // namespace

ZMPCTL_PLUGIN_EXPORT int zmpctl_test_ok_live_objects(void) { return g_live_objects.load(); }
ZMPCTL_PLUGIN_EXPORT const char* zmpctl_test_ok_last_params(void) { return g_last_params.c_str(); }

ZMPCTL_PLUGIN(zmpctl::ControlLaw, TestOkLaw,
              (zmpctl_plugin_descriptor{zmpctl::kPluginAbiVersion, sizeof(zmpctl_plugin_descriptor), "test_ok", "law",
                                        "1.2.3", "minimal law for the loader tests", kSchema,
                                        R"(["test", "joint_pd"])"}))
