#include "ode_drives.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "zmpctl/error.hpp"

namespace zmpctl::ode {

namespace {

constexpr double kPi = 3.14159265358979323846;
/// Rigid gear: the rotor sits this far from the joint axis on the parent (ODE's gear needs two
/// distinct wheel centres); with gravity off and kRotorMass_kg it adds nothing measurable.
constexpr double kGearCentreDistance_m = 0.01;

double wrap_pi(double a) noexcept {
  a = std::remainder(a, 2.0 * kPi);  // in [−π, π]
  return a;
}

void set_planar_rotation(dBodyID body, double angle_rad) noexcept {
  const dQuaternion q = {std::cos(0.5 * angle_rad), 0.0, 0.0, std::sin(0.5 * angle_rad)};
  dBodySetQuaternion(body, q);
}

/// The dead zone of total width @p b (model.hpp item 7): x − b/2 above b/2, x + b/2 below −b/2.
double dead_zone(double x, double b) noexcept {
  const double half = 0.5 * b;
  if (x > half) return x - half;
  if (x < -half) return x + half;
  return 0.0;
}

double breakaway_nm(const Actuator& a) noexcept { return std::max(a.stiction_nm, a.coulomb_nm); }

}  // namespace

void OdeDrives::check(const RobotModel& model, double h) {
  std::vector<ConfigIssue> issues;
  const auto& joints = model.joints();
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (!joints[j].has_actuator) continue;
    const Actuator& a = joints[j].actuator;
    const double i_rotor = a.reflected_inertia_kgm2();
    if (a.compliant() && !(i_rotor > 0.0)) {
      issues.push_back({model.source_file(), model.actuator_pointer(j, "rotor_inertia_kgm2"),
                        "backend \"ode\" realises a compliant transmission with a rotor body of its own, which needs "
                        "a rotor inertia",
                        "rotor_inertia_kgm2 > 0 with stiffness_nm_per_rad > 0", std::to_string(a.rotor_inertia_kgm2),
                        "give the rotor's inertia, or make the transmission rigid (stiffness_nm_per_rad 0)"});
      continue;
    }
    // Explicit spring-damper in ODE's semi-implicit Euler step (v⁺ = v + h·f(x, v)/μ, x⁺ = x + h·v⁺)
    // is stable iff (ω·h)² + 2·h·c/μ < 4 with ω² = k/μ; μ is the reduced inertia of rotor and link,
    // the link taken at its central inertia (a lower bound of its inertia about the joint on a
    // welded or heavy parent). The viscous b acts on the rotor alone (rigid: on the link + rotor).
    const double i_link = model.links()[joints[j].child].inertia_kgm2;
    if (a.compliant()) {
      const double mu = i_rotor * i_link / (i_rotor + i_link);
      const double margin = h * h * a.stiffness_nm_per_rad / mu +
                            2.0 * h * (a.damping_nms_per_rad / mu + a.viscous_nms_per_rad / i_rotor);
      if (!(margin <= kSpringStabilityLimit))
        issues.push_back({model.source_file(), model.actuator_pointer(j, "stiffness_nm_per_rad"),
                          "backend \"ode\" applies the transmission spring explicitly and would not be stable at its "
                          "physics step",
                          "(h*omega)^2 + 2 h (c/mu + b/I_r) <= " + std::to_string(kSpringStabilityLimit) +
                              " (h = " + std::to_string(h) + " s, mu = " + std::to_string(mu) + " kg m^2)",
                          std::to_string(margin),
                          "lower backends.ode.physics_step_s, the stiffness or damping, or use a backend that "
                          "integrates the transmission implicitly"});
    } else {
      const double margin = 2.0 * h * a.viscous_nms_per_rad / (i_link + i_rotor);
      if (!(margin <= kSpringStabilityLimit))
        issues.push_back({model.source_file(), model.actuator_pointer(j, "viscous_nms_per_rad"),
                          "backend \"ode\" applies viscous friction explicitly and would not be stable at its "
                          "physics step",
                          "2 h b / I <= " + std::to_string(kSpringStabilityLimit), std::to_string(margin),
                          "lower backends.ode.physics_step_s or the viscous friction"});
    }
  }
  if (!issues.empty()) throw ConfigError(std::move(issues));
}

