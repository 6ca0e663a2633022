// Control law "joint_pd": PD on one joint with reference-velocity feed-forward,
//   τ = K_p(θ_ref − θ) + K_d(θ_ref' − θ')          (docs/model.md §4.1, hip PD of Sec. IV-C/IV-E)
// or, without feed-forward, τ = K_p(θ_ref − θ) − K_d θ'. Optionally adds the "nonlinear
// compensation" of Sec. IV-E as a static gravity (+ constant external force) compensation:
// the torque that holds the links on the far side of the joint from base_link, evaluated each
// tick at the measured posture by forward kinematics from base_link at its reference pose.
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "zmpctl/error.hpp"
#include "zmpctl/kinematics.hpp"
#include "zmpctl/law.hpp"
#include "zmpctl/plugin.hpp"
#include "zmpctl/plugin_params.hpp"

namespace {

using zmpctl::params::read_boolean;
using zmpctl::params::read_number;
using zmpctl::params::read_object;
using zmpctl::params::read_text;

using zmpctl::RobotModel;
using zmpctl::Vec2;

constexpr const char* kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "kp": {"type": "number", "minimum": 0, "maximum": 1000000, "default": 500,
           "description": "K_p, stiffness on theta_ref - theta, N m/rad"},
    "kd": {"type": "number", "minimum": 0, "maximum": 100000, "default": 100,
           "description": "K_d, damping on theta_ref' - theta' (or on -theta' without feed-forward), N m s/rad"},
    "bumpless": {"type": "boolean", "default": false,
                 "description": "true: at phase entry the torque continues from the last applied one. The difference to the PD torque at entry splits in two: the part the damping on the measured rate makes (Kd theta'(t0)) fades out with bumpless_rate_tau_s, so a joint moving at entry is braked smoothly, not pushed for the whole phase; the rest is kept as a bias (it carries e.g. the gravity load into a hold). false: plain PD"},
    "bumpless_tau_s": {"type": "number", "minimum": 0, "maximum": 60, "default": 0,
                       "description": "time constant with which the bumpless bias decays to zero, s; 0 = the bias is held for the whole phase"},
    "bumpless_rate_tau_s": {"type": "number", "minimum": 0, "maximum": 60, "default": 0.05,
                            "description": "time constant with which the rate part of the bumpless bias, Kd theta'(t0), fades, s; 0 = braking at once"},
    "feedforward": {"type": "boolean", "default": true,
                    "description": "true: the D term acts on the rate error theta_ref' - theta' (docs/model.md 4.1); false: tau = Kp e - Kd theta'"},
    "gravity_compensation": {
      "type": "object",
      "additionalProperties": false,
      "default": {"enabled": false, "base_link": ""},
      "description": "add the static torque (N m) that holds, against gravity and the constant external force, the links on the far side of the joint from base_link, at the measured posture",
      "properties": {
        "enabled": {"type": "boolean", "default": false,
                    "description": "add the gravity (and external force) compensation torque"},
        "base_link": {"type": "string", "maxLength": 128, "default": "",
                      "description": "link assumed at its reference pose for the kinematics (e.g. the stance foot or the body); required when enabled"}
      }
    }
  }
})json";

struct GravityCompensation {
  bool enabled;
  std::string base_link;
};

struct Params {
  double kp;  // N·m/rad
  double kd;  // N·m·s/rad
  bool feedforward;
  bool bumpless;
  double bumpless_tau_s;
  double bumpless_rate_tau_s;
  GravityCompensation gravity;
};

// Every key is present: the host fills the schema's defaults.
Params parse(const nlohmann::json& j) {
  Params p;
  p.kp = read_number(j, "kp");
  p.kd = read_number(j, "kd");
  p.feedforward = read_boolean(j, "feedforward");
  p.bumpless = read_boolean(j, "bumpless");
  p.bumpless_tau_s = read_number(j, "bumpless_tau_s");
  p.bumpless_rate_tau_s = read_number(j, "bumpless_rate_tau_s");
  const auto& g = read_object(j, "gravity_compensation");
  p.gravity.enabled = read_boolean(g, "enabled", "/gravity_compensation");
  p.gravity.base_link = read_text(g, "base_link", "/gravity_compensation");
  return p;
}

constexpr std::array<std::string_view, 1> kReferences = {"angle"};
constexpr zmpctl::LawTraits kTraits{"joint_pd", 1, "one model joint", "use one joint_pd law per joint", kReferences};

class JointPdLaw final : public zmpctl::ControlLaw {
 public:
  explicit JointPdLaw(const nlohmann::json& params) : ControlLaw(kTraits), params_(parse(params)) {}

 private:
  void do_configure() override {
    if (params_.gravity.enabled) configure_gravity();
  }

  void do_start(const zmpctl::State& state, const zmpctl::JointTorques& previous) noexcept override {
    const std::size_t j = joint();
    hold_ = {state.theta_rad[j], 0.0};  // used only if no reference sample arrives
    previous_tau_ = previous.tau_nm[j];
    t0_s_ = state.t_s;
    bias_ = 0.0;
    rate_bias_ = 0.0;
    first_tick_ = true;
  }

