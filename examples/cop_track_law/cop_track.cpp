// Law "cop_track": CoP tracking on one ankle with an integral term that saturates.
//
//   tau = -K_d theta' + K_p (theta_d - theta) + u,      u' = K_i (P_d(t) - P),   |u| <= u_max
//
// This is the CoP form (17) of the paper's ankle law with a time-varying CoP reference P_d(t)
// (from an interpolator bound to the channel "cop") and a clamped integrator: while the clamp
// holds, integration stops (anti-windup), so a long saturation does not leave a large wound-up
// integral behind. At rest tau = -P_d * F_total, and the posture adapts to the slope by itself.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string_view>

#include "zmpctl/error.hpp"
#include "zmpctl/law.hpp"
#include "zmpctl/plugin.hpp"
#include "zmpctl/plugin_params.hpp"

namespace {

// Every parameter, its unit and its default: the host validates against this before create.
constexpr const char* kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "kd": {"type": "number", "minimum": 0, "default": 30, "description": "K_d, N m s/rad"},
    "kp": {"type": "number", "minimum": 0, "default": 500, "description": "K_p about theta at phase entry, N m/rad"},
    "ki": {"type": "number", "minimum": 0, "default": 245, "description": "K_i on the CoP error, N m per (m s)"},
    "u_max_nm": {"type": "number", "exclusiveMinimum": 0, "default": 10, "description": "clamp of the integral term, N m"}
  }
})json";

struct Params {
  double kd, kp, ki, u_max_nm;
};

// Every key is present: the host fills the schema's defaults (the only place they are written).
Params parse(const nlohmann::json& j) {
  using zmpctl::params::read_number;
  return Params{read_number(j, "kd"), read_number(j, "kp"), read_number(j, "ki"), read_number(j, "u_max_nm")};
}

constexpr std::array<std::string_view, 1> kRefs{"cop"};  // P_d(t), m
// The base class checks the joint count, the control period and the call order.
constexpr zmpctl::LawTraits kTraits{"cop_track", 1, "one ankle", "", kRefs};

class CopTrackLaw final : public zmpctl::ControlLaw {
 public:
  explicit CopTrackLaw(const nlohmann::json& params) : ControlLaw(kTraits), p_(parse(params)) {}

 private:
  void do_configure() override { joint_ = joint(); }

  // Bumpless start: theta_d = theta and u such that tau equals the torque of the last tick.
  void do_start(const zmpctl::State& s, const zmpctl::JointTorques& previous) noexcept override {
    theta_d_ = s.theta_rad[joint_];
    const double tau_prev = std::isfinite(previous.tau_nm[joint_]) ? previous.tau_nm[joint_] : 0.0;
    u_ = std::clamp(tau_prev + p_.kd * s.theta_dot_radps[joint_], -p_.u_max_nm, p_.u_max_nm);
  }

  zmpctl::Status do_update(const zmpctl::State& s, std::span<const zmpctl::RefSample> refs,
                           zmpctl::JointTorques& out) noexcept override {
    const double theta = s.theta_rad[joint_];
    const double tau = -p_.kd * s.theta_dot_radps[joint_] + p_.kp * (theta_d_ - theta) + u_;
    out.driven[joint_] = true;
    out.tau_nm[joint_] = std::isfinite(tau) ? tau : 0.0;
    if (!std::isfinite(tau)) return zmpctl::Status::not_finite;
    // Integrate only with a valid CoP, and not further into the clamp (anti-windup).
    if (s.cop_valid) u_ = std::clamp(u_ + p_.ki * (refs[0].value - s.cop_m) * dt_s(), -p_.u_max_nm, p_.u_max_nm);
    return zmpctl::Status::ok;
  }

  Params p_;
  std::size_t joint_ = 0;
  double theta_d_ = 0.0;
  double u_ = 0.0;
};

}  // namespace

ZMPCTL_PLUGIN(zmpctl::ControlLaw, CopTrackLaw,
              (zmpctl_plugin_descriptor{
                  zmpctl::kPluginAbiVersion, sizeof(zmpctl_plugin_descriptor), "cop_track", "law", "1.0.0",
                  "example: CoP tracking on one ankle, integral term with anti-windup clamp", kSchema, R"([])"}))
