#pragma once
// The mechanics of the joints' drives in MuJoCo (model.hpp, struct Actuator, items 6-7; README
// "Drives"): what the MJCF generator writes for a drive (mujoco_mjcf.cpp), the checks at load, and
// the per-step work the engine cannot do itself: the two-mass transmission torque (dead zone and
// engaged damping) and the switch between breakaway stiction and Coulomb friction.
#include <array>
#include <cstddef>

#include "mujoco_params.hpp"
#include "zmpctl/model.hpp"
#include "zmpctl/types/limits.hpp"

struct mjModel_;
struct mjData_;

namespace zmpctl::mujoco {

/// MuJoCo's friction loss is a soft constraint: reference acceleration a_ref = -B v with
/// B = 2 / (d tau), impedance d, regularisation R = (1 - d)/d * invweight0. These are the stiffest
/// values MuJoCo admits (tau: two physics steps, below which mjENBL_REFSAFE would clamp it; d: mjMAXIMP).
struct FrictionLossSoftness {
  double time_constant_s;  ///< solreffriction[0]
  double impedance;        ///< solimpfriction[0] = [1] (flat)
};
FrictionLossSoftness friction_loss_softness(const MujocoParams& params) noexcept;

/// The joint's friction-loss bound at t = 0 and while the joint sticks: the breakaway torque
/// max(stiction, Coulomb) at the joint side.
inline double breakaway_nm(const Actuator& a) noexcept {
  return a.stiction_nm > a.coulomb_nm ? a.stiction_nm : a.coulomb_nm;
}

/// How many friction-loss rows the drives can add to the constraint buffer (njmax).
std::size_t friction_rows(const RobotModel& model) noexcept;

/// Steady creep (rad/s at the joint) of a dof held by its friction-loss row against a load of
/// 1 N m: v = R / B = (1 - d) tau invweight0 / 2 (the unsaturated row's force is B v / R).
double creep_per_nm(double invweight0, const FrictionLossSoftness& s) noexcept;

class MujocoDrives {
 public:
  /// Checks of the robot's drives against the compiled model @p m, then the indices the per-step
  /// work needs. Throws ConfigError (pointer /joints/<i>/actuator/<key>) for a transmission MuJoCo
  /// cannot integrate: no rotor inertia, the RK4 integrator (the transmission torque is held over
  /// a step: unstable under RK4), or one too stiff for the physics step. @p joint_qpos /
  /// @p joint_dof: the links' hinges.
  void bind(const mjModel_* m, const RobotModel& model, const MujocoParams& params,
            const std::array<int, kMaxJoints>& joint_qpos, const std::array<int, kMaxJoints>& joint_dof);

  /// Whether any joint has a drive (otherwise the backend's own per-step code runs unchanged).
  bool active() const noexcept { return active_; }

  /// At reset, after the links' qpos/qvel are set: each rotor where its link is (the
  /// transmission unloaded) and turning with it; a joint at rest starts stuck (friction bound
  /// = breakaway), a moving one sliding (Coulomb).
  void place(mjModel_* m, mjData_* d) noexcept;

  /// Before each mj_step: qfrc_applied of every joint (and rotor) from the hinge torques
  /// @p hinge_torque_nm (u = angle_sign * tau, what the drive delivers to its joint): a rigid
  /// drive's torque on the joint, a compliant drive's on its rotor, and the transmission torque
  /// between rotor and link (README, "Two-mass transmission").
  void apply(mjData_* d, const std::array<double, kMaxJoints>& hinge_torque_nm) noexcept;

  /// After each mj_step: stick / slip of every drive with friction, from the state of its
  /// friction-loss row in that step and the sign of its velocity; sets the bound of the next step.
  void after_step(mjModel_* m, const mjData_* d) noexcept;

  /// Where the encoder of joint @p j reads: the rotor's hinge if compliant, else the link's.
  int encoder_qpos(std::size_t j) const noexcept { return encoder_qpos_[j]; }
  int encoder_dof(std::size_t j) const noexcept { return encoder_dof_[j]; }

  /// Stick-to-slip transitions since the last place() (reported in describe()).
  std::size_t breakaways() const noexcept { return breakaways_; }
  /// The steady creep (rad/s per N m of load) of joint @p j's friction row at the model's
  /// reference configuration, 0 without friction.
  double creep_per_nm(std::size_t j) const noexcept { return creep_per_nm_[j]; }

 private:
  bool active_ = false;
  std::size_t n_ = 0;
  std::array<bool, kMaxJoints> compliant_{};
  std::array<bool, kMaxJoints> friction_{};  // a friction-loss row exists (breakaway > 0)
  std::array<int, kMaxJoints> link_qpos_{}, link_dof_{};
  std::array<int, kMaxJoints> rotor_qpos_{}, rotor_dof_{};
  std::array<int, kMaxJoints> encoder_qpos_{}, encoder_dof_{};
  std::array<int, kMaxJoints> friction_dof_{};  // the dof the friction acts on (rotor or link)
  std::array<double, kMaxJoints> k_{}, c_{}, half_play_{};
  std::array<double, kMaxJoints> coulomb_{}, breakaway_{};
  std::array<double, kMaxJoints> creep_per_nm_{};
  // Stick/slip state.
  std::array<bool, kMaxJoints> stuck_{};
  std::array<double, kMaxJoints> v_before_{};  // friction dof's velocity before the step
  std::size_t breakaways_ = 0;
};

}  // namespace zmpctl::mujoco