void OdeDrives::build(dWorldID world, const RobotModel& model, const std::array<dBodyID, kMaxLinks>& bodies,
                      const std::array<dJointID, kMaxJoints>& hinges) {
  clear();
  const auto& joints = model.joints();
  joint_count_ = joints.size();
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (!joints[j].has_actuator) continue;
    active_ = true;
    const Actuator& a = joints[j].actuator;
    act_[j] = a;
    hinges_[j] = hinges[j];
    parent_[j] = joints[j].parent;
    kind_[j] = a.compliant() ? Kind::compliant : Kind::rigid;
    const double i_rotor = a.reflected_inertia_kgm2();
    if (!(i_rotor > 0.0)) continue;  // rigid without rotor inertia: friction only, no body

    // The rotor body: on the joint axis when compliant (it turns about it), 1 cm beside it for the
    // rigid gear. Its inertia N²·J_r/M² at M = kRotorGear times the rotor coordinate's rate gives
    // the rotor coordinate the inertia N²·J_r (item 6).
    const Vec2 at = joints[j].anchor_m + (a.compliant() ? Vec2{0.0, 0.0} : Vec2{kGearCentreDistance_m, 0.0});
    rotor_ref_m_[j] = at;
    dBodyID r = dBodyCreate(world);
    dMass mass;
    dMassSetZero(&mass);
    const double i_body = i_rotor / (kRotorGear * kRotorGear);
    dMassSetParameters(&mass, kRotorMass_kg, 0.0, 0.0, 0.0, i_body, i_body, i_body, 0.0, 0.0, 0.0);
    dBodySetMass(r, &mass);
    dBodySetPosition(r, at.x, at.y, 0.0);
    dBodySetGravityMode(r, 0);
    rotors_[j] = r;

    dJointID rh = dJointCreateHinge(world, nullptr);
    dJointAttach(rh, r, bodies[joints[j].parent]);
    dJointSetHingeAnchor(rh, at.x, at.y, 0.0);
    dJointSetHingeAxis(rh, 0.0, 0.0, 1.0);
    rotor_hinges_[j] = rh;

    if (!a.compliant()) {
      // Rigid: ODE's parallel-axes gear between the link (wheel 1, centred on the joint axis) and
      // the rotor (wheel 2): with both centres fixed on the parent, the rotor turns at −M times
      // the joint rate relative to the parent (an external gear reverses).
      dJointID g = dJointCreateTransmission(world, nullptr);
      dJointAttach(g, bodies[joints[j].child], r);
      dJointSetTransmissionMode(g, dTransmissionParallelAxes);
      dJointSetTransmissionRatio(g, kRotorGear);
      dJointSetTransmissionAnchor1(g, joints[j].anchor_m.x, joints[j].anchor_m.y, 0.0);
      dJointSetTransmissionAnchor2(g, at.x, at.y, 0.0);
      dJointSetTransmissionAxis(g, 0.0, 0.0, 1.0);
      gears_[j] = g;
    }
  }
}

void OdeDrives::clear() noexcept {
  active_ = false;
  kind_.fill(Kind::none);
  hinges_.fill(nullptr);
  rotors_.fill(nullptr);
  rotor_hinges_.fill(nullptr);
  gears_.fill(nullptr);
  rotor_phi_rad_.fill(0.0);
  rotor_wrapped_.fill(0.0);
  tau_t_nm_.fill(0.0);
  joint_count_ = 0;
}

void OdeDrives::place(const RobotModel& model, const LinkPoses& poses, const LinkRates& rates,
                      const std::array<double, kMaxJoints>& q_rad, const std::array<double, kMaxJoints>& q_dot_radps) {
  for (std::size_t j = 0; j < joint_count_; ++j) {
    tau_t_nm_[j] = 0.0;
    if (!rotors_[j]) continue;
    const std::size_t p = parent_[j];
    // The rotor starts with the link (θ_r = θ_l, θ̇_r = θ̇_l): rigid gear sign −1, compliant +1.
    const double turn = kind_[j] == Kind::rigid ? -kRotorGear : kRotorGear;
    const Vec2 at = poses[p].apply(rotor_ref_m_[j]);
    const Vec2 com = poses[p].apply(model.links()[p].com_m);
    const double w = rates[p].omega_radps;
    const Vec2 v = rates[p].com_mps + Vec2{-w * (at.y - com.y), w * (at.x - com.x)};
    dBodySetPosition(rotors_[j], at.x, at.y, 0.0);
    set_planar_rotation(rotors_[j], poses[p].angle_rad + wrap_pi(turn * q_rad[j]));
    dBodySetLinearVel(rotors_[j], v.x, v.y, 0.0);
    dBodySetAngularVel(rotors_[j], 0.0, 0.0, w + turn * q_dot_radps[j]);
    rotor_phi_rad_[j] = kRotorGear * q_rad[j];
    rotor_wrapped_[j] = dJointGetHingeAngle(rotor_hinges_[j]);
  }
}

