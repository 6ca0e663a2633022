// Control law "landed_load": the stance ankle during the HOLD after touchdown (paper Sec. V-B,
// docs/model.md §4 HOLD), keeping the landed foot lightly but surely loaded:
//   τ = −K_d θ' + K_p(θ_0 − θ) + τ_I,   τ_I' = −s K_i clamp(F_L − F_d, ±e_max)
// on one joint, with θ_0 the angle at entry, τ_I bumpless (τ continuous at entry), F_L the
// load on the landed foot's cells and F_d the target.
//
// Why (closed-chain statics): with both feet down and the hips held, legs and body are one rigid
// body standing on two ankle pins, so the stance ankle cannot move and its torque only
// redistributes the weight. Moments about the stance ankle give, for the landed foot at distance
// D = 2 x_f with its ankle free (its CoP under its ankle) and the CoM a distance d inward of the
// stance ankle,
//   F_L = (W d + s τ) / D,        stance-foot CoP offset toward H = τ / F_stance,
// because a positive ankle torque presses the H cell (Sec. II: T lies toward +θ; τ' = F_H − F_T
// of eq. (8) is statically positive feedback for that reason, so law (4) must not run here).
// s = +1 when the landed foot lies on the T side of the stance foot. Any load on the landed
// foot therefore pushes the stance foot's CoP away from it by F_L D / F_stance (5.6 N → 18 mm of
// a 20 mm half-width on biped5_xf07): the integral servo holds F_L at F_d instead, with time
// constant D / K_i (0.14 s for K_i = 1). F_d > 0 keeps the closed chain closed (an unloaded
// landed foot lifts and the weight shift that follows, law (26), assumes both feet down).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <string_view>

#include "zmpctl/law.hpp"
#include "zmpctl/plugin.hpp"
#include "zmpctl/plugin_params.hpp"

namespace {

using zmpctl::params::bad;
using zmpctl::params::read_number;
using zmpctl::params::read_text;

constexpr const char* kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "landed_foot": {"type": "string", "maxLength": 128, "default": "",
                    "description": "the foot that has just landed; empty: the other foot of a two-footed model"},
    "target_n": {"type": "number", "minimum": 0, "maximum": 100000, "default": 2,
                 "description": "F_d, load to keep on the landed foot, N (above the estimator's contact threshold)"},
    "ki": {"type": "number", "minimum": 0, "maximum": 1000, "default": 1,
           "description": "K_i, integral gain, N m per N s; the load settles with time constant 2 x_f / K_i"},
    "max_error_n": {"type": "number", "exclusiveMinimum": 0, "maximum": 100000, "default": 10,
                    "description": "the load error is clamped to +-this before integration, N (touchdown impact spikes)"},
    "kp": {"type": "number", "minimum": 0, "maximum": 1000000, "default": 500,
           "description": "K_p, stiffness about the angle at entry, N m/rad (Sec. V-B position control: 500)"},
    "kd": {"type": "number", "minimum": 0, "maximum": 100000, "default": 30,
           "description": "K_d, damping on the joint rate, N m s/rad (Sec. V-B: 30)"},
    "toe_cell": {"type": "string", "maxLength": 128, "default": "",
                 "description": "load cell T of the stance foot (toward +theta, as in cop_balance); empty: its inner cell"},
    "heel_cell": {"type": "string", "maxLength": 128, "default": "",
                  "description": "load cell H of the stance foot; empty: its outer cell"}
  }
})json";

struct Params {
  std::string landed_foot;
  double target_n;
  double ki;
  double max_error_n;
  double kp;
  double kd;
  std::string toe_cell, heel_cell;
};

// Every key is present: the host fills the schema's defaults.
Params parse(const nlohmann::json& j) {
  Params p;
  p.landed_foot = read_text(j, "landed_foot");
  p.target_n = read_number(j, "target_n");
  p.ki = read_number(j, "ki");
  p.max_error_n = read_number(j, "max_error_n");
  if (!(p.max_error_n > 0.0)) bad("/max_error_n", "bad value", "a number > 0 (N)", j.at("max_error_n"));
  p.kp = read_number(j, "kp");
  p.kd = read_number(j, "kd");
  p.toe_cell = read_text(j, "toe_cell");
  p.heel_cell = read_text(j, "heel_cell");
  return p;
}

constexpr zmpctl::LawTraits kTraits{
    "landed_load", 1, "one model joint (the stance ankle)", "use one landed_load law on the stance ankle", {}};

