// Control law "joint_position": the experiment's position-control variant of the stance ankle
// (paper Sec. V-B, MODEL.md §4 "POS"): PD on a reference trajectory without feed-forward,
//   τ = K_p(θ_ref − θ) − K_d θ'          (K_p = 500, K_d = 30)
// on one joint. The reference rate is ignored on purpose (joint_pd has the feed-forward form).
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <span>
#include <string>
#include <string_view>

#include "zmpctl/error.hpp"
#include "zmpctl/law.hpp"
#include "zmpctl/plugin.hpp"
#include "zmpctl/plugin_params.hpp"

namespace {

using zmpctl::params::number;

using zmpctl::ConfigError;
using zmpctl::ConfigIssue;

constexpr const char* kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "kp": {"type": "number", "minimum": 0, "maximum": 1000000, "default": 500,
           "description": "K_p, stiffness on theta_ref - theta, N m/rad (Sec. V-B: 500)"},
    "kd": {"type": "number", "minimum": 0, "maximum": 100000, "default": 30,
           "description": "K_d, damping on the measured rate theta', N m s/rad (Sec. V-B: 30)"}
  }
})json";

struct Params {
  double kp = 500.0;  // N·m/rad
  double kd = 30.0;   // N·m·s/rad
};

Params parse(const nlohmann::json& j) {
  if (!j.is_object())
    throw ConfigError(ConfigIssue{"", "", "parameters must be an object", "object", j.dump(), ""});
  return Params{number(j, "kp", 500.0), number(j, "kd", 30.0)};
}

constexpr std::array<std::string_view, 1> kReferences = {"angle"};

class JointPositionLaw final : public zmpctl::ControlLaw {
 public:
  explicit JointPositionLaw(const nlohmann::json& params) : params_(parse(params)) {}

  void configure(const zmpctl::SetupContext& ctx, std::span<const std::size_t> joints) override {
    if (joints.size() != 1 || joints[0] >= ctx.model.joints().size())
      throw ConfigError(ConfigIssue{ctx.file, ctx.pointer + "/joints", "joint_position drives exactly one joint",
                                    "one model joint", std::to_string(joints.size()) + " joint(s)",
                                    "use one joint_position law per joint"});
    joint_ = joints[0];
    configured_ = true;
  }

  std::span<const std::string_view> reference_names() const noexcept override { return kReferences; }

  void start(const zmpctl::State& state, const zmpctl::JointTorques& /*previous*/) noexcept override {
    if (!configured_) return;
    hold_rad_ = state.theta_rad[joint_];  // used only if no reference sample arrives
    started_ = true;
  }

  zmpctl::Status update(const zmpctl::State& state, std::span<const zmpctl::RefSample> refs,
                        zmpctl::JointTorques& out) noexcept override {
    if (!configured_ || !started_) return zmpctl::Status::not_configured;
    const double ref = refs.empty() ? hold_rad_ : refs[0].value;
    const double tau = params_.kp * (ref - state.theta_rad[joint_]) - params_.kd * state.theta_dot_radps[joint_];
    out.driven[joint_] = true;
    if (!std::isfinite(tau)) {
      out.tau_nm[joint_] = 0.0;
      return zmpctl::Status::not_finite;
    }
    out.tau_nm[joint_] = tau;
    return refs.empty() ? zmpctl::Status::not_configured : zmpctl::Status::ok;
  }

 private:
  Params params_;
  std::size_t joint_ = 0;
  double hold_rad_ = 0.0;
  bool configured_ = false;
  bool started_ = false;
};

}  // namespace

ZMPCTL_PLUGIN(zmpctl::ControlLaw, JointPositionLaw,
              (zmpctl_plugin_descriptor{
                  zmpctl::kPluginAbiVersion, sizeof(zmpctl_plugin_descriptor), "joint_position", "law",
                  "1.0.0",
                  "position PD of the experiment (Sec. V-B): tau = Kp (theta_ref - theta) - Kd theta'",
                  kSchema, R"(["position_control"])"}))
