#include "mujoco_drives.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "mujoco_mjcf.hpp"
#include "zmpctl/error.hpp"

namespace zmpctl::mujoco {

namespace {

std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// The dead zone of total width 2 @p half (model.hpp item 7): x - half above it, x + half below, 0 inside.
double dead_zone(double x, double half) noexcept { return x > half ? x - half : x < -half ? x + half : 0.0; }

}  // namespace

FrictionLossSoftness friction_loss_softness(const MujocoParams& params) noexcept {
  return FrictionLossSoftness{2.0 * params.physics_step_s, mjMAXIMP};
}

std::size_t friction_rows(const RobotModel& model) noexcept {
  std::size_t n = 0;
  for (const Joint& j : model.joints()) n += j.has_actuator && breakaway_nm(j.actuator) > 0.0 ? 1 : 0;
  return n;
}

double creep_per_nm(double invweight0, const FrictionLossSoftness& s) noexcept {
  // Unsaturated row (Newton, quadratic state): (A + R) f = a_ref - a0 with a_ref = -B v. The joint
  // stops accelerating when J qacc = a_ref - R f = 0, i.e. f = -B v / R; holding a load L needs
  // f = -L, so v = R L / B with R = (1 - d)/d invweight0 and B = 2 / (d tau).
  const double r = (1.0 - s.impedance) / s.impedance * invweight0;
  const double b = 2.0 / (s.impedance * s.time_constant_s);
  return r / b;
}

void MujocoDrives::bind(const mjModel_* m, const RobotModel& model, const MujocoParams& params,
                        const std::array<int, kMaxJoints>& joint_qpos, const std::array<int, kMaxJoints>& joint_dof) {
  *this = MujocoDrives{};
  n_ = model.joints().size();
  const FrictionLossSoftness soft = friction_loss_softness(params);
  const double h = params.physics_step_s;
  for (std::size_t j = 0; j < n_; ++j) {
    const Joint& joint = model.joints()[j];
    link_qpos_[j] = encoder_qpos_[j] = joint_qpos[j];
    link_dof_[j] = encoder_dof_[j] = friction_dof_[j] = joint_dof[j];
    if (!joint.has_actuator) continue;
    active_ = true;
    const Actuator& a = joint.actuator;
    coulomb_[j] = a.coulomb_nm;
    breakaway_[j] = breakaway_nm(a);
    friction_[j] = breakaway_[j] > 0.0;
    if (!a.compliant()) continue;
    if (!(a.reflected_inertia_kgm2() > 0.0))
      throw ConfigError(ConfigIssue{
          model.source_file(), model.actuator_pointer(j, "rotor_inertia_kgm2"),
          "a compliant transmission needs a rotor with inertia (mujoco)",
          "rotor_inertia_kgm2 > 0 with stiffness_nm_per_rad > 0", fmt(a.rotor_inertia_kgm2),
          "give the rotor's inertia, or stiffness_nm_per_rad 0 (rigid): a massless rotor on a spring has no dynamics"});
    if (params.integrator == IntegratorKind::rk4)
      throw ConfigError(ConfigIssue{
          model.source_file(), model.actuator_pointer(j, "stiffness_nm_per_rad"),
          "the mujoco backend cannot integrate a compliant transmission with rk4",
          "backends.mujoco.integrator euler or implicit", "rk4",
          "the transmission torque is computed once per physics step and held (qfrc_applied): symplectic under "
          "euler/implicit, energy-gaining under rk4; choose euler or implicit"});
    compliant_[j] = true;
    const int rotor = mj_name2id(m, mjOBJ_JOINT, rotor_name(j).c_str());
    if (rotor < 0) throw std::runtime_error("mujoco: the compiled model has no \"" + rotor_name(j) + "\"");
    rotor_qpos_[j] = encoder_qpos_[j] = m->jnt_qposadr[rotor];
    rotor_dof_[j] = encoder_dof_[j] = friction_dof_[j] = m->jnt_dofadr[rotor];
    k_[j] = a.stiffness_nm_per_rad;
    c_[j] = a.damping_nms_per_rad;
    half_play_[j] = 0.5 * a.backlash_rad;
    // The spring-damper is explicit (held over the step): semi-implicit Euler on x'' = -w² x - g x'
    // with w² = k L, g = c L (L: inverse reduced inertia, here the free tree's rotor + link
    // invweight0, an upper bound of the welded one) is stable for h² w² + 2 h g < 4. Refused above
    // a quarter of that, where the step would also distort the ringing.
    const double lambda = m->dof_invweight0[rotor_dof_[j]] + m->dof_invweight0[link_dof_[j]];
    const double margin = h * h * k_[j] * lambda + 2.0 * h * c_[j] * lambda;
    if (!(margin <= 1.0)) {
      const double k_max = (1.0 - 2.0 * h * c_[j] * lambda) / (h * h * lambda);
      throw ConfigError(
          ConfigIssue{model.source_file(), model.actuator_pointer(j, "stiffness_nm_per_rad"),
                      "transmission too stiff for the mujoco physics step",
                      "h^2 k L + 2 h c L <= 1 (L = 1/(N^2 J_r) + the link's inverse inertia = " + fmt(lambda) +
                          " 1/(kg m^2), h = " + fmt(h) + " s): k <= " + fmt(k_max > 0.0 ? k_max : 0.0) + " N m/rad",
                      "k = " + fmt(k_[j]) + " N m/rad, c = " + fmt(c_[j]) + " N m s/rad (" + fmt(margin) + ")",
                      "lower stiffness_nm_per_rad or damping_nms_per_rad, raise the rotor inertia, or a smaller "
                      "backends.mujoco.physics_step_s"});
    }
  }
  for (std::size_t j = 0; j < n_; ++j)
    if (friction_[j]) creep_per_nm_[j] = mujoco::creep_per_nm(m->dof_invweight0[friction_dof_[j]], soft);
}

void MujocoDrives::place(mjModel_* m, mjData_* d) noexcept {
  breakaways_ = 0;
  for (std::size_t j = 0; j < n_; ++j) {
    if (compliant_[j]) {
      d->qpos[rotor_qpos_[j]] = d->qpos[link_qpos_[j]];
      d->qvel[rotor_dof_[j]] = d->qvel[link_dof_[j]];
    }
    if (!friction_[j]) continue;
    stuck_[j] = d->qvel[friction_dof_[j]] == 0.0;
    m->dof_frictionloss[friction_dof_[j]] = stuck_[j] ? breakaway_[j] : coulomb_[j];
  }
}

void MujocoDrives::apply(mjData_* d, const std::array<double, kMaxJoints>& hinge_torque_nm) noexcept {
  for (std::size_t j = 0; j < n_; ++j) {
    if (!compliant_[j]) {
      d->qfrc_applied[link_dof_[j]] = hinge_torque_nm[j];
    } else {
      // Two-mass transmission (model.hpp item 7) in engine hinge units: tau_t = k dz(q_r - q_l) +
      // c (q_r' - q_l') while engaged (outside the dead zone), 0 inside. dz is odd, so with
      // theta = sign q + offset the same law holds in paper units (tau_t = sign u_t). It drives the
      // link (+) and brakes the rotor (-); the drive's torque acts on the rotor, both hinges react
      // on the parent.
      const double dq = d->qpos[rotor_qpos_[j]] - d->qpos[link_qpos_[j]];
      const double dz = dead_zone(dq, half_play_[j]);
      const double dv = d->qvel[rotor_dof_[j]] - d->qvel[link_dof_[j]];
      const double u_t = dz != 0.0 ? k_[j] * dz + c_[j] * dv : 0.0;
      d->qfrc_applied[link_dof_[j]] = u_t;
      d->qfrc_applied[rotor_dof_[j]] = hinge_torque_nm[j] - u_t;
    }
    v_before_[j] = d->qvel[friction_dof_[j]];
  }
}

void MujocoDrives::after_step(mjModel_* m, const mjData_* d) noexcept {
  for (std::size_t j = 0; j < n_; ++j) {
    if (!friction_[j] || !(breakaway_[j] > coulomb_[j])) continue;  // one bound: nothing to switch
    const int dof = friction_dof_[j];
    // The friction-loss row of this dof in the step just taken (absent while sliding at tau_c = 0).
    int state = -1;
    for (int r = d->ne; r < d->ne + d->nf; ++r)
      if (d->efc_type[r] == mjCNSTR_FRICTION_DOF && d->efc_id[r] == dof) state = d->efc_state[r];
    const bool saturated = state == mjCNSTRSTATE_LINEARNEG || state == mjCNSTRSTATE_LINEARPOS;
    const double v = d->qvel[dof];
    if (stuck_[j]) {
      // Stiction gave way: the load exceeded the breakaway torque; slide at Coulomb from now on.
      if (saturated) {
        stuck_[j] = false;
        ++breakaways_;
      }
    } else {
      // Sliding ends when the Coulomb row holds the dof (unsaturated: it is at rest within the
      // row's regularisation) or the velocity reaches or crosses zero in this step (a reversal
      // must first overcome stiction again, Karnopp's model).
      const bool reversed = v == 0.0 || (v > 0.0) != (v_before_[j] > 0.0);
      if ((state >= 0 && !saturated) || reversed) stuck_[j] = true;
    }
    m->dof_frictionloss[dof] = stuck_[j] ? breakaway_[j] : coulomb_[j];
  }
}

}  // namespace zmpctl::mujoco
