#pragma once
// The mechanics of the joints' drives in ODE (model.hpp, Actuator, items 6-7): reflected rotor
// inertia, viscous and Coulomb/stiction friction on the rotor side, and the compliant two-mass
// transmission with backlash. Joints without an "actuator" block are not touched here: the
// backend keeps applying their torque to the hinge as before (bit-identical).
#include <ode/ode.h>

#include <array>
#include <cmath>

#include "zmpctl/kinematics.hpp"
#include "zmpctl/model.hpp"

namespace zmpctl::ode {

/// Remove a body's round-off drift out of the plane (ODE's Plane2D does not correct orientation,
/// and a rotor hinged to its parent drifts the same way), for the links and the rotors alike. Only
/// once the drift exceeds 1e-12: resetting the quaternion every step would cost ~10 % of the step
/// (it re-normalises and rebuilds the rotation matrix). No allocation, no throw.
inline void project_body_planar(dBodyID b) noexcept {
  constexpr double kDrift = 1e-12;
  const dReal* p = dBodyGetPosition(b);
  if (std::abs(p[2]) > kDrift) dBodySetPosition(b, p[0], p[1], 0.0);
  const dReal* q = dBodyGetQuaternion(b);
  if (std::abs(q[1]) > kDrift || std::abs(q[2]) > kDrift) {
    const double n = std::hypot(q[0], q[3]);
    if (n > 0.0) {
      const dQuaternion qp = {q[0] / n, 0.0, 0.0, q[3] / n};
      dBodySetQuaternion(b, qp);
    }
  }
  const dReal* v = dBodyGetLinearVel(b);
  if (std::abs(v[2]) > kDrift) dBodySetLinearVel(b, v[0], v[1], 0.0);
  const dReal* w = dBodyGetAngularVel(b);
  if (std::abs(w[0]) > kDrift || std::abs(w[1]) > kDrift) dBodySetAngularVel(b, 0.0, 0.0, w[2]);
}

/// The rotor body turns at kRotorGear times the rotor coordinate θ_r (joint units) relative to
/// the parent, with inertia N²·J_r / kRotorGear²: its kinetic energy is ½·N²·J_r·θ̇_r² (armature)
/// plus a coupling with the parent's rotation ω_p of relative size 1/kRotorGear
/// (½·N²·J_r·(θ̇_r + ω_p/kRotorGear)², sims/ode/README.md).
inline constexpr double kRotorGear = 100.0;
/// Mass of a rotor body, with gravity off: ODE bodies need one; it sits on the parent's joint axis
/// (or 1 cm from it for the rigid gear), so it only adds this much translational inertia there.
inline constexpr double kRotorMass_kg = 1e-5;
/// Stiction (τ_s) holds a joint whose rotor rate was below this at the start of the step;
/// otherwise the Coulomb level τ_c applies.
inline constexpr double kStictionSpeed_radps = 1e-6;
/// Explicit spring-damper margin required at load: (ω·h)² + 2·h·(c/μ + b/I_r) ≤ this, where
/// semi-implicit Euler is stable below 4 (sims/ode/README.md).
inline constexpr double kSpringStabilityLimit = 1.0;

class OdeDrives {
 public:
  /// Throws ConfigError for a drive ODE cannot realise stably at @p physics_step_s (a compliant
  /// transmission without rotor inertia, an explicit spring beyond the stability margin).
  static void check(const RobotModel& model, double physics_step_s);

  /// Rotor bodies, their hinges, gears and friction motors, in the reference pose (after the
  /// backend made its bodies and hinges there). No-op for a model without actuators.
  void build(dWorldID world, const RobotModel& model, const std::array<dBodyID, kMaxLinks>& bodies,
             const std::array<dJointID, kMaxJoints>& hinges);
  /// Forget every ODE handle (the world that owns them is being destroyed).
  void clear() noexcept;
  /// Move the rotors with their parents to the posture @p poses / @p rates (reset), the rotor at
  /// the link's joint angle @p q_rad and rate @p q_dot_radps (hinge coordinates).
  void place(const RobotModel& model, const LinkPoses& poses, const LinkRates& rates,
             const std::array<double, kMaxJoints>& q_rad, const std::array<double, kMaxJoints>& q_dot_radps);

  bool active() const noexcept { return active_; }
  bool drives(std::size_t joint) const noexcept { return kind_[joint] != Kind::none; }

  /// Before dWorldStep: the drive torque @p u_nm (hinge coordinates, at the joint side) of every
  /// actuated joint goes to its rotor (rigid: to the hinge); friction and the transmission torque
  /// are set from the state at the start of the step.
  void apply(const std::array<double, kMaxJoints>& u_nm) noexcept;
  /// After dWorldStep: unwrap the rotor angles; remove the rotors' out-of-plane round-off.
  void after_step(double h) noexcept;
  /// False if a rotor's state is not finite.
  bool finite() const noexcept;

  /// What the encoder on the motor measures (hinge coordinates, joint units): the rotor's angle and
  /// rate when compliant, the link's (the hinge's) otherwise.
  double angle(std::size_t joint) const noexcept;
  double rate(std::size_t joint) const noexcept;
  /// The transmission torque τ_t of the last step (0 when rigid), for tests and logs.
  double transmission_torque(std::size_t joint) const noexcept { return tau_t_nm_[joint]; }

 private:
  enum class Kind { none, rigid, compliant };
  double rotor_angle(std::size_t joint) const noexcept { return rotor_phi_rad_[joint] / kRotorGear; }
  double rotor_rate(std::size_t joint) const noexcept;

  bool active_ = false;
  std::array<Kind, kMaxJoints> kind_{};
  std::array<Actuator, kMaxJoints> act_{};
  std::array<dJointID, kMaxJoints> hinges_{};        // the joints' own hinges (not owned)
  std::array<dBodyID, kMaxJoints> rotors_{};         // nullptr: no rotor body (rigid without J_r)
  std::array<dJointID, kMaxJoints> rotor_hinges_{};  // rotor (body1) on the parent (body2), axis +z
  std::array<dJointID, kMaxJoints> gears_{};         // rigid: link–rotor gear (dJointCreateTransmission)
  std::array<Vec2, kMaxJoints> rotor_ref_m_{};       // rotor position in the reference pose
  std::array<std::size_t, kMaxJoints> parent_{};
  std::array<double, kMaxJoints> rotor_phi_rad_{};  // compliant: unwrapped rotor hinge angle
  std::array<double, kMaxJoints> rotor_wrapped_{};  // ODE's (−π, π] value at the last step
  std::array<double, kMaxJoints> tau_t_nm_{};
  std::size_t joint_count_ = 0;
};

}  // namespace zmpctl::ode
