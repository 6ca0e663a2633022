// Control law "cop_weight_shift": the double-support weight shift of paper Sec. III-B,
//   τ_φ = −K_d φ' + K_p(φ_d − φ) + K_f τ_f,   τ_f' = P_d − P                     eq. (26)
// (sign of the integrand as in (26)/(46), not (41)/(43); docs/model.md §3.1, §8.5), distributed to
// the four joints [RA, RH, LH, LA] through the Jacobian of eq. (33)–(36) so that Jᵀτ = τ_φ
// (eq. (37)), either by the paper-literal generalised inverse of eq. (38) with p = 0 or by the
// load-weighted hip solution "HIPW" of docs/model.md §3.2 (the default), or by "gravity_loaded"
// (docs/model.md §3.4): the closed-chain holding torques that carry each leg's own weight and
// the share of the total weight P_d gives its foot, plus HIPW of the rest of τ_φ.
//
// φ and φ' come from the State (eq. (25), computed by the estimator), P is state.cop_m and P_d
// the reference channel "cop". The chain geometry (ℓ_B, L, x_f) is read from the robot model.
// configure() also checks that the model's joint angles are the paper's (docs/model.md §2.2): the
// reference-pose angles match the anchors, and moving along J keeps the chain closed. The joints
// may be listed [RA, RH, LH, LA] or, mirrored, [LA, LH, RH, RA]; the law uses the paper's order.
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "zmpctl/laws/weight_shift_math.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/kinematics.hpp"
#include "zmpctl/law.hpp"
#include "zmpctl/plugin.hpp"
#include "zmpctl/plugin_params.hpp"

namespace {

using zmpctl::params::bad;
using zmpctl::params::num;
using zmpctl::params::read_number;

namespace ws = zmpctl::weight_shift;
using zmpctl::ConfigError;
using zmpctl::ConfigIssue;
using zmpctl::RobotModel;
using zmpctl::Vec2;

constexpr const char* kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "kd": {"type": "number", "minimum": 0, "maximum": 100000, "default": 5,
           "description": "K_d of eq. (26), damping on the sway rate phi', N m s/rad"},
    "kp": {"type": "number", "minimum": 0, "maximum": 100000, "default": 10,
           "description": "K_p of eq. (26), stiffness about phi_d (phi at phase entry), N m/rad"},
    "kf": {"type": "number", "minimum": 0, "maximum": 1000000, "default": 100,
           "description": "K_f of eq. (26), gain on tau_f = integral of (P_d - P) dt, N m per (m s)"},
    "distribution": {"type": "string", "enum": ["hip_weighted", "pseudo_inverse", "gravity_loaded"], "maxLength": 32,
                     "default": "hip_weighted",
                     "description": "solution of J^T tau = tau_phi (eq. (37)): hip_weighted = ankle torques 0, hips weighted by the expected foot loads (docs/model.md 3.2); pseudo_inverse = eq. (38) with p = 0; gravity_loaded = ankle torques 0, hips hold each leg against its own weight and its foot's share (by P_d) of the total weight, plus hip_weighted for the rest of tau_phi (docs/model.md 3.4)"},
    "w_min": {"type": "number", "exclusiveMinimum": 0, "maximum": 1, "default": 0.02,
              "description": "lower clip of the hip_weighted foot-load weights w_R, w_L (docs/model.md 3.2), dimensionless"},
    "null_space_blend_s": {"type": "number", "minimum": 0, "maximum": 60, "default": 0,
              "description": "bumpless transfer of the internal (null-space) torques: at phase entry the difference between the last applied joint torques and this law's distribution (a null-space vector of J^T, it does not change tau_phi) is added and decays with this time constant, s; 0 = off. With real contacts it keeps a lightly loaded landed foot's leg supported while the weight shift loads it"}
  }
})json";

enum class Distribution { hip_weighted, pseudo_inverse, gravity_loaded };

struct Params {
  ws::Gains gains;
  Distribution distribution;
  double w_min;
  double null_space_blend_s;
};

