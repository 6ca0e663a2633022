// Control law "cop_balance": the ankle law of Theorem 1 (paper Sec. II),
//   τ = −K_d θ' + K_p(θ_d − θ) + K_f τ_f,   τ_f' = F_H − F_T              eq. (4), (8)
// on one joint (a stance ankle), with P_d = 0 as in (4). Equivalent to the CoP form (17).
// configure() refuses gains that violate (5)–(7) for the plant seen from that ankle.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "zmpctl/laws/cop_balance_math.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/kinematics.hpp"
#include "zmpctl/law.hpp"
#include "zmpctl/plugin.hpp"
#include "zmpctl/plugin_params.hpp"

namespace {

using zmpctl::params::num;
using zmpctl::params::read_boolean;
using zmpctl::params::read_number;
using zmpctl::params::read_object;
using zmpctl::params::read_text;

using zmpctl::ConfigError;
using zmpctl::ConfigIssue;

constexpr const char* kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "kd": {"type": "number", "minimum": 0, "maximum": 100000, "default": 30,
           "description": "K_d of eq. (4), damping on the joint rate, N m s/rad"},
    "kp": {"type": "number", "minimum": 0, "maximum": 1000000, "default": 500,
           "description": "K_p of eq. (4), stiffness about theta_d (theta at phase entry), N m/rad"},
    "kf": {"type": "number", "minimum": 0, "maximum": 10000, "default": 1,
           "description": "K_f of eq. (4), gain on tau_f = integral of (F_H - F_T) dt, N m per N s"},
    "toe_cell": {"type": "string", "maxLength": 128, "default": "",
                 "description": "load cell T of Sec. II (toward +theta); empty: the inner cell of the foot attached by the joint (stance foot in stepping, docs/model.md 2.5)"},
    "heel_cell": {"type": "string", "maxLength": 128, "default": "",
                  "description": "load cell H of Sec. II (away from +theta); empty: the outer cell of the foot attached by the joint"},
    "allow_unstable": {"type": "boolean", "default": false,
                       "description": "run even if the gains violate the stability conditions (5)-(7) for the model's plant"},
    "plant": {
      "type": "object",
      "additionalProperties": false,
      "default": {},
      "description": "plant numbers for the stability check (5)-(7); 0 takes the value from the robot model in its reference pose",
      "properties": {
        "inertia_kgm2": {"type": "number", "minimum": 0, "maximum": 1000, "default": 0,
                         "description": "I, inertia about the ankle of the part the joint moves, kg m^2; 0: from the model"},
        "al_nm": {"type": "number", "minimum": 0, "maximum": 100000, "default": 0,
                  "description": "A L of eq. (1)-(2), gravity and external-force stiffness, N m/rad; 0: from the model and environment"},
        "half_length_m": {"type": "number", "minimum": 0, "maximum": 10, "default": 0,
                          "description": "l, ankle to toe/heel contact, m; 0: half the toe-heel cell distance"}
      }
    }
  }
})json";

struct Params {
  zmpctl::cop_balance::Gains gains;
  std::string toe_cell;
  std::string heel_cell;
  bool allow_unstable;
  zmpctl::cop_balance::Plant plant_override;  // 0 = from the model
};

// Every key is present: the host fills the schema's defaults.
Params parse(const nlohmann::json& j) {
  Params p;
  p.gains.kd = read_number(j, "kd");
  p.gains.kp = read_number(j, "kp");
  p.gains.kf = read_number(j, "kf");
  p.toe_cell = read_text(j, "toe_cell");
  p.heel_cell = read_text(j, "heel_cell");
  p.allow_unstable = read_boolean(j, "allow_unstable");
  const auto& pl = read_object(j, "plant");
  p.plant_override.inertia_kgm2 = read_number(pl, "inertia_kgm2", "/plant");
  p.plant_override.al_nm = read_number(pl, "al_nm", "/plant");
  p.plant_override.half_length_m = read_number(pl, "half_length_m", "/plant");
  return p;
}

