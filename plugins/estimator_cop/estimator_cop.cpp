// Estimator "cop_estimator": SensorFrame → State.
//   F_all = Σ F_i                                          eq. (19)
//   P_CoP = Σ F_i x_i / F_all   (x_i: the cell's x in the reference pose)   eq. (14), (18)
//   φ = (Σ θ_plus − Σ θ_minus)/(n_plus + n_minus)          eq. (25) for plus = RA, minus = LA
// plus per-foot force / CoP / contact (with hysteresis), the support flag, a first-order
// low-pass on θ', and CoM and sole heights by forward kinematics from a foot assumed flat
// at its reference placement.
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "zmpctl/estimator.hpp"
#include "zmpctl/kinematics.hpp"
#include "zmpctl/plugin.hpp"
#include "zmpctl/plugin_params.hpp"

namespace {

using zmpctl::RobotModel;
using zmpctl::params::bad;
using zmpctl::params::read_number;
using zmpctl::params::read_object;
using zmpctl::params::read_text;

constexpr const char* kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "sway": {
      "type": "object",
      "additionalProperties": false,
      "default": {"plus": [], "minus": []},
      "description": "sway angle phi = (sum theta_plus - sum theta_minus)/(n_plus + n_minus), rad (eq. (25): plus = [right ankle], minus = [left ankle]); both lists empty: derived from the feet (right or only foot's ankle plus, left foot's ankle minus)",
      "properties": {
        "plus": {"type": "array", "maxItems": 8, "default": [],
                 "items": {"type": "string", "minLength": 1, "maxLength": 128},
                 "description": "joint names whose angles (rad) enter phi with +"},
        "minus": {"type": "array", "maxItems": 8, "default": [],
                  "items": {"type": "string", "minLength": 1, "maxLength": 128},
                  "description": "joint names whose angles (rad) enter phi with -"}
      }
    },
    "velocity_filter_hz": {"type": "number", "minimum": 0, "maximum": 100000, "default": 0,
                           "description": "cut-off of a first-order low-pass on the measured joint rates, Hz; 0: no filter"},
    "contact_on_n": {"type": "number", "minimum": 0, "maximum": 100000, "default": 2.0,
                     "description": "a foot becomes loaded when its total vertical force reaches this, N"},
    "contact_off_n": {"type": "number", "minimum": 0, "maximum": 100000, "default": 1.0,
                      "description": "a foot becomes unloaded below this, N (<= contact_on_n); below it for all cells together the CoP is held and marked invalid"},
    "kinematic_base": {"type": "string", "maxLength": 128, "default": "",
                       "description": "foot (or foot link) assumed flat at its reference placement for CoM and sole-height kinematics; empty: the model's first foot"}
  }
})json";

struct Params {
  std::vector<std::string> plus;
  std::vector<std::string> minus;
  double velocity_filter_hz;
  double contact_on_n;
  double contact_off_n;
  std::string kinematic_base;
};

std::vector<std::string> names(const nlohmann::json& sway, const char* key) {
  std::vector<std::string> out;
  const auto& a = zmpctl::params::required(sway, key, "/sway");
  const std::string at = std::string("/sway/") + key;
  if (!a.is_array() || a.size() > zmpctl::kMaxJoints) bad(at, "bad joint list", "an array of at most 8 joint names", a);
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_string()) bad(at + "/" + std::to_string(i), "bad joint name", "a string", a[i]);
    out.push_back(a[i].get<std::string>());
  }
  return out;
}

// Every key is present: the host fills the schema's defaults.
Params parse(const nlohmann::json& j) {
  Params p;
  const auto& s = read_object(j, "sway");
  p.plus = names(s, "plus");
  p.minus = names(s, "minus");
  p.velocity_filter_hz = read_number(j, "velocity_filter_hz");
  p.contact_on_n = read_number(j, "contact_on_n");
  p.contact_off_n = read_number(j, "contact_off_n");
  if (p.contact_off_n > p.contact_on_n)
    bad("/contact_off_n", "hysteresis thresholds in the wrong order", "contact_off_n <= contact_on_n",
        "contact_off_n = " + zmpctl::params::num(p.contact_off_n) +
            " > contact_on_n = " + zmpctl::params::num(p.contact_on_n));
  p.kinematic_base = read_text(j, "kinematic_base");
  return p;
}