// Every key is present: the host fills the schema's defaults.
Params parse(const nlohmann::json& j) {
  Params p;
  p.gains.kd = read_number(j, "kd");
  p.gains.kp = read_number(j, "kp");
  p.gains.kf = read_number(j, "kf");
  p.w_min = read_number(j, "w_min");
  p.null_space_blend_s = read_number(j, "null_space_blend_s");
  if (!(p.w_min > 0.0 && p.w_min <= 1.0)) bad("/w_min", "bad value", "0 < w_min <= 1", j.at("w_min"));
  const auto& v = zmpctl::params::required(j, "distribution");
  if (v == "hip_weighted") p.distribution = Distribution::hip_weighted;
  else if (v == "pseudo_inverse") p.distribution = Distribution::pseudo_inverse;
  else if (v == "gravity_loaded") p.distribution = Distribution::gravity_loaded;
  else bad("/distribution", "unknown distribution", "\"hip_weighted\", \"pseudo_inverse\" or \"gravity_loaded\"", v);
  return p;
}

double norm(Vec2 v) { return std::sqrt(zmpctl::dot(v, v)); }

/// Difference of two angles, wrapped to (−π, π].
double angle_diff(double a, double b) { return std::remainder(a - b, 2.0 * std::numbers::pi); }

constexpr std::array<const char*, 4> kRole = {"right ankle (RA)", "right hip (RH)", "left hip (LH)", "left ankle (LA)"};
constexpr std::array<std::string_view, 1> kReferences = {"cop"};
constexpr const char* kOrderHint =
    "list the joints in the paper's order [RA, RH, LH, LA], e.g. "
    "[\"right_ankle\", \"right_hip\", \"left_hip\", \"left_ankle\"]";
constexpr zmpctl::LawTraits kTraits{"cop_weight_shift", 4, "4 joints [right ankle, right hip, left hip, left ankle]",
                                    kOrderHint, kReferences};

class CopWeightShiftLaw final : public zmpctl::ControlLaw {
 public:
  explicit CopWeightShiftLaw(const nlohmann::json& params) : ControlLaw(kTraits), params_(parse(params)) {}

 private:
  void do_configure() override {
    const RobotModel& model = this->model();
    const zmpctl::PluginSetup& ctx = setup();
    const std::string at = ctx.pointer() + "/joints";
    const std::string order_hint = kOrderHint;
    for (std::size_t k = 0; k < 4; ++k) joint_[k] = joints()[k];
    // The chain may also be listed from the left ankle ([LA, LH, RH, RA], e.g. by a mirrored
    // phase template that swaps "left"/"right"): the law works in the ground frame (x toward the
    // left foot), so it restores the paper's order from the anchors.
    if (anchor(model, 0).x > anchor(model, 3).x) {
      std::swap(joint_[0], joint_[3]);
      std::swap(joint_[1], joint_[2]);
    }
    check_chain(ctx, at, order_hint);
    read_geometry(ctx, at);
    check_reference_angles(ctx, at);
    check_closure(ctx, at);
    // For the start from rest (below): the loads that act on the model.
    gravity_ = ctx.environment().gravity_vector();
    external_force_ = ctx.environment().external_force_n;
    external_link_ = model.link_index(ctx.environment().external_force_link);
  }

  void do_start(const zmpctl::State& state, const zmpctl::JointTorques& previous) noexcept override {
    const auto& g = params_.gains;
    const ws::Vec4 jac = ws::jacobian(geometry_, gather(state.theta_rad));
    // τ_φ applied on the last tick, eq. (37); joints without a finite previous torque count 0.
    double tau_phi_prev = 0.0;
    for (std::size_t k = 0; k < 4; ++k) {
      const double t = previous.tau_nm[joint_[k]];
      if (std::isfinite(t)) tau_phi_prev += jac[k] * t;
    }
    if (!std::isfinite(tau_phi_prev)) tau_phi_prev = 0.0;
    // Start of a run: no law has applied a torque to these joints yet, and the robot stands at
    // rest in its initial posture. Continue from the generalised force that holds it there,
    // τ_φ = −Q_φ(φ0) = dV/dφ (docs/model.md §3.3: τ_f0 = −Q_φ(φ0)/K_f), instead of from zero.
    bool any_applied = false;
    for (std::size_t k = 0; k < 4; ++k)
      any_applied = any_applied || previous.driven[joint_[k]] || previous.tau_nm[joint_[k]] != 0.0;
    if (!any_applied) tau_phi_prev = holding_tau_phi(state, jac);
    const double phi = std::isfinite(state.phi_rad) ? state.phi_rad : 0.0;
    const double phi_dot = std::isfinite(state.phi_dot_radps) ? state.phi_dot_radps : 0.0;
    // Bumpless start (docs/model.md §3.1 REC): φ_d = φ, so the K_p term vanishes and
    // τ_φ(t0) = −K_d φ' + K_f τ_f = τ_φ,prev.
    phi_d_ = phi;
    tau_f_ = 0.0;
    if (g.kf > 0.0) tau_f_ = (tau_phi_prev + g.kd * phi_dot) / g.kf;
    else if (g.kp > 0.0) phi_d_ = phi + (tau_phi_prev + g.kd * phi_dot) / g.kp;
    cop_ref_m_ = state.cop_valid && std::isfinite(state.cop_m) ? state.cop_m : 0.0;
    for (std::size_t k = 0; k < 4; ++k) {
      const double t = previous.tau_nm[joint_[k]];
      previous_[k] = std::isfinite(t) ? t : 0.0;
    }
    blend_ = {};
    t0_s_ = state.t_s;
    first_tick_ = true;
  }