double OdeDrives::rotor_rate(std::size_t j) const noexcept {
  return dJointGetHingeAngleRate(rotor_hinges_[j]) / kRotorGear;
}

void OdeDrives::apply(const std::array<double, kMaxJoints>& u_nm) noexcept {
  for (std::size_t j = 0; j < joint_count_; ++j) {
    const Actuator& a = act_[j];
    if (kind_[j] == Kind::rigid) {
      // Rigid: rotor and link turn together, so friction and drive act on the joint's hinge.
      // Coulomb friction as a velocity constraint (target 0) whose torque is bounded by the
      // friction level: implicit, it stops the joint exactly instead of chattering around zero.
      const double rate = dJointGetHingeAngleRate(hinges_[j]);
      const double level = std::abs(rate) <= kStictionSpeed_radps ? breakaway_nm(a) : a.coulomb_nm;
      dJointSetHingeParam(hinges_[j], dParamFMax, level);
      const double u = u_nm[j] - a.viscous_nms_per_rad * rate;
      if (u != 0.0) dJointAddHingeTorque(hinges_[j], u);
      continue;
    }
    if (kind_[j] != Kind::compliant) continue;
    // Two-mass model (item 7): τ_t = k·dz(θ_r − θ_l) + c·(θ̇_r − θ̇_l) while engaged, on the link
    // (+τ_t, reacting −τ_t on the parent) and on the rotor (−τ_t in joint units, i.e. −τ_t/M on the
    // rotor body, reacting on the parent: the gear housing takes the difference).
    const double q_l = dJointGetHingeAngle(hinges_[j]);
    const double qd_l = dJointGetHingeAngleRate(hinges_[j]);
    const double q_r = rotor_angle(j);
    const double qd_r = rotor_rate(j);
    const double x = q_r - q_l;
    const bool engaged = std::abs(x) > 0.5 * a.backlash_rad;
    const double tau_t =
        engaged ? a.stiffness_nm_per_rad * dead_zone(x, a.backlash_rad) + a.damping_nms_per_rad * (qd_r - qd_l) : 0.0;
    tau_t_nm_[j] = tau_t;
    dJointAddHingeTorque(hinges_[j], tau_t);
    const double level = std::abs(qd_r) <= kStictionSpeed_radps ? breakaway_nm(a) : a.coulomb_nm;
    dJointSetHingeParam(rotor_hinges_[j], dParamFMax, level / kRotorGear);
    dJointAddHingeTorque(rotor_hinges_[j], (u_nm[j] - tau_t - a.viscous_nms_per_rad * qd_r) / kRotorGear);
  }
}

void OdeDrives::after_step(double h) noexcept {
  for (std::size_t j = 0; j < joint_count_; ++j) {
    if (!rotors_[j]) continue;
    if (kind_[j] == Kind::compliant) {
      // ODE's hinge angle is in (−π, π]; the rotor turns M times the joint: unwrap it around the
      // prediction φ + h·φ̇ (semi-implicit Euler moves the angle by exactly h·φ̇⁺).
      const double w = dJointGetHingeAngle(rotor_hinges_[j]);
      const double predicted = h * dJointGetHingeAngleRate(rotor_hinges_[j]);
      rotor_phi_rad_[j] += predicted + wrap_pi(w - rotor_wrapped_[j] - predicted);
      rotor_wrapped_[j] = w;
    }
    project_body_planar(rotors_[j]);  // out-of-plane round-off, as for the links
  }
}

bool OdeDrives::finite() const noexcept {
  for (std::size_t j = 0; j < joint_count_; ++j) {
    if (!rotors_[j]) continue;
    const dReal* p = dBodyGetPosition(rotors_[j]);
    const dReal* w = dBodyGetAngularVel(rotors_[j]);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(w[2]) || !std::isfinite(rotor_phi_rad_[j]))
      return false;
  }
  return true;
}

double OdeDrives::angle(std::size_t j) const noexcept {
  return kind_[j] == Kind::compliant ? rotor_angle(j) : dJointGetHingeAngle(hinges_[j]);
}

double OdeDrives::rate(std::size_t j) const noexcept {
  return kind_[j] == Kind::compliant ? rotor_rate(j) : dJointGetHingeAngleRate(hinges_[j]);
}

}  // namespace zmpctl::ode
