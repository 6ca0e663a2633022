#include "ode_backend.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "ode_runtime.hpp"
#include "zmpctl/sim/environment_checks.hpp"
#include "zmpctl/sim/runaway_limits.hpp"
#include "zmpctl/sim/sim_io.hpp"
#include "zmpctl/sim/weld_split.hpp"
#include "zmpctl/error.hpp"

#ifndef ZMPCTL_ODE_VERSION
#define ZMPCTL_ODE_VERSION "unknown"
#endif

namespace zmpctl::ode {

namespace {

bool finite3(const dReal* v) noexcept { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }
double norm3(const dReal* v) noexcept { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

void set_planar_rotation(dBodyID body, double angle_rad) noexcept {
  const dQuaternion q = {std::cos(0.5 * angle_rad), 0.0, 0.0, std::sin(0.5 * angle_rad)};
  dBodySetQuaternion(body, q);
}

}  // namespace

OdeBackend::OdeBackend(const nlohmann::json& params) : Backend({"ode", false}), params_(parse_params(params)) {
  ensure_ode_initialised();
}

OdeBackend::~OdeBackend() { destroy_world(); }

void OdeBackend::do_load() {
  ensure_ode_thread_data();
  external_link_ = sim::check_environment(model(), environment());
  OdeDrives::check(model(), params_.physics_step_s);
  set_physics_step_s(params_.physics_step_s);

  // Spring-damper contact (k, c) as ODE's soft constraint for step h: ERP = hk/(hk + c),
  // CFM = 1/(hk + c) (ODE manual, "How do I make my constraints springy").
  const double hk = params_.physics_step_s * params_.contact_stiffness_n_per_m;
  contact_erp_ = hk / (hk + params_.contact_damping_ns_per_m);
  contact_cfm_ = 1.0 / (hk + params_.contact_damping_ns_per_m);

  destroy_world();
  try {
    build_world();
  } catch (const EngineError& e) {
    destroy_world();
    throw std::runtime_error(std::string("ode: building the model failed: ") + e.what());
  }
}

void OdeBackend::build_world() {
  const RobotModel& m = model();
  world_ = dWorldCreate();
  const Vec2 g = environment().gravity_vector();
  dWorldSetGravity(world_, g.x, g.y, 0.0);
  dWorldSetERP(world_, params_.erp);
  dWorldSetCFM(world_, params_.cfm);
  contact_group_ = dJointGroupCreate(0);
  ground_ = dCreatePlane(nullptr, 0.0, 1.0, 0.0, 0.0);  // y = 0, normal +y

  // Bodies in the reference pose: link frames coincide with the ground frame, so an ODE
  // body (origin at the CoM) sits at link.com_m with zero rotation.
  const auto& links = m.links();
  for (std::size_t i = 0; i < links.size(); ++i) {
    dBodyID b = dBodyCreate(world_);
    dMass mass;
    dMassSetZero(&mass);
    // Only I_zz matters in the plane; the other axes are constrained, any positive value works.
    const double inertia = links[i].inertia_kgm2;
    dMassSetParameters(&mass, links[i].mass_kg, 0.0, 0.0, 0.0, inertia, inertia, inertia, 0.0, 0.0, 0.0);
    dBodySetMass(b, &mass);
    dBodySetPosition(b, links[i].com_m.x, links[i].com_m.y, 0.0);
    bodies_[i] = b;
  }

  // Hinges, attached now so that ODE's angle is zero in the reference pose (q = 0 there).
  // body1 = child, body2 = parent: dJointAddHingeTorque(+u) then turns the child by +u and the
  // parent by −u about +z, and the angle/rate is child minus parent, as model.hpp defines q.
  const auto& joints = m.joints();
  for (std::size_t j = 0; j < joints.size(); ++j) {
    dJointID h = dJointCreateHinge(world_, nullptr);
    dJointAttach(h, bodies_[joints[j].child], bodies_[joints[j].parent]);
    dJointSetHingeAnchor(h, joints[j].anchor_m.x, joints[j].anchor_m.y, 0.0);
    dJointSetHingeAxis(h, 0.0, 0.0, 1.0);
    hinges_[j] = h;
  }

  // Planar motion: a Plane2D joint on each root link; the z-axis hinges carry the plane to
  // every other link (a Plane2D on every body would duplicate those constraint rows).
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (m.parent_joint_of(i) != RobotModel::npos) continue;
    dJointID p = dJointCreatePlane2D(world_, nullptr);
    dJointAttach(p, bodies_[i], nullptr);
    planes_[i] = p;
  }