  zmpctl::Status do_update(const zmpctl::State& state, std::span<const zmpctl::RefSample> refs,
                           zmpctl::JointTorques& out) noexcept override {
    zmpctl::Status status = zmpctl::Status::ok;
    if (!refs.empty()) cop_ref_m_ = refs[0].value;  // P_d; held at its last value otherwise
    else status = zmpctl::Status::not_configured;
    const auto& g = params_.gains;
    const double p_d = cop_ref_m_;
    const ws::Vec4 jac = ws::jacobian(geometry_, gather(state.theta_rad));  // eq. (33)–(36)
    const double tau_phi = -g.kd * state.phi_dot_radps + g.kp * (phi_d_ - state.phi_rad) + g.kf * tau_f_;  // eq. (26)
    const ws::HipWeights w = ws::hip_weights(geometry_.half_stance_m, p_d, params_.w_min);
    ws::Vec4 tau_dist{};
    switch (params_.distribution) {
      case Distribution::hip_weighted:
        tau_dist = ws::hip_weighted(jac, tau_phi, w);
        break;
      case Distribution::pseudo_inverse:
        tau_dist = ws::pseudo_inverse(jac, tau_phi);
        break;  // eq. (38), p = 0
      case Distribution::gravity_loaded:
        tau_dist = ws::gravity_loaded(jac, tau_phi, w, holding_torques(state.theta_rad, p_d));  // eq. (S5)
        break;
    }
    ws::Vec4 tau = tau_dist;
    // Bumpless null-space transfer: b = τ_prev − τ_dist(τ_φ,prev) satisfies Jᵀb = 0 at entry.
    if (params_.null_space_blend_s > 0.0) {
      if (first_tick_)
        for (std::size_t k = 0; k < 4; ++k) blend_[k] = previous_[k] - tau_dist[k];
      const double decay = std::exp(-(state.t_s - t0_s_) / params_.null_space_blend_s);
      for (std::size_t k = 0; k < 4; ++k) tau[k] += decay * blend_[k];
    }
    first_tick_ = false;
    bool finite = std::isfinite(p_d);
    for (double t : tau) finite = finite && std::isfinite(t);
    for (std::size_t k = 0; k < 4; ++k) {
      out.driven[joint_[k]] = true;
      out.tau_nm[joint_[k]] = finite ? tau[k] : 0.0;
    }
    if (!finite) return zmpctl::Status::not_finite;
    // eq. (26): τ_f' = P_d − P over one control period; held while the CoP is undefined.
    if (state.cop_valid && std::isfinite(state.cop_m)) tau_f_ += (p_d - state.cop_m) * dt_s();
    return status;
  }

  ws::Vec4 previous_{};  // torques applied on the tick before entry
  ws::Vec4 blend_{};     // null-space bias, decays with null_space_blend_s
  double t0_s_ = 0.0;
  bool first_tick_ = false;

  ws::Vec4 gather(const std::array<double, zmpctl::kMaxJoints>& v) const noexcept {
    return {v[joint_[0]], v[joint_[1]], v[joint_[2]], v[joint_[3]]};
  }

  const Vec2& anchor(const RobotModel& model, std::size_t k) const { return model.joints()[joint_[k]].anchor_m; }