constexpr zmpctl::LawTraits kTraits{"cop_balance", 1, "one model joint (the stance ankle)", "", {}};

class CopBalanceLaw final : public zmpctl::ControlLaw {
 public:
  explicit CopBalanceLaw(const nlohmann::json& params) : ControlLaw(kTraits), params_(parse(params)) {}

 private:
  void do_configure() override {
    const auto& model = this->model();
    const zmpctl::PluginSetup& ctx = setup();
    const zmpctl::Joint& jt = model.joints()[joint()];

    // The foot this joint attaches, if any: default T/H cells, and which side moves.
    const std::size_t foot = ctx.foot_of_ankle(this->joint());
    toe_ = resolve_cell(params_.toe_cell, "toe_cell", foot, true);
    heel_ = resolve_cell(params_.heel_cell, "heel_cell", foot, false);
    if (toe_ == heel_)
      ctx.fail(ctx.params_pointer("/heel_cell"), "toe and heel are the same load cell", "two different cells",
               "\"" + model.load_cells()[toe_].name + "\" twice");

    plant_ = model_plant(foot);
    const auto& o = params_.plant_override;
    if (o.inertia_kgm2 > 0.0) plant_.inertia_kgm2 = o.inertia_kgm2;
    if (o.al_nm > 0.0) plant_.al_nm = o.al_nm;
    if (o.half_length_m > 0.0) plant_.half_length_m = o.half_length_m;

    const auto c = zmpctl::cop_balance::stability_conditions(params_.gains, plant_);
    if (!c.all() && !params_.allow_unstable) {
      const auto& g = params_.gains;
      const auto& p = plant_;
      const std::string plant_txt = " (joint \"" + jt.name + "\": I = " + num(p.inertia_kgm2) +
                                    " kg m^2, A L = " + num(p.al_nm) + " N m, l = " + num(p.half_length_m) + " m)";
      const std::string hint = "set allow_unstable: true to run anyway";
      std::vector<ConfigIssue> issues;
      if (!c.eq5)
        issues.push_back({ctx.file(), ctx.params_pointer("/kp"), "gains violate stability condition (5)" + plant_txt,
                          "kp > A L = " + num(p.al_nm) + " > 0", "kp = " + num(g.kp), hint});
      if (!c.eq6)
        issues.push_back({ctx.file(), ctx.params_pointer("/kf"), "gains violate stability condition (6)" + plant_txt,
                          "0 < kf < (l/I) kd = " + num(p.half_length_m / p.inertia_kgm2 * g.kd), "kf = " + num(g.kf),
                          hint});
      if (!c.eq7)
        issues.push_back({ctx.file(), ctx.params_pointer("/kp"), "gains violate stability condition (7)" + plant_txt,
                          "(kd l - kf I) kp > kd l A L = " + num(g.kd * p.half_length_m * p.al_nm),
                          "(kd l - kf I) kp = " + num((g.kd * p.half_length_m - g.kf * p.inertia_kgm2) * g.kp), hint});
      throw ConfigError(std::move(issues));
    }
  }

  // No reference channels: P_d = 0, F_d = 0 as in eq. (4).
  void do_start(const zmpctl::State& state, const zmpctl::JointTorques& previous) noexcept override {
    const auto& g = params_.gains;
    const std::size_t j = joint();
    const double theta = state.theta_rad[j];
    const double theta_dot = state.theta_dot_radps[j];
    const double tau_prev = std::isfinite(previous.tau_nm[j]) ? previous.tau_nm[j] : 0.0;
    // Bumpless start (docs/model.md §1.2, §4): θ_d = θ, τ_f so that τ(t0) = τ(t0⁻).
    theta_d_ = theta;
    tau_f_ = 0.0;
    if (g.kf > 0.0) {
      tau_f_ = (tau_prev + g.kd * theta_dot) / g.kf;
    } else if (g.kp > 0.0) {
      theta_d_ = theta + (tau_prev + g.kd * theta_dot) / g.kp;  // only if allow_unstable
    }
  }