  // One sphere per load cell, centred r above the cell in the link frame so that it touches
  // y = 0 exactly at the cell in the reference pose (offsets are relative to the CoM).
  const double r = params_.contact_sphere_radius_m;
  const auto& cells = m.load_cells();
  for (std::size_t c = 0; c < cells.size(); ++c) {
    dGeomID s = dCreateSphere(nullptr, r);
    dGeomSetBody(s, bodies_[cells[c].link]);
    const Vec2 off = cells[c].position_m + Vec2{0.0, r} - links[cells[c].link].com_m;
    dGeomSetOffsetPosition(s, off.x, off.y, 0.0);
    spheres_[c] = s;
  }

  // A weld per foot, created now and enabled per ContactRequest (welded mode only).
  const auto& feet = m.feet();
  for (std::size_t f = 0; f < feet.size(); ++f) {
    dJointID w = dJointCreateFixed(world_, nullptr);
    dJointAttach(w, bodies_[feet[f].link], nullptr);
    dJointSetFeedback(w, &weld_feedback_[f]);
    dJointDisable(w);
    welds_[f] = w;
    welded_[f] = false;
  }

  // The drives' rotor bodies, gears and friction motors (nothing without actuator blocks).
  drives_.build(world_, m, bodies_, hinges_);
}

void OdeBackend::destroy_world() noexcept {
  try {
    for (dGeomID s : spheres_)
      if (s) dGeomDestroy(s);
    if (ground_) dGeomDestroy(ground_);
    if (contact_group_) dJointGroupDestroy(contact_group_);
    if (world_) dWorldDestroy(world_);  // also destroys bodies and the other joints
  } catch (...) {
    // ODE reported an error while tearing down; nothing is left to recover.
  }
  spheres_.fill(nullptr);
  ground_ = nullptr;
  contact_group_ = nullptr;
  world_ = nullptr;
  bodies_.fill(nullptr);
  planes_.fill(nullptr);
  hinges_.fill(nullptr);
  welds_.fill(nullptr);
  welded_.fill(false);
  drives_.clear();
}

void OdeBackend::do_reset(const InitialState& initial) {
  ensure_ode_thread_data();
  // A fresh world every reset: identical runs start from identical engine state, and a world
  // left behind by an engine error is never stepped again.
  destroy_world();
  try {
    build_world();
    place(initial);
  } catch (const EngineError& e) {
    destroy_world();
    throw std::runtime_error(std::string("ode: reset failed: ") + e.what());
  }
  t_s_ = 0.0;
  sequence_ = 0;
  hinge_torque_nm_.fill(0.0);
  in_contact_.fill(false);
  cell_force_n_.fill(0.0);
  contact_feedback_ = {};
  weld_feedback_ = {};
}

void OdeBackend::place(const InitialState& initial) {
  const RobotModel& m = model();
  LinkPoses poses{};
  forward_kinematics(m, initial.base_link, initial.base_pose,
                     std::span<const double>(initial.theta_rad.data(), m.joints().size()), poses);
  LinkRates rates{};
  link_rates(m, initial.base_link, initial.base_pose,
             std::span<const double>(initial.theta_rad.data(), m.joints().size()),
             std::span<const double>(initial.theta_dot_radps.data(), m.joints().size()), rates);
  const auto& links = m.links();
  for (std::size_t i = 0; i < links.size(); ++i) {
    const Vec2 c = poses[i].apply(links[i].com_m);
    initial_com_m_[i] = c;
    dBodySetPosition(bodies_[i], c.x, c.y, 0.0);
    set_planar_rotation(bodies_[i], poses[i].angle_rad);
    dBodySetLinearVel(bodies_[i], rates[i].com_mps.x, rates[i].com_mps.y, 0.0);
    dBodySetAngularVel(bodies_[i], 0.0, 0.0, rates[i].omega_radps);
  }
  // The hinge anchors were fixed in each body in the reference pose; if the posture is
  // consistent both bodies now put the anchor at the same point.
  for (std::size_t j = 0; j < m.joints().size(); ++j) {
    dVector3 a1, a2;
    dJointGetHingeAnchor(hinges_[j], a1);
    dJointGetHingeAnchor2(hinges_[j], a2);
    const double gap = std::hypot(a1[0] - a2[0], a1[1] - a2[1]);
    if (!(gap < 1e-9))
      throw std::runtime_error("ode: reset(): joint \"" + m.joints()[j].name + "\" placed " + std::to_string(gap) +
                               " m apart (inconsistent forward kinematics)");
  }
  if (drives_.active()) {
    std::array<double, kMaxJoints> q{}, q_dot{};
    for (std::size_t j = 0; j < m.joints().size(); ++j) {
      q[j] = m.joints()[j].q_from_theta(initial.theta_rad[j]);
      q_dot[j] = m.joints()[j].angle_sign * initial.theta_dot_radps[j];
    }
    drives_.place(m, poses, rates, q, q_dot);
  }
  for (std::size_t f = 0; f < m.feet().size(); ++f) set_weld(f, environment().contact == ContactMode::welded);
}

void OdeBackend::set_weld(std::size_t foot, bool on) {
  if (on) {
    dJointSetFixed(welds_[foot]);  // fix the foot where it is now
    dJointEnable(welds_[foot]);
  } else {
    dJointDisable(welds_[foot]);
    weld_feedback_[foot] = {};
  }
  welded_[foot] = on;
  // A welded foot pins the whole tree to the plane; the Plane2D rows would then duplicate
  // the weld's out-of-plane rows, so they are switched off while any foot is welded.
  bool any = false;
  for (std::size_t f = 0; f < model().feet().size(); ++f) any = any || welded_[f];
  for (dJointID p : planes_) {
    if (!p) continue;
    if (any) dJointDisable(p);
    else dJointEnable(p);
  }
}

bool OdeBackend::foot_welded(std::size_t link) const noexcept {
  const auto& feet = model().feet();
  for (std::size_t f = 0; f < feet.size(); ++f)
    if (feet[f].link == link && welded_[f]) return true;
  return false;
}

void OdeBackend::step_once(double h) {
  const RobotModel& m = model();
  dJointGroupEmpty(contact_group_);
  const auto& cells = m.load_cells();
  for (std::size_t c = 0; c < cells.size(); ++c) {
    in_contact_[c] = false;
    if (foot_welded(cells[c].link)) continue;
    dContact contact{};
    if (dCollide(spheres_[c], ground_, 1, &contact.geom, sizeof(dContact)) < 1) continue;
    // Normal as a spring-damper; one friction direction along x (a second one, along z,
    // would only duplicate the plane constraint); Coulomb box scaled by the normal force.
    contact.surface.mode = dContactSoftERP | dContactSoftCFM | dContactMu2 | dContactFDir1 | dContactApprox1_1;
    contact.surface.mu = std::isinf(environment().friction) ? dInfinity : environment().friction;
    contact.surface.mu2 = 0.0;
    contact.surface.soft_erp = contact_erp_;
    contact.surface.soft_cfm = contact_cfm_;
    contact.fdir1[0] = 1.0;
    dJointID j = dJointCreateContact(world_, contact_group_, &contact);
    dJointAttach(j, bodies_[cells[c].link], nullptr);
    dJointSetFeedback(j, &contact_feedback_[c]);
    in_contact_[c] = true;
  }
  for (std::size_t j = 0; j < m.joints().size(); ++j)
    if (hinge_torque_nm_[j] != 0.0 && !drives_.drives(j)) dJointAddHingeTorque(hinges_[j], hinge_torque_nm_[j]);
  if (drives_.active()) drives_.apply(hinge_torque_nm_);
  if (external_link_ != RobotModel::npos)
    dBodyAddForce(bodies_[external_link_], environment().external_force_n.x, environment().external_force_n.y, 0.0);

  if (dWorldStep(world_, h) == 0) throw EngineError("ODE dWorldStep failed (out of step memory)");
  project_planar();
  if (drives_.active()) drives_.after_step(h);
  update_cell_forces();
}

void OdeBackend::project_planar() {
  for (std::size_t i = 0; i < model().links().size(); ++i) project_body_planar(bodies_[i]);
}

void OdeBackend::update_cell_forces() {
  const RobotModel& m = model();
  const auto& cells = m.load_cells();
  for (std::size_t c = 0; c < cells.size(); ++c)
    cell_force_n_[c] = in_contact_[c] ? contact_feedback_[c].f1[1] : 0.0;  // ground on foot, +y
  // Welded feet: split the weld reaction (force at the CoM, torque about the CoM) into the
  // vertical forces at the two cells (docs/model.md §2.5 with foot mass).
  const auto& feet = m.feet();
  for (std::size_t f = 0; f < feet.size(); ++f) {
    if (!welded_[f]) continue;
    const dJointFeedback& fb = weld_feedback_[f];
    const Pose2 pose = body_pose(feet[f].link);
    const dReal* com = dBodyGetPosition(bodies_[feet[f].link]);
    const Vec2 a = pose.apply(cells[feet[f].inner_cell].position_m);
    const Vec2 b = pose.apply(cells[feet[f].outer_cell].position_m);
    const CellPair split = split_vertical_load({fb.f1[0], fb.f1[1]}, fb.t1[2], {com[0], com[1]}, a, b);
    cell_force_n_[feet[f].inner_cell] = split.a;
    cell_force_n_[feet[f].outer_cell] = split.b;
  }
}

Status OdeBackend::check_state() const {
  Status s = Status::ok;
  for (std::size_t i = 0; i < model().links().size(); ++i) {
    const dReal* p = dBodyGetPosition(bodies_[i]);
    const dReal* q = dBodyGetQuaternion(bodies_[i]);
    const dReal* v = dBodyGetLinearVel(bodies_[i]);
    const dReal* w = dBodyGetAngularVel(bodies_[i]);
    if (!finite3(p) || !finite3(v) || !finite3(w) || !std::isfinite(q[0]) || !std::isfinite(q[3]))
      return Status::not_finite;
    if (norm3(p) > kMaxDistance_m || norm3(v) > kMaxSpeed_mps || norm3(w) > kMaxAngularSpeed_radps) s = Status::runaway;
  }
  for (std::size_t c = 0; c < model().load_cells().size(); ++c)
    if (!std::isfinite(cell_force_n_[c])) return Status::not_finite;
  if (drives_.active() && !drives_.finite()) return Status::not_finite;
  return s;
}

Pose2 OdeBackend::body_pose(std::size_t link) const {
  const dReal* p = dBodyGetPosition(bodies_[link]);
  const dReal* q = dBodyGetQuaternion(bodies_[link]);
  Pose2 pose;
  pose.angle_rad = 2.0 * std::atan2(q[3], q[0]);
  if (pose.angle_rad > M_PI) pose.angle_rad -= 2.0 * M_PI;
  if (pose.angle_rad <= -M_PI) pose.angle_rad += 2.0 * M_PI;
  pose.position = Vec2{p[0], p[1]} - rotate(model().links()[link].com_m, pose.angle_rad);
  return pose;
}

void OdeBackend::do_apply_torques(const std::array<double, kMaxJoints>& tau_nm) noexcept {
  const auto& joints = model().joints();
  for (std::size_t j = 0; j < joints.size(); ++j) hinge_torque_nm_[j] = joints[j].hinge_torque(tau_nm[j]);
}

Status OdeBackend::do_step(double h_s) noexcept {
  try {
    ensure_ode_thread_data();  // a no-op unless this thread has never used ODE
    step_once(h_s);
    t_s_ += h_s;
    const Status s = check_state();
    if (s != Status::ok)
      return latch_fault(s, s == Status::not_finite ? "ode: the state is not finite" : "ode: " ZMPCTL_RUNAWAY_MESSAGE);
  } catch (const std::exception& e) {
    return latch_fault(Status::engine_error, e.what());
  } catch (...) {
    return latch_fault(Status::engine_error, "ode: unknown exception in a step");
  }
  return Status::ok;
}

Status OdeBackend::do_read(SensorFrame& frame) noexcept {
  return fill_sim_frame(
      model(), t_s_, ++sequence_,
      // The encoder sits on the motor: an actuated joint reports its rotor (= the link when rigid).
      [this](std::size_t j) { return drives_.drives(j) ? drives_.angle(j) : dJointGetHingeAngle(hinges_[j]); },
      [this](std::size_t j) { return drives_.drives(j) ? drives_.rate(j) : dJointGetHingeAngleRate(hinges_[j]); },
      cell_force_n_, frame);
}

Status OdeBackend::do_write(const ActuatorCommand& command, const ContactRequest& contacts) noexcept {
  (void)command;  // its torques reach the engine in do_apply_torques, once per step
  const RobotModel& m = model();
  if (environment().contact == ContactMode::welded && fault() == Status::ok) {
    try {
      for (std::size_t f = 0; f < m.feet().size(); ++f)
        if (contacts.weld[f] != welded_[f]) set_weld(f, contacts.weld[f]);
    } catch (const std::exception& e) {
      return latch_fault(Status::engine_error, e.what());
    } catch (...) {
      return latch_fault(Status::engine_error, "ode: unknown exception while switching a weld");
    }
  }
  return Status::ok;
}

bool OdeBackend::do_joint_rates(std::array<double, kMaxJoints>& rate_radps) const noexcept {
  try {
    const auto& joints = model().joints();
    // The speed-torque line limits the motor: an actuated joint's rate is its rotor's (= the
    // link's when rigid), as the encoder reads it.
    for (std::size_t j = 0; j < joints.size(); ++j)
      rate_radps[j] =
          joints[j].angle_sign * (drives_.drives(j) ? drives_.rate(j) : dJointGetHingeAngleRate(hinges_[j]));
  } catch (...) {
    return false;
  }
  return true;
}

bool OdeBackend::do_ground_truth(LinkPoses& poses) const noexcept {
  try {
    for (std::size_t i = 0; i < model().links().size(); ++i) poses[i] = body_pose(i);
  } catch (...) {
    return false;
  }
  return true;
}

BackendInfo OdeBackend::do_describe() const {
  BackendInfo info;
  info.name = "ode";
  info.engine = "ODE";
  info.engine_version = ZMPCTL_ODE_VERSION;
  info.capabilities = string_list(kCapabilities);
  if (warning_count() > 0)
    info.warnings.push_back(std::to_string(warning_count()) +
                            " ODE warnings (the solver went on); last: " + last_warning());
  info.honoured = {"slope_rad", "gravity_mps2", "external_force_n", "external_force_link", "friction", "contact"};
  if (stage() != BackendStage::created) {
    const bool ready = stage() == BackendStage::ready;
    const auto& links = model().links();
    for (std::size_t i = 0; i < links.size(); ++i) {
      BuiltLink b;
      b.name = links[i].name;
      if (bodies_[i]) {
        dMass mass;
        dBodyGetMass(bodies_[i], &mass);
        b.mass_kg = mass.mass;
        b.inertia_kgm2 = mass.I[2 * 4 + 2];  // I_zz (ODE stores a 3x4 matrix)
        b.com_m = ready ? initial_com_m_[i] : links[i].com_m;
      } else {
        b.mass_kg = links[i].mass_kg;
        b.inertia_kgm2 = links[i].inertia_kgm2;
        b.com_m = links[i].com_m;
      }
      info.links.push_back(b);
    }
    summarise_mass(info);
    // Contact points as the engine holds them: the lowest point of each sphere (its centre
    // minus r along the link's own -y), read back from the geom's world pose.
    const auto& cells = model().load_cells();
    for (std::size_t c = 0; c < cells.size(); ++c) {
      BuiltCell bc;
      bc.name = cells[c].name;
      if (spheres_[c] && ready) {
        const dReal* p = dGeomGetPosition(spheres_[c]);
        const dReal* R = dGeomGetRotation(spheres_[c]);
        const double r = params_.contact_sphere_radius_m;
        bc.position_m = {p[0] - r * R[1], p[1] - r * R[5]};  // column 1 of R is the body's y axis
      } else {
        LinkPoses poses{};
        (void)ground_truth(poses);
        bc.position_m = poses[cells[c].link].apply(cells[c].position_m);
      }
      info.cells.push_back(bc);
    }
  }
  return info;
}

}  // namespace zmpctl::ode