class CopEstimator final : public zmpctl::StateEstimator {
 public:
  explicit CopEstimator(const nlohmann::json& params) : StateEstimator("cop_estimator"), params_(parse(params)) {}

 private:
  void do_configure() override {
    const RobotModel& model = this->model();
    const zmpctl::PluginSetup& ctx = setup();
    gravity_ = ctx.environment().gravity_vector();
    if (!(gravity_.y < 0.0)) gravity_ = {0.0, -1.0};  // no downward gravity: project straight down
    const std::string at = ctx.params_pointer();
    n_joints_ = model.joints().size();
    n_cells_ = model.load_cells().size();
    n_feet_ = model.feet().size();

    // Sway angle φ, eq. (25).
    n_plus_ = n_minus_ = 0;
    if (params_.plus.empty() && params_.minus.empty()) {
      derive_sway();
    } else {
      for (std::size_t i = 0; i < params_.plus.size(); ++i)
        plus_[n_plus_++] = ctx.joint(params_.plus[i], at + "/sway/plus/" + std::to_string(i));
      for (std::size_t i = 0; i < params_.minus.size(); ++i)
        minus_[n_minus_++] = ctx.joint(params_.minus[i], at + "/sway/minus/" + std::to_string(i));
    }
    const std::size_t n_sway = n_plus_ + n_minus_;
    sway_scale_ = n_sway > 0 ? 1.0 / static_cast<double>(n_sway) : 0.0;

    // Kinematic base: a foot assumed flat at its reference placement.
    if (params_.kinematic_base.empty()) {
      base_link_ = n_feet_ > 0 ? model.feet()[0].link : model.root_link();
    } else {
      std::size_t f = model.foot_index(params_.kinematic_base);
      if (f == RobotModel::npos) {
        const std::size_t l = model.link_index(params_.kinematic_base);
        for (std::size_t k = 0; k < n_feet_; ++k)
          if (model.feet()[k].link == l) f = k;
      }
      if (f == RobotModel::npos) f = ctx.foot(params_.kinematic_base, at + "/kinematic_base");  // throws
      base_link_ = model.feet()[f].link;
    }

    // Cells → feet, reference x positions (eq. (18) uses the fixed contact geometry).
    for (std::size_t i = 0; i < n_cells_; ++i) {
      const auto& cell = model.load_cells()[i];
      cell_x_[i] = cell.position_m.x;
      cell_local_[i] = cell.position_m;  // link frame = world frame in the reference pose
      cell_foot_[i] = RobotModel::npos;
      for (std::size_t f = 0; f < n_feet_; ++f)
        if (model.feet()[f].link == cell.link) cell_foot_[i] = f;
    }
    for (std::size_t f = 0; f < n_feet_; ++f) {
      foot_link_[f] = model.feet()[f].link;
      foot_side_[f] = model.feet()[f].side;
    }

    // Exact discretisation of v' = ω_c (u − v) with a zero-order hold on u.
    const double wc = 2.0 * 3.14159265358979323846 * params_.velocity_filter_hz;
    filter_gain_ = wc > 0.0 ? 1.0 - std::exp(-wc * dt_s()) : 1.0;
  }

  void do_reset(const zmpctl::SensorFrame& frame) noexcept override {
    active_base_ = base_link_;
    for (std::size_t j = 0; j < zmpctl::kMaxJoints; ++j) rate_[j] = j < n_joints_ ? frame.theta_dot_radps[j] : 0.0;
    std::array<double, zmpctl::kMaxFeet> force{};
    double total = 0.0, moment = 0.0;
    for (std::size_t i = 0; i < n_cells_; ++i) {
      total += frame.cell_force_n[i];
      moment += frame.cell_force_n[i] * cell_x_[i];
      if (cell_foot_[i] != RobotModel::npos) force[cell_foot_[i]] += frame.cell_force_n[i];
    }
    for (std::size_t f = 0; f < zmpctl::kMaxFeet; ++f) loaded_[f] = f < n_feet_ && force[f] >= params_.contact_on_n;
    cop_m_ = total >= params_.contact_off_n && total > 0.0 ? moment / total : 0.0;
    if (!std::isfinite(cop_m_)) cop_m_ = 0.0;
  }