  zmpctl::Status do_update(const zmpctl::State& state, std::span<const zmpctl::RefSample> refs,
                           zmpctl::JointTorques& out) noexcept override {
    const std::size_t j = joint();
    zmpctl::Status status = zmpctl::Status::ok;
    if (refs.empty()) status = zmpctl::Status::not_configured;
    const zmpctl::RefSample ref = refs.empty() ? hold_ : refs[0];
    const double theta = state.theta_rad[j];
    const double theta_dot = state.theta_dot_radps[j];
    double tau = params_.kp * (ref.value - theta) +
                 (params_.feedforward ? params_.kd * (ref.rate - theta_dot) : -params_.kd * theta_dot);
    if (params_.gravity.enabled) tau += gravity_torque(state);
    // Bumpless transfer: the first tick continues from the torque applied last tick. The part
    // of the difference that the damping on the measured rate makes, Kd θ'(t0), fades out
    // (bumpless_rate_tau_s): held for the phase it would push the joint on by Kd θ'(t0)/Kp
    // (the swing hip enters a hold at the seek rate, 0.1 rad/s: 10 N m, 20 mrad, pressing
    // the landed foot); dropped at once it would kick the leg off the ground.
    if (first_tick_) {
      if (params_.bumpless && std::isfinite(previous_tau_)) {
        rate_bias_ = params_.kd * theta_dot;
        bias_ = previous_tau_ - tau - rate_bias_;
      }
      first_tick_ = false;
    }
    const double age = state.t_s - t0_s_;
    tau += params_.bumpless_tau_s > 0.0 ? bias_ * std::exp(-age / params_.bumpless_tau_s) : bias_;
    if (rate_bias_ != 0.0)
      tau += params_.bumpless_rate_tau_s > 0.0 ? rate_bias_ * std::exp(-age / params_.bumpless_rate_tau_s)
                                               : (age > 0.0 ? 0.0 : rate_bias_);  // 0: only the first tick
    out.driven[j] = true;
    if (!std::isfinite(tau)) {
      out.tau_nm[j] = 0.0;
      return zmpctl::Status::not_finite;
    }
    out.tau_nm[j] = tau;
    return status;
  }

  void configure_gravity() {
    const RobotModel& model = this->model();
    const zmpctl::PluginSetup& ctx = setup();
    const std::string at = ctx.params_pointer("/gravity_compensation/base_link");
    const std::string& name = params_.gravity.base_link;
    if (name.empty()) {
      std::string links;
      for (const auto& l : model.links()) links += (links.empty() ? "" : ", ") + l.name;
      ctx.fail(at, "gravity compensation needs a base link", "one of: " + links, "\"\"",
               "name the link held fixed (the stance foot, or the body for a swing hip)");
    }
    base_ = ctx.link(name, at);
    far_is_child_ = !zmpctl::in_child_subtree(model, joint(), base_);
    const zmpctl::Environment& env = ctx.environment();
    gravity_ = env.gravity_vector();
    external_force_ = env.external_force_n;
    external_link_ = model.link_index(env.external_force_link);
    external_on_far_side_ = external_link_ != RobotModel::npos &&
                            (external_force_.x != 0.0 || external_force_.y != 0.0) &&
                            zmpctl::in_child_subtree(model, joint(), external_link_) == far_is_child_;
  }

  /// Static torque τ (conjugate to θ) that holds the far side: it must receive −M, M being the
  /// moment of gravity (and the external force) about the joint. The hinge applies +u to the
  /// child and −u to the parent, and u = s·τ for θ = s·q + c (model.hpp, docs/model.md §2.2).
  double gravity_torque(const zmpctl::State& state) const noexcept {
    const RobotModel& m = model();
    const std::size_t j = joint();
    zmpctl::LinkPoses poses{};
    zmpctl::forward_kinematics(m, base_, zmpctl::Pose2{},
                               std::span<const double>(state.theta_rad.data(), m.joints().size()), poses);
    const zmpctl::Joint& jt = m.joints()[j];
    const Vec2 a = poses[jt.child].apply(jt.anchor_m);
    const auto far = zmpctl::subtree_inertia(m, j, far_is_child_, poses, a);
    double moment = zmpctl::cross(far.com_m - a, far.mass_kg * gravity_);
    if (external_on_far_side_)
      moment += zmpctl::cross(poses[external_link_].apply(m.links()[external_link_].com_m) - a, external_force_);
    const double u = far_is_child_ ? -moment : moment;
    return u / jt.angle_sign;
  }

  Params params_;
  zmpctl::RefSample hold_{};
  // Gravity compensation (configured only when enabled).
  std::size_t base_ = 0;
  bool far_is_child_ = true;
  Vec2 gravity_{};
  Vec2 external_force_{};
  std::size_t external_link_ = RobotModel::npos;
  bool external_on_far_side_ = false;
  bool first_tick_ = false;
  double previous_tau_ = 0.0;
  double bias_ = 0.0;
  double rate_bias_ = 0.0;  // Kd θ'(t0), fading
  double t0_s_ = 0.0;
};

}  // namespace

ZMPCTL_PLUGIN(zmpctl::ControlLaw, JointPdLaw,
              (zmpctl_plugin_descriptor{
                  zmpctl::kPluginAbiVersion, sizeof(zmpctl_plugin_descriptor), "joint_pd", "law", "1.0.0",
                  "joint PD with reference-velocity feed-forward: tau = Kp (theta_ref - theta) + Kd "
                  "(theta_ref' - theta') [+ static gravity compensation]",
                  kSchema, R"(["feedforward", "gravity_compensation"])"}))
