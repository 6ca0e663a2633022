// Control law "joint_position": the experiment's position-control variant of the stance ankle
// (paper Sec. V-B, docs/model.md §4 "POS"): PD on a reference trajectory without feed-forward,
//   τ = K_p(θ_ref − θ) − K_d θ'          (K_p = 500, K_d = 30)
// on one joint. The reference rate is ignored on purpose (joint_pd has the feed-forward form).
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <span>
#include <string>
#include <string_view>

#include "zmpctl/law.hpp"
#include "zmpctl/plugin.hpp"
#include "zmpctl/plugin_params.hpp"

namespace {

using zmpctl::params::read_number;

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
  double kp;  // N·m/rad
  double kd;  // N·m·s/rad
};

// Every key is present: the host fills the schema's defaults.
Params parse(const nlohmann::json& j) { return Params{read_number(j, "kp"), read_number(j, "kd")}; }

constexpr std::array<std::string_view, 1> kReferences = {"angle"};
constexpr zmpctl::LawTraits kTraits{"joint_position", 1, "one model joint", "use one joint_position law per joint",
                                    kReferences};

class JointPositionLaw final : public zmpctl::ControlLaw {
 public:
  explicit JointPositionLaw(const nlohmann::json& params) : ControlLaw(kTraits), params_(parse(params)) {}

 private:
  void do_configure() override {}

  void do_start(const zmpctl::State& state, const zmpctl::JointTorques& /*previous*/) noexcept override {
    hold_rad_ = state.theta_rad[joint()];  // used only if no reference sample arrives
  }

  zmpctl::Status do_update(const zmpctl::State& state, std::span<const zmpctl::RefSample> refs,
                           zmpctl::JointTorques& out) noexcept override {
    const std::size_t j = joint();
    const double ref = refs.empty() ? hold_rad_ : refs[0].value;
    const double tau = params_.kp * (ref - state.theta_rad[j]) - params_.kd * state.theta_dot_radps[j];
    out.driven[j] = true;
    if (!std::isfinite(tau)) {
      out.tau_nm[j] = 0.0;
      return zmpctl::Status::not_finite;
    }
    out.tau_nm[j] = tau;
    return refs.empty() ? zmpctl::Status::not_configured : zmpctl::Status::ok;
  }

  Params params_;
  double hold_rad_ = 0.0;
};

}  // namespace

ZMPCTL_PLUGIN(zmpctl::ControlLaw, JointPositionLaw,
              (zmpctl_plugin_descriptor{
                  zmpctl::kPluginAbiVersion, sizeof(zmpctl_plugin_descriptor), "joint_position", "law", "1.0.0",
                  "position PD of the experiment (Sec. V-B): tau = Kp (theta_ref - theta) - Kd theta'", kSchema,
                  R"(["position_control"])"}))