  zmpctl::Status do_update(const zmpctl::SensorFrame& frame, zmpctl::State& out) noexcept override {
    out.t_s = frame.t_s;
    // Joint angles and (filtered) rates.
    for (std::size_t j = 0; j < zmpctl::kMaxJoints; ++j) {
      if (j < n_joints_) {
        rate_[j] += filter_gain_ * (frame.theta_dot_radps[j] - rate_[j]);
        out.theta_rad[j] = frame.theta_rad[j];
        out.theta_dot_radps[j] = rate_[j];
      } else {
        out.theta_rad[j] = 0.0;
        out.theta_dot_radps[j] = 0.0;
      }
    }

    // Forces, CoP: eq. (19), (14)/(18).
    std::array<double, zmpctl::kMaxFeet> force{}, moment_foot{};
    double total = 0.0, moment = 0.0;
    for (std::size_t i = 0; i < zmpctl::kMaxCells; ++i) {
      const double fi = i < n_cells_ ? frame.cell_force_n[i] : 0.0;
      out.cell_force_n[i] = fi;
      if (i >= n_cells_) continue;
      total += fi;
      moment += fi * cell_x_[i];
      if (cell_foot_[i] != RobotModel::npos) {
        force[cell_foot_[i]] += fi;
        moment_foot[cell_foot_[i]] += fi * cell_x_[i];
      }
    }
    out.force_total_n = total;
    const bool cop_valid = total >= params_.contact_off_n && total > 0.0;
    if (cop_valid) cop_m_ = moment / total;  // otherwise held
    out.cop_m = cop_m_;
    out.cop_valid = cop_valid;

    // Contact per foot with hysteresis, the foot's own CoP, support.
    std::size_t n_loaded = 0, last_loaded = 0;
    for (std::size_t f = 0; f < zmpctl::kMaxFeet; ++f) {
      zmpctl::FootState& fs = out.feet[f];
      if (f >= n_feet_) {
        fs = zmpctl::FootState{};
        continue;
      }
      if (loaded_[f] && force[f] < params_.contact_off_n) loaded_[f] = false;
      else if (!loaded_[f] && force[f] >= params_.contact_on_n) loaded_[f] = true;
      fs.force_n = force[f];
      fs.loaded = loaded_[f];
      fs.cop_m = loaded_[f] && force[f] > 0.0 ? moment_foot[f] / force[f] : 0.0;
      if (loaded_[f]) {
        ++n_loaded;
        last_loaded = f;
      }
    }
    out.support = support(n_loaded, last_loaded);

    // Sway angle φ and its rate, eq. (25) and (28).
    double phi = 0.0, phi_dot = 0.0;
    for (std::size_t k = 0; k < n_plus_; ++k) {
      phi += out.theta_rad[plus_[k]];
      phi_dot += out.theta_dot_radps[plus_[k]];
    }
    for (std::size_t k = 0; k < n_minus_; ++k) {
      phi -= out.theta_rad[minus_[k]];
      phi_dot -= out.theta_dot_radps[minus_[k]];
    }
    out.phi_rad = phi * sway_scale_;
    out.phi_dot_radps = phi_dot * sway_scale_;

    // CoM and sole heights from the encoders, base foot flat at its reference placement. In
    // single support the stance foot is the base (so the swing foot's height is measured from
    // the ground); in double support the last base is kept.
    if (n_loaded == 1) active_base_ = foot_link_[last_loaded];
    const RobotModel& model = this->model();
    zmpctl::forward_kinematics(model, active_base_, zmpctl::Pose2{},
                               std::span<const double>(out.theta_rad.data(), n_joints_), poses_);
    const zmpctl::Vec2 com = zmpctl::center_of_mass(model, poses_);
    out.com_x_m = com.x;
    out.com_y_m = com.y;
    // Static CoP: where the line of gravity through the CoM meets the ground (y = 0); the total
    // CoP of any held posture at rest, whatever the internal torques (eq. (14) in statics).
    out.cop_static_m = com.x - com.y * gravity_.x / gravity_.y;
    for (std::size_t f = 0; f < n_feet_; ++f) {
      const zmpctl::Pose2& pose = poses_[foot_link_[f]];
      double lowest = pose.position.y;  // a foot without cells: its frame origin
      bool any = false;
      for (std::size_t i = 0; i < n_cells_; ++i) {
        if (cell_foot_[i] != f) continue;
        const double y = pose.apply(cell_local_[i]).y;
        lowest = any && lowest < y ? lowest : y;
        any = true;
      }
      out.feet[f].height_m = lowest;  // the lowest point of the sole
    }

    if (!std::isfinite(out.cop_m) || !std::isfinite(out.phi_rad) || !std::isfinite(out.phi_dot_radps) ||
        !std::isfinite(out.com_x_m) || !std::isfinite(out.com_y_m) || !std::isfinite(total))
      return zmpctl::Status::not_finite;
    if ((frame.status & zmpctl::kSensorFault) != 0u) return zmpctl::Status::sensor_fault;
    if (!cop_valid) return zmpctl::Status::no_contact;
    return zmpctl::Status::ok;
  }