  /// RA–RH share the right leg, RH–LH the body, LH–LA the left leg; the feet are the other
  /// links of RA and LA; the right ankle lies toward −x (docs/model.md §0).
  void check_chain(const zmpctl::PluginSetup& ctx, const std::string& at, const std::string& hint) {
    const RobotModel& model = ctx.model();
    auto shared = [&](std::size_t a, std::size_t b) {
      const auto& ja = model.joints()[joint_[a]];
      const auto& jb = model.joints()[joint_[b]];
      if (ja.parent == jb.parent || ja.parent == jb.child) return ja.parent;
      if (ja.child == jb.parent || ja.child == jb.child) return ja.child;
      return RobotModel::npos;
    };
    const std::array<std::size_t, 3> link = {shared(0, 1), shared(1, 2), shared(2, 3)};
    const std::array<const char*, 3> what = {"the right leg", "the body", "the left leg"};
    for (std::size_t k = 0; k < 3; ++k)
      if (link[k] == RobotModel::npos)
        throw ConfigError(
            ConfigIssue{ctx.file(), at, "joints are not the closed chain of Fig. 3",
                        std::string(kRole[k]) + " and " + kRole[k + 1] + " sharing a link (" + what[k] + ")",
                        "\"" + model.joints()[joint_[k]].name + "\" and \"" + model.joints()[joint_[k + 1]].name +
                            "\" share no link",
                        hint});
    auto other = [&](std::size_t k, std::size_t l) {
      const auto& j = model.joints()[joint_[k]];
      return j.parent == l ? j.child : j.parent;
    };
    foot_link_[0] = other(0, link[0]);
    foot_link_[1] = other(3, link[2]);
    leg_link_ = {link[0], link[2]};
    if (anchor(model, 0).x >= anchor(model, 3).x)
      throw ConfigError(ConfigIssue{
          ctx.file(), at, "the first joint must be the right ankle",
          "the right ankle at smaller x than the left ankle (x points to the robot's left, docs/model.md 0)",
          "\"" + model.joints()[joint_[0]].name + "\" at x = " + num(anchor(model, 0).x) + " m, \"" +
              model.joints()[joint_[3]].name + "\" at x = " + num(anchor(model, 3).x) + " m",
          hint});
  }

  /// ℓ_B, L, x_f from the anchors in the reference pose (docs/model.md §2.1).
  void read_geometry(const zmpctl::PluginSetup& ctx, const std::string& at) {
    const RobotModel& model = ctx.model();
    const double half_body = 0.5 * norm(anchor(model, 2) - anchor(model, 1));
    const double leg_r = norm(anchor(model, 1) - anchor(model, 0));
    const double leg_l = norm(anchor(model, 2) - anchor(model, 3));
    const double half_stance = 0.5 * norm(anchor(model, 3) - anchor(model, 0));
    if (!(half_body > 1e-6 && leg_r > 1e-6 && leg_l > 1e-6 && half_stance > 1e-6))
      throw ConfigError(ConfigIssue{
          ctx.file(), at, "degenerate chain geometry in the robot model", "l_B, L, x_f > 0",
          "l_B = " + num(half_body) + ", L = " + num(leg_r) + "/" + num(leg_l) + ", x_f = " + num(half_stance) + " m",
          "check the joint anchors"});
    if (std::abs(leg_r - leg_l) > 1e-6 * std::max(leg_r, leg_l))
      throw ConfigError(ConfigIssue{
          ctx.file(), at, "the legs differ in length; eq. (35) assumes one L", "equal ankle-to-hip distances",
          "right " + num(leg_r) + " m, left " + num(leg_l) + " m", "check the ankle and hip anchors"});
    geometry_ = {half_body, 0.5 * (leg_r + leg_l), half_stance};
  }

