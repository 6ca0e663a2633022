// Control law "landed_load": the stance ankle during the HOLD after touchdown (paper Sec. V-B,
// MODEL.md §4 HOLD), keeping the landed foot lightly but surely loaded:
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
#include <vector>

#include "zmpctl/error.hpp"
#include "zmpctl/law.hpp"
#include "zmpctl/plugin.hpp"
#include "zmpctl/plugin_params.hpp"

namespace {

using zmpctl::ConfigError;
using zmpctl::ConfigIssue;
using zmpctl::params::bad;
using zmpctl::params::number;
using zmpctl::params::text;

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
  double target_n = 2.0;
  double ki = 1.0;
  double max_error_n = 10.0;
  double kp = 500.0;
  double kd = 30.0;
  std::string toe_cell, heel_cell;
};

Params parse(const nlohmann::json& j) {
  if (!j.is_object()) bad("", "parameters must be an object", "object", j);
  Params p;
  p.landed_foot = text(j, "landed_foot");
  p.target_n = number(j, "target_n", 2.0);
  p.ki = number(j, "ki", 1.0);
  p.max_error_n = number(j, "max_error_n", 10.0);
  if (!(p.max_error_n > 0.0)) bad("/max_error_n", "bad value", "a number > 0 (N)", j.at("max_error_n"));
  p.kp = number(j, "kp", 500.0);
  p.kd = number(j, "kd", 30.0);
  p.toe_cell = text(j, "toe_cell");
  p.heel_cell = text(j, "heel_cell");
  return p;
}

class LandedLoadLaw final : public zmpctl::ControlLaw {
 public:
  explicit LandedLoadLaw(const nlohmann::json& params) : params_(parse(params)) {}

  void configure(const zmpctl::SetupContext& ctx, std::span<const std::size_t> joints) override {
    const auto& model = ctx.model;
    const std::string at = ctx.pointer + "/params";
    if (joints.size() != 1 || joints[0] >= model.joints().size())
      throw ConfigError(ConfigIssue{ctx.file, ctx.pointer + "/joints", "landed_load drives exactly one joint",
                                    "one model joint (the stance ankle)", std::to_string(joints.size()) + " joint(s)",
                                    "use one landed_load law on the stance ankle"});
    if (!(ctx.control_period_s > 0.0) || !std::isfinite(ctx.control_period_s))
      throw ConfigError(ConfigIssue{ctx.file, ctx.pointer, "bad control period", "> 0 s",
                                    zmpctl::params::num(ctx.control_period_s), ""});
    joint_ = joints[0];
    dt_s_ = ctx.control_period_s;
    const std::size_t npos = zmpctl::RobotModel::npos;
    std::size_t stance = npos;
    for (std::size_t f = 0; f < model.feet().size(); ++f)
      if (model.feet()[f].ankle_joint == joint_) stance = f;
    if (stance == npos)
      throw ConfigError(ConfigIssue{ctx.file, ctx.pointer + "/joints",
                                    "joint \"" + model.joints()[joint_].name + "\" attaches no foot",
                                    "the stance ankle (the joint attaching a foot)", "\"" + model.joints()[joint_].name + "\"",
                                    ""});
    // The landed foot: named, or the other one of two.
    if (params_.landed_foot.empty()) {
      if (model.feet().size() != 2)
        throw ConfigError(ConfigIssue{ctx.file, at + "/landed_foot", "no default landed foot",
                                      "a foot name (the model has " + std::to_string(model.feet().size()) + " feet)",
                                      "\"\"", "name the landed foot"});
      landed_ = 1 - stance;
    } else {
      landed_ = model.foot_index(params_.landed_foot);
      if (landed_ == npos) {
        std::vector<std::string> names;
        for (const auto& f : model.feet()) names.push_back(f.name);
        const std::string best = zmpctl::did_you_mean(params_.landed_foot, names);
        throw ConfigError(ConfigIssue{ctx.file, at + "/landed_foot", "unknown foot", "a foot of the model",
                                      "\"" + params_.landed_foot + "\"", best.empty() ? "" : "did you mean \"" + best + "\"?"});
      }
      if (landed_ == stance)
        throw ConfigError(ConfigIssue{ctx.file, at + "/landed_foot", "the landed foot is the stance foot",
                                      "the other foot", "\"" + params_.landed_foot + "\"",
                                      "name the foot that touched down, not the one joint " + model.joints()[joint_].name + " attaches"});
    }
    const std::size_t toe = cell(ctx, params_.toe_cell, "toe_cell", model.feet()[stance].inner_cell);
    const std::size_t heel = cell(ctx, params_.heel_cell, "heel_cell", model.feet()[stance].outer_cell);
    if (toe == heel)
      throw ConfigError(ConfigIssue{ctx.file, at + "/heel_cell", "toe and heel are the same load cell", "two different cells",
                                    "\"" + model.load_cells()[toe].name + "\" twice", ""});
    // s: +1 if the landed foot lies on the T side of the stance foot (reference pose: cell
    // positions are world positions there).
    const auto& cells = model.load_cells();
    const auto& lf = model.feet()[landed_];
    const double x_landed = 0.5 * (cells[lf.inner_cell].position_m.x + cells[lf.outer_cell].position_m.x);
    const double x_mid = 0.5 * (cells[toe].position_m.x + cells[heel].position_m.x);
    const double toward_t = cells[toe].position_m.x - cells[heel].position_m.x;
    side_ = (x_landed - x_mid) * toward_t >= 0.0 ? 1.0 : -1.0;
    configured_ = true;
  }