  zmpctl::Support support(std::size_t n_loaded, std::size_t last_loaded) const noexcept {
    if (n_loaded == 0) return zmpctl::Support::none;
    if (n_feet_ == 1) return zmpctl::Support::single;
    if (n_loaded >= 2) return zmpctl::Support::double_support;
    switch (foot_side_[last_loaded]) {
      case zmpctl::Side::left:
        return zmpctl::Support::left;
      case zmpctl::Side::right:
        return zmpctl::Support::right;
      case zmpctl::Side::center:
        break;
    }
    return zmpctl::Support::single;
  }

  /// No sway joints given: one foot → φ = θ of its ankle; two feet → eq. (25).
  void derive_sway() {
    const RobotModel& model = this->model();
    if (n_feet_ == 1) {
      plus_[n_plus_++] = model.feet()[0].ankle_joint;
      return;
    }
    if (n_feet_ == 2) {
      std::size_t right = RobotModel::npos, left = RobotModel::npos;
      for (std::size_t f = 0; f < 2; ++f) {
        if (model.feet()[f].side == zmpctl::Side::right) right = f;
        if (model.feet()[f].side == zmpctl::Side::left) left = f;
      }
      if (right != RobotModel::npos && left != RobotModel::npos) {
        plus_[n_plus_++] = model.feet()[right].ankle_joint;
        minus_[n_minus_++] = model.feet()[left].ankle_joint;
        return;
      }
    }
    if (n_feet_ == 0) return;  // φ = 0
    setup().fail(setup().params_pointer("/sway"), "cannot derive the sway joints from the feet",
                 "one foot, or a left and a right foot", std::to_string(n_feet_) + " feet without left/right sides",
                 "list the joints in sway.plus / sway.minus");
  }

  Params params_;
  std::size_t n_joints_ = 0, n_cells_ = 0, n_feet_ = 0;
  std::array<std::size_t, zmpctl::kMaxJoints> plus_{}, minus_{};
  std::size_t n_plus_ = 0, n_minus_ = 0;
  double sway_scale_ = 0.0;
  std::size_t base_link_ = 0;
  std::size_t active_base_ = 0;       // the foot assumed flat this tick
  zmpctl::Vec2 gravity_{0.0, -9.81};  // in the ground frame (tilted on a slope)
  std::array<double, zmpctl::kMaxCells> cell_x_{};
  std::array<zmpctl::Vec2, zmpctl::kMaxCells> cell_local_{};
  std::array<std::size_t, zmpctl::kMaxCells> cell_foot_{};
  std::array<std::size_t, zmpctl::kMaxFeet> foot_link_{};
  std::array<zmpctl::Side, zmpctl::kMaxFeet> foot_side_{};
  double filter_gain_ = 1.0;
  // Per-tick state.
  std::array<double, zmpctl::kMaxJoints> rate_{};
  std::array<bool, zmpctl::kMaxFeet> loaded_{};
  double cop_m_ = 0.0;
  zmpctl::LinkPoses poses_{};
};

}  // namespace

ZMPCTL_PLUGIN(zmpctl::StateEstimator, CopEstimator,
              (zmpctl_plugin_descriptor{
                  zmpctl::kPluginAbiVersion, sizeof(zmpctl_plugin_descriptor), "cop_estimator", "estimator", "1.0.0",
                  "CoP by eq. (14)/(18), F_all by eq. (19), sway angle by eq. (25), contact "
                  "hysteresis, filtered rates, CoM and sole heights by kinematics",
                  kSchema, R"(["cop", "sway_angle", "contact_hysteresis", "velocity_filter", "com_kinematics"])"}))