  /// θ at q = 0 must be the paper's angles of the reference pose, from the anchors
  /// (docs/model.md §2.2: θ_RA = −a_R, θ_LA = a_L, θ_RH = π/2 + a_B − a_R, θ_LH = π/2 − a_B + a_L).
  void check_reference_angles(const zmpctl::PluginSetup& ctx, const std::string& at) const {
    const RobotModel& model = ctx.model();
    const Vec2 ra = anchor(model, 0), rh = anchor(model, 1), lh = anchor(model, 2), la = anchor(model, 3);
    const double a_r = std::atan2(-(rh.x - ra.x), rh.y - ra.y);
    const double a_l = std::atan2(-(lh.x - la.x), lh.y - la.y);
    const double a_b = std::atan2(lh.y - rh.y, lh.x - rh.x);
    const double half_pi = 0.5 * std::numbers::pi;
    const ws::Vec4 expected = {-a_r, half_pi + a_b - a_r, half_pi - a_b + a_l, a_l};
    for (std::size_t k = 0; k < 4; ++k) {
      const auto& j = model.joints()[joint_[k]];
      const double found = j.theta_from_q(0.0);
      if (std::abs(angle_diff(found, expected[k])) > 1e-6)
        throw ConfigError(ConfigIssue{
            ctx.file(), at + "/" + std::to_string(k),
            "joint \"" + j.name + "\" (" + kRole[k] + ") does not measure the paper's angle",
            "theta = " + num(expected[k]) + " rad at q = 0 (reference pose, docs/model.md 2.2)",
            "angle_offset_rad = " + num(found), "fix angle_offset_rad of \"" + j.name + "\" in the robot file"});
    }
  }

  /// Moving θ along J (eq. (27)) from the reference pose must keep the left foot where it is
  /// when the kinematics start from the right foot: this checks every angle_sign.
  void check_closure(const zmpctl::PluginSetup& ctx, const std::string& at) const {
    const RobotModel& model = ctx.model();
    std::array<double, zmpctl::kMaxJoints> theta0{};
    for (std::size_t j = 0; j < model.joints().size() && j < theta0.size(); ++j)
      theta0[j] = model.joints()[j].theta_from_q(0.0);
    const ws::Vec4 jac = ws::jacobian(geometry_, gather(theta0));
    constexpr double kEps = 1e-5;  // rad of φ; the loop then stays closed to O(kEps²)
    auto gap = [&](const ws::Vec4& direction) {
      std::array<double, zmpctl::kMaxJoints> theta = theta0;
      for (std::size_t k = 0; k < 4; ++k) theta[joint_[k]] += kEps * direction[k];
      zmpctl::LinkPoses poses{};
      zmpctl::forward_kinematics(model, foot_link_[0], zmpctl::Pose2{},
                                 std::span<const double>(theta.data(), model.joints().size()), poses);
      const zmpctl::Pose2& left = poses[foot_link_[1]];  // identity when closed
      return norm(left.position) + geometry_.leg_m * std::abs(left.angle_rad);
    };
    const double tolerance = 1e-3 * kEps * geometry_.leg_m;
    const double g = gap(jac);
    if (g <= tolerance) return;
    std::string culprit;
    for (std::size_t k = 0; k < 4 && culprit.empty(); ++k) {
      ws::Vec4 flipped = jac;
      flipped[k] = -flipped[k];
      if (gap(flipped) <= tolerance) culprit = model.joints()[joint_[k]].name;
    }
    throw ConfigError(ConfigIssue{
        ctx.file(), at, "the joint angle signs do not match the paper's (docs/model.md 2.2)",
        "moving along J of eq. (33) keeps the left foot fixed to O(eps^2)",
        "a step of " + num(kEps) + " rad in phi moves the left foot by " + num(g) + " m",
        culprit.empty() ? "check angle_sign of the four joints in the robot file (docs/model.md 2.2 hinge table)"
                        : "angle_sign of \"" + culprit + "\" looks inverted (docs/model.md 2.2 hinge table)"});
  }