  std::span<const std::string_view> reference_names() const noexcept override { return {}; }

  void start(const zmpctl::State& state, const zmpctl::JointTorques& previous) noexcept override {
    if (!configured_) return;
    const double tau_prev = std::isfinite(previous.tau_nm[joint_]) ? previous.tau_nm[joint_] : 0.0;
    theta_0_ = state.theta_rad[joint_];
    tau_i_ = tau_prev + params_.kd * state.theta_dot_radps[joint_];  // bumpless: τ(t0) = τ(t0⁻)
    started_ = true;
  }

  zmpctl::Status update(const zmpctl::State& state, std::span<const zmpctl::RefSample> /*refs*/,
                        zmpctl::JointTorques& out) noexcept override {
    if (!configured_ || !started_) return zmpctl::Status::not_configured;
    const auto& p = params_;
    const double theta = state.theta_rad[joint_];
    const double tau = -p.kd * state.theta_dot_radps[joint_] + p.kp * (theta_0_ - theta) + tau_i_;
    const double error = std::clamp(state.feet[landed_].force_n - p.target_n, -p.max_error_n, p.max_error_n);
    out.driven[joint_] = true;
    if (!std::isfinite(tau) || !std::isfinite(error)) {
      out.tau_nm[joint_] = 0.0;
      return zmpctl::Status::not_finite;
    }
    out.tau_nm[joint_] = tau;
    tau_i_ -= side_ * p.ki * error * dt_s_;  // τ_I' = −s K_i (F_L − F_d)
    return zmpctl::Status::ok;
  }

 private:
  std::size_t cell(const zmpctl::SetupContext& ctx, const std::string& name, const char* key, std::size_t fallback) const {
    if (name.empty()) return fallback;
    const auto& model = ctx.model;
    const std::size_t i = model.cell_index(name);
    if (i == zmpctl::RobotModel::npos) {
      const std::string best = zmpctl::did_you_mean(name, model.cell_names());
      throw ConfigError(ConfigIssue{ctx.file, ctx.pointer + "/params/" + key, "unknown load cell",
                                    "a load cell of the model", "\"" + name + "\"",
                                    best.empty() ? "" : "did you mean \"" + best + "\"?"});
    }
    return i;
  }

  Params params_;
  std::size_t joint_ = 0, landed_ = 0;
  double side_ = 1.0;
  double dt_s_ = 1e-3;
  double theta_0_ = 0.0;
  double tau_i_ = 0.0;  // τ_I, N·m
  bool configured_ = false;
  bool started_ = false;
};

}  // namespace

ZMPCTL_PLUGIN(zmpctl::ControlLaw, LandedLoadLaw,
              (zmpctl_plugin_descriptor{
                  zmpctl::kPluginAbiVersion, sizeof(zmpctl_plugin_descriptor), "landed_load", "law", "1.0.0",
                  "stance ankle in the HOLD after touchdown: position PD plus an integral servo that keeps the landed "
                  "foot's load at F_d (closed-chain statics: the ankle torque only moves weight between the feet)",
                  kSchema, R"(["bumpless_start"])"}))