class LandedLoadLaw final : public zmpctl::ControlLaw {
 public:
  explicit LandedLoadLaw(const nlohmann::json& params) : ControlLaw(kTraits), params_(parse(params)) {}

 private:
  void do_configure() override {
    const auto& model = this->model();
    const zmpctl::PluginSetup& ctx = setup();
    const std::string& ankle = model.joints()[joint()].name;
    const std::size_t npos = zmpctl::RobotModel::npos;
    const std::size_t stance = ctx.foot_of_ankle(joint());
    if (stance == npos)
      ctx.fail(ctx.pointer() + "/joints", "joint \"" + ankle + "\" attaches no foot",
               "the stance ankle (the joint attaching a foot)", "\"" + ankle + "\"");
    // The landed foot: named, or the other one of two.
    const std::string at = ctx.params_pointer("/landed_foot");
    if (params_.landed_foot.empty()) {
      if (model.feet().size() != 2)
        ctx.fail(at, "no default landed foot",
                 "a foot name (the model has " + std::to_string(model.feet().size()) + " feet)", "\"\"",
                 "name the landed foot");
      landed_ = 1 - stance;
    } else {
      landed_ = ctx.foot(params_.landed_foot, at);
      if (landed_ == stance)
        ctx.fail(at, "the landed foot is the stance foot", "the other foot", "\"" + params_.landed_foot + "\"",
                 "name the foot that touched down, not the one joint " + ankle + " attaches");
    }
    const auto [toe, heel] = ctx.toe_heel(params_.toe_cell, params_.heel_cell, joint());
    // s: +1 if the landed foot lies on the T side of the stance foot (reference pose: cell
    // positions are world positions there).
    const auto& cells = model.load_cells();
    const auto& lf = model.feet()[landed_];
    const double x_landed = 0.5 * (cells[lf.inner_cell].position_m.x + cells[lf.outer_cell].position_m.x);
    const double x_mid = 0.5 * (cells[toe].position_m.x + cells[heel].position_m.x);
    const double toward_t = cells[toe].position_m.x - cells[heel].position_m.x;
    side_ = (x_landed - x_mid) * toward_t >= 0.0 ? 1.0 : -1.0;
  }

  void do_start(const zmpctl::State& state, const zmpctl::JointTorques& previous) noexcept override {
    const std::size_t j = joint();
    const double tau_prev = std::isfinite(previous.tau_nm[j]) ? previous.tau_nm[j] : 0.0;
    theta_0_ = state.theta_rad[j];
    tau_i_ = tau_prev + params_.kd * state.theta_dot_radps[j];  // bumpless: τ(t0) = τ(t0⁻)
  }

  zmpctl::Status do_update(const zmpctl::State& state, std::span<const zmpctl::RefSample> /*refs*/,
                           zmpctl::JointTorques& out) noexcept override {
    const auto& p = params_;
    const std::size_t j = joint();
    const double theta = state.theta_rad[j];
    const double tau = -p.kd * state.theta_dot_radps[j] + p.kp * (theta_0_ - theta) + tau_i_;
    const double error = std::clamp(state.feet[landed_].force_n - p.target_n, -p.max_error_n, p.max_error_n);
    out.driven[j] = true;
    if (!std::isfinite(tau) || !std::isfinite(error)) {
      out.tau_nm[j] = 0.0;
      return zmpctl::Status::not_finite;
    }
    out.tau_nm[j] = tau;
    tau_i_ -= side_ * p.ki * error * dt_s();  // τ_I' = −s K_i (F_L − F_d)
    return zmpctl::Status::ok;
  }

  Params params_;
  std::size_t landed_ = 0;
  double side_ = 1.0;
  double theta_0_ = 0.0;
  double tau_i_ = 0.0;  // τ_I, N·m
};

}  // namespace

ZMPCTL_PLUGIN(zmpctl::ControlLaw, LandedLoadLaw,
              (zmpctl_plugin_descriptor{
                  zmpctl::kPluginAbiVersion, sizeof(zmpctl_plugin_descriptor), "landed_load", "law", "1.0.0",
                  "stance ankle in the HOLD after touchdown: position PD plus an integral servo that keeps the landed "
                  "foot's load at F_d (closed-chain statics: the ankle torque only moves weight between the feet)",
                  kSchema, R"(["bumpless_start"])"}))