  /// τ_s of docs/model.md §3.4 (eq. (S1)–(S4)) at the angles @p theta: both feet flat, the
  /// ground reactions R_R = −w_R W, R_L = −w_L W with W the total external load (every link's
  /// weight and the external force) and w the load split of P_d (unclipped below: w ∈ [0, 1],
  /// w_R + w_L = 1 while |P_d| ≤ x_f), zero ankle torques. Positions from the open chain rooted
  /// at the right foot, whose flat pose is the ground frame (gravity_ is given in it).
  /// Each leg is taken as one link; a link hanging off a leg would be carried through the body.
  ws::Vec4 holding_torques(const std::array<double, zmpctl::kMaxJoints>& theta, double p_d) const noexcept {
    const RobotModel& m = model();
    zmpctl::LinkPoses poses{};
    zmpctl::forward_kinematics(m, foot_link_[0], zmpctl::Pose2{},
                               std::span<const double>(theta.data(), m.joints().size()), poses);
    Vec2 total{};  // W
    for (const auto& link : m.links()) total = total + link.mass_kg * gravity_;
    if (external_link_ != RobotModel::npos) total = total + external_force_;
    const ws::HipWeights share = ws::hip_weights(geometry_.half_stance_m, p_d, 0.0);  // eq. (S1)
    auto on_link = [&](std::size_t i) {
      Vec2 f = m.links()[i].mass_kg * gravity_;
      if (i == external_link_) f = f + external_force_;
      return f;
    };
    auto planar = [](Vec2 v) { return ws::Planar{v.x, v.y}; };
    auto leg = [&](std::size_t side, double w) {
      const std::size_t l = leg_link_[side];
      const auto& ankle = m.joints()[joint_[side == 0 ? 0 : 3]];
      const auto& hip = m.joints()[joint_[side == 0 ? 1 : 2]];
      const Vec2 foot_on_leg = on_link(foot_link_[side]) - w * total;  // eq. (S2)
      return ws::LegLoad{planar(poses[l].apply(ankle.anchor_m)), planar(poses[l].apply(hip.anchor_m)),
                         planar(poses[l].apply(m.links()[l].com_m)), planar(foot_on_leg), planar(on_link(l))};
    };
    return ws::holding_torques(leg(0, share.right), leg(1, share.left));
  }

  /// Potential energy of gravity and the constant external force at the angles @p theta, with
  /// the right foot as base (its pose does not matter for differences). No allocation.
  double potential(const std::array<double, zmpctl::kMaxJoints>& theta) const noexcept {
    const RobotModel& m = model();
    zmpctl::LinkPoses poses{};
    zmpctl::forward_kinematics(m, foot_link_[0], zmpctl::Pose2{},
                               std::span<const double>(theta.data(), m.joints().size()), poses);
    double v = 0.0;
    for (std::size_t i = 0; i < m.links().size(); ++i)
      v -= m.links()[i].mass_kg * zmpctl::dot(gravity_, poses[i].apply(m.links()[i].com_m));
    if (external_link_ != RobotModel::npos)
      v -= zmpctl::dot(external_force_, poses[external_link_].apply(m.links()[external_link_].com_m));
    return v;
  }

  /// τ_φ that holds the robot at rest: by virtual work along the closed chain (eq. (37)),
  /// τ_φ = dV/dφ = Σ_k ∂V/∂θ_k · J_k, the partials by central differences of the open chain
  /// rooted at the right foot (the welded left foot does not move along J, so its own terms
  /// cancel in the sum).
  double holding_tau_phi(const zmpctl::State& state, const ws::Vec4& jac) const noexcept {
    std::array<double, zmpctl::kMaxJoints> th = state.theta_rad;
    constexpr double kH = 1e-6;
    double dv = 0.0;
    for (std::size_t k = 0; k < 4; ++k) {
      const std::size_t j = joint_[k];
      const double t0 = th[j];
      th[j] = t0 + kH;
      const double vp = potential(th);
      th[j] = t0 - kH;
      const double vm = potential(th);
      th[j] = t0;
      dv += (vp - vm) / (2.0 * kH) * jac[k];
    }
    return std::isfinite(dv) ? dv : 0.0;
  }

  Params params_;
  Vec2 gravity_{}, external_force_{};
  std::size_t external_link_ = RobotModel::npos;
  ws::Geometry geometry_{};
  std::array<std::size_t, 4> joint_{};      // model joint indices of [RA, RH, LH, LA]
  std::array<std::size_t, 2> foot_link_{};  // right, left foot links
  std::array<std::size_t, 2> leg_link_{};   // right, left leg links
  double phi_d_ = 0.0;                      // φ_d, latched at start
  double tau_f_ = 0.0;                      // τ_f of eq. (26), m·s
  double cop_ref_m_ = 0.0;                  // last P_d
};

}  // namespace

ZMPCTL_PLUGIN(zmpctl::ControlLaw, CopWeightShiftLaw,
              (zmpctl_plugin_descriptor{
                  zmpctl::kPluginAbiVersion, sizeof(zmpctl_plugin_descriptor), "cop_weight_shift", "law", "1.0.0",
                  "double-support weight shift, eq. (26): tau_phi = -Kd phi' + Kp (phi_d - phi) + Kf "
                  "int (P_d - P) dt, distributed to [RA, RH, LH, LA] by eq. (33)-(38)",
                  kSchema, R"(["bumpless_start", "cop_reference", "torque_distribution"])"}))