  zmpctl::Status do_update(const zmpctl::State& state, std::span<const zmpctl::RefSample> /*refs*/,
                           zmpctl::JointTorques& out) noexcept override {
    const auto& g = params_.gains;
    const std::size_t j = joint();
    const double theta = state.theta_rad[j];
    const double theta_dot = state.theta_dot_radps[j];
    const double df = state.cell_force_n[heel_] - state.cell_force_n[toe_];            // F_H − F_T
    const double tau = -g.kd * theta_dot + g.kp * (theta_d_ - theta) + g.kf * tau_f_;  // eq. (4)
    out.driven[j] = true;
    if (!std::isfinite(tau) || !std::isfinite(df)) {
      out.tau_nm[j] = 0.0;
      return zmpctl::Status::not_finite;
    }
    out.tau_nm[j] = tau;
    tau_f_ += df * dt_s();  // eq. (8), discrete integrator over one control period
    return zmpctl::Status::ok;
  }

  std::size_t resolve_cell(const std::string& name, const char* key, std::size_t foot, bool toe) const {
    const auto& model = this->model();
    const std::string at = setup().params_pointer(std::string("/") + key);
    if (!name.empty()) return setup().cell(name, at);
    if (foot == zmpctl::RobotModel::npos)
      setup().fail(at, "no default load cell: joint \"" + model.joints()[joint()].name + "\" attaches no foot",
                   "a load-cell name", "\"\"", "name the cell explicitly");
    return toe ? model.feet()[foot].inner_cell : model.feet()[foot].outer_cell;
  }

  /// I, A·L and ℓ from the model in its reference pose (all link poses identity): the part
  /// that the ankle moves is the side of the joint away from its foot.
  zmpctl::cop_balance::Plant model_plant(std::size_t foot) const {
    const auto& model = this->model();
    const auto& environment = setup().environment();
    const std::size_t j = joint();
    const zmpctl::Joint& jt = model.joints()[j];
    const bool child_side = !(foot != zmpctl::RobotModel::npos && model.feet()[foot].link == jt.child);
    zmpctl::LinkPoses poses{};
    const auto sub = zmpctl::subtree_inertia(model, j, child_side, poses, jt.anchor_m);

    zmpctl::Vec2 load = sub.mass_kg * environment.gravity_vector();
    const std::size_t ext = model.link_index(environment.external_force_link);
    if (ext != zmpctl::RobotModel::npos && zmpctl::in_child_subtree(model, j, ext) == child_side)
      load = load + environment.external_force_n;
    const zmpctl::Vec2 arm = sub.com_m - jt.anchor_m;
    zmpctl::cop_balance::Plant p;
    p.inertia_kgm2 = sub.inertia_about_point_kgm2;
    p.al_nm = std::sqrt(zmpctl::dot(load, load)) * std::sqrt(zmpctl::dot(arm, arm));  // eq. (2)
    const zmpctl::Vec2 th = model.load_cells()[toe_].position_m - model.load_cells()[heel_].position_m;
    p.half_length_m = 0.5 * std::sqrt(zmpctl::dot(th, th));
    return p;
  }

  Params params_;
  zmpctl::cop_balance::Plant plant_{};
  std::size_t toe_ = 0, heel_ = 0;
  double theta_d_ = 0.0;  // θ_d, latched at start
  double tau_f_ = 0.0;    // τ_f of eq. (8), N·s
};

}  // namespace

ZMPCTL_PLUGIN(zmpctl::ControlLaw, CopBalanceLaw,
              (zmpctl_plugin_descriptor{zmpctl::kPluginAbiVersion, sizeof(zmpctl_plugin_descriptor), "cop_balance",
                                        "law", "1.0.0",
                                        "ankle CoP balance, eq. (4): tau = -Kd theta' + Kp (theta_d - theta) + Kf "
                                        "int (F_H - F_T) dt, with the stability check (5)-(7)",
                                        kSchema, R"(["bumpless_start", "stability_check"])"}))
