#include "mujoco_backend.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "mujoco_guard.hpp"
#include "mujoco_mjcf.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/sim/environment_checks.hpp"
#include "zmpctl/sim/runaway_limits.hpp"
#include "zmpctl/sim/sim_io.hpp"
#include "zmpctl/sim/weld_split.hpp"

// The weld data layout below is MuJoCo 2.2.2's (anchor, relpose, torquescale); 2.2.1 had 7 fields.
static_assert(mjNEQDATA == 11, "MuJoCo weld eq_data layout: this backend is written for MuJoCo 2.2.2");

namespace zmpctl::mujoco {

namespace {

constexpr const char* kVfsFile = "zmpctl_robot.xml";

int find(const mjModel* m, int type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::runtime_error("mujoco: the compiled model has no \"" + name + "\"");
  return id;
}

}  // namespace

MujocoBackend::MujocoBackend(const nlohmann::json& params) : Backend({"mujoco", false}), params_(parse_params(params)) {
  install_handlers();
}

MujocoBackend::~MujocoBackend() { free_engine(); }

void MujocoBackend::free_engine() noexcept {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
  d_ = nullptr;
  m_ = nullptr;
}

void MujocoBackend::do_load() {
  const RobotModel& model = this->model();
  const Environment& environment = this->environment();
  // MuJoCo's friction coefficient is a finite number (the contact's friction cone).
  if (std::isinf(environment.friction))
    throw ConfigError(ConfigIssue{"", "/environment/friction", "infinite friction for MuJoCo", "a finite number >= 0",
                                  std::to_string(environment.friction),
                                  "MuJoCo has no infinite friction: give a large finite value, e.g. 100"});
  external_link_ = sim::check_environment(model, environment);
  set_physics_step_s(params_.physics_step_s);
  free_engine();
  InitialState reference;  // the reference pose (every q = 0), for describe() before reset
  for (std::size_t j = 0; j < model.joints().size(); ++j) reference.theta_rad[j] = model.joints()[j].theta_from_q(0.0);
  reference.base_link = model.root_link();
  try {
    compile();
    place(reference);
  } catch (const std::exception& e) {
    free_engine();
    throw std::runtime_error(std::string("mujoco: building the model failed: ") + e.what());
  }
}

void MujocoBackend::compile() {
  const RobotModel& m = model();
  const std::string xml = make_mjcf(m, environment(), params_);
  // mjVFS holds 2000 file slots (about 2 MB): on the heap, never on the stack.
  const auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), kVfsFile, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("cannot make the in-memory MJCF file");
  const int file = mj_findFileVFS(vfs.get(), kVfsFile);
  std::memcpy(vfs->filedata[file], xml.data(), xml.size());
  char error[1024] = "";
  // MuJoCo's XML compiler is C++ and reports its errors through `error` (it installs its own
  // error handler while it runs).
  m_ = mj_loadXML(kVfsFile, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m_) throw std::runtime_error(std::string("MJCF rejected: ") + error);

  for (std::size_t i = 0; i < m.links().size(); ++i) body_[i] = find(m_, mjOBJ_BODY, body_name(i));
  for (std::size_t j = 0; j < m.joints().size(); ++j) {
    const int id = find(m_, mjOBJ_JOINT, joint_name(j));
    qpos_adr_[j] = m_->jnt_qposadr[id];
    dof_adr_[j] = m_->jnt_dofadr[id];
  }
  const int rx = find(m_, mjOBJ_JOINT, kRootSlideX);
  root_qpos_ = m_->jnt_qposadr[rx];
  root_dof_ = m_->jnt_dofadr[rx];
  root_hinge_joint_ = find(m_, mjOBJ_JOINT, kRootHinge);
  if (m_->jnt_dofadr[find(m_, mjOBJ_JOINT, kRootSlideY)] != root_dof_ + 1 ||
      m_->jnt_dofadr[root_hinge_joint_] != root_dof_ + 2)
    throw std::runtime_error("the planar root's dofs are not consecutive");
  ground_geom_ = find(m_, mjOBJ_GEOM, kGroundGeom);
  if (m_->ngeom > static_cast<int>(geom_cell_.size())) throw std::runtime_error("too many geoms");
  geom_cell_.fill(-1);
  for (std::size_t c = 0; c < m.load_cells().size(); ++c) {
    cell_geom_[c] = find(m_, mjOBJ_GEOM, cell_geom_name(c));
    geom_cell_[static_cast<std::size_t>(cell_geom_[c])] = static_cast<int>(c);
  }
  for (std::size_t f = 0; f < m.feet().size(); ++f) weld_eq_[f] = find(m_, mjOBJ_EQUALITY, weld_name(f));
}

Pose2 MujocoBackend::root_pose() const noexcept {
  const Link& root = model().links()[model().root_link()];
  const double* q = d_->qpos + root_qpos_;
  Pose2 pose;
  pose.angle_rad = q[2];
  const Vec2 com = root.com_m + Vec2{q[0], q[1]};  // the slides move the CoM from its reference place
  pose.position = com - rotate(root.com_m, pose.angle_rad);
  return pose;
}

void MujocoBackend::place(const InitialState& initial) {
  const RobotModel& m = model();
  if (d_) mj_deleteData(d_);
  d_ = nullptr;
  mjData* d = nullptr;
  if (!guarded([&] { d = mj_makeData(m_); }) || !d)
    throw std::runtime_error(std::string("mj_makeData failed: ") + guard_state().error);
  d_ = d;
  LinkPoses poses{};
  forward_kinematics(m, initial.base_link, initial.base_pose,
                     std::span<const double>(initial.theta_rad.data(), m.joints().size()), poses);
  const std::size_t root = m.root_link();
  const Vec2 root_com = poses[root].apply(m.links()[root].com_m);
  d_->qpos[root_qpos_ + 0] = root_com.x - m.links()[root].com_m.x;
  d_->qpos[root_qpos_ + 1] = root_com.y - m.links()[root].com_m.y;
  d_->qpos[root_qpos_ + 2] = poses[root].angle_rad;
  for (std::size_t j = 0; j < m.joints().size(); ++j)
    d_->qpos[qpos_adr_[j]] = m.joints()[j].q_from_theta(initial.theta_rad[j]);
  // Velocities (mj_makeData left qvel = 0): the root's slides move its CoM, q' = sign θ'.
  LinkRates rates{};
  link_rates(m, initial.base_link, initial.base_pose,
             std::span<const double>(initial.theta_rad.data(), m.joints().size()),
             std::span<const double>(initial.theta_dot_radps.data(), m.joints().size()), rates);
  d_->qvel[root_dof_ + 0] = rates[root].com_mps.x;
  d_->qvel[root_dof_ + 1] = rates[root].com_mps.y;
  d_->qvel[root_dof_ + 2] = rates[root].omega_radps;
  for (std::size_t j = 0; j < m.joints().size(); ++j)
    d_->qvel[dof_adr_[j]] = m.joints()[j].angle_sign * initial.theta_dot_radps[j];
  // Contacts of every cell on, every weld off (a previous run may have left them switched).
  for (std::size_t c = 0; c < m.load_cells().size(); ++c) m_->geom_conaffinity[cell_geom_[c]] = 1;
  for (std::size_t f = 0; f < m.feet().size(); ++f) m_->eq_active[weld_eq_[f]] = 0;
  welded_.fill(false);
  if (external_link_ != RobotModel::npos) {
    double* x = d_->xfrc_applied + 6 * body_[external_link_];  // at the body's CoM, world frame
    x[0] = environment().external_force_n.x;
    x[1] = environment().external_force_n.y;
  }
  if (!guarded([this] { mj_kinematics(m_, d_); })) throw std::runtime_error(guard_state().error);
  // The tree reproduces the given poses if the model and the angles are consistent.
  for (std::size_t i = 0; i < m.links().size(); ++i) {
    const Vec2 c = poses[i].apply(m.links()[i].com_m);
    const double* x = d_->xipos + 3 * body_[i];
    const double gap = std::hypot(x[0] - c.x, x[1] - c.y);
    if (!(gap < 1e-9))
      throw std::runtime_error("link \"" + m.links()[i].name + "\" placed " + std::to_string(gap) +
                               " m from its forward-kinematics pose (inconsistent model)");
  }
  if (environment().contact == ContactMode::welded)
    for (std::size_t f = 0; f < m.feet().size(); ++f) set_weld(f, true);
  hinge_torque_nm_.fill(0.0);
  // The first frame carries the loads of the initial state (as Simbody's): one forward pass.
  if (!guarded([this] { mj_forward(m_, d_); })) throw std::runtime_error(guard_state().error);
  update_cell_forces();

  // The model as built and placed, read back from mjModel / mjData.
  for (std::size_t i = 0; i < m.links().size(); ++i) {
    const int b = body_[i];
    BuiltLink& bl = built_links_[i];
    bl.name = m.links()[i].name;
    bl.mass_kg = m_->body_mass[b];
    bl.inertia_kgm2 = m_->body_inertia[3 * b + 2];
    bl.com_m = {d_->xipos[3 * b], d_->xipos[3 * b + 1]};
  }
  const double r = params_.contact_sphere_radius_m;
  for (std::size_t c = 0; c < m.load_cells().size(); ++c) {
    const double* p = d_->geom_xpos + 3 * cell_geom_[c];
    const double* R = d_->geom_xmat + 9 * cell_geom_[c];  // row-major; column 1 is the geom's y axis
    built_cells_[c] = {p[0] - r * R[1], p[1] - r * R[4]};
  }
}

void MujocoBackend::do_reset(const InitialState& initial) {
  // A fresh mjData every reset: identical runs start from identical engine state (warm starts
  // included), and data left behind by an engine error is never stepped again.
  try {
    place(initial);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("mujoco: reset failed: ") + e.what());
  }
  t_s_ = 0.0;
  sequence_ = 0;
  warnings_at_reset_ = guard_state().warnings;
}

void MujocoBackend::set_weld(std::size_t foot, bool on) noexcept {
  const RobotModel& m = model();
  const Foot& f = m.feet()[foot];
  if (on) {
    // Weld the foot where it is now (its pose from qpos: d_->xpos is from before the last step).
    // MuJoCo 2.2.2's weld data (mjNEQDATA = 11): anchor in body2's frame [0..2], the point of
    // body1 it must meet, in body1's frame [3..5], the relative orientation [6..9] (zero when
    // conj(q2)·q1·rel has no vector part), torquescale [10] (left as compiled, 1). Body 1 is the
    // world, body 2 the foot, whose frame is at its CoM: anchor 0, the CoM's world position, and
    // rel = q_foot.
    LinkPoses poses{};
    std::array<double, kMaxJoints> theta{};
    for (std::size_t j = 0; j < m.joints().size(); ++j) theta[j] = m.joints()[j].theta_from_q(d_->qpos[qpos_adr_[j]]);
    forward_kinematics(m, m.root_link(), root_pose(), std::span<const double>(theta.data(), m.joints().size()), poses);
    const Vec2 com = poses[f.link].apply(m.links()[f.link].com_m);
    double* data = m_->eq_data + mjNEQDATA * weld_eq_[foot];
    data[0] = data[1] = data[2] = 0.0;
    data[3] = com.x;
    data[4] = com.y;
    data[5] = 0.0;
    data[6] = std::cos(0.5 * poses[f.link].angle_rad);
    data[7] = 0.0;
    data[8] = 0.0;
    data[9] = std::sin(0.5 * poses[f.link].angle_rad);
  }
  m_->eq_active[weld_eq_[foot]] = on ? 1 : 0;
  // A welded foot's cells do not touch the ground (the weld carries the foot, as on ODE/Simbody).
  m_->geom_conaffinity[cell_geom_[f.inner_cell]] = on ? 0 : 1;
  m_->geom_conaffinity[cell_geom_[f.outer_cell]] = on ? 0 : 1;
  welded_[foot] = on;
}

void MujocoBackend::update_cell_forces() noexcept {
  const RobotModel& m = model();
  cell_force_n_.fill(0.0);
  // Contacts: mj_contactForce gives the force in the contact frame (rows of contact.frame:
  // normal, tangent 1, tangent 2), acting on geom2 and opposite on geom1 (as mj_rnePostConstraint
  // applies it); the cell reports the world y component of the ground's force on the foot.
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& con = d_->contact[i];
    if (con.efc_address < 0) continue;
    double sign = 1.0;
    int cell = geom_cell_[static_cast<std::size_t>(con.geom2)];
    if (cell < 0) {
      cell = geom_cell_[static_cast<std::size_t>(con.geom1)];
      sign = -1.0;
    }
    if (cell < 0) continue;
    mjtNum f[6];
    mj_contactForce(m_, d_, i, f);
    const double fy = f[0] * con.frame[1] + f[1] * con.frame[4] + f[2] * con.frame[7];
    cell_force_n_[static_cast<std::size_t>(cell)] += sign * fy;
  }
  // Welded feet: the weld's generalised force J^T f on the planar root's dofs is the ground's
  // wrench on the foot (slide x, slide y: the force; root hinge: the moment about the hinge's
  // anchor), exact whatever rows MuJoCo uses for the weld; split into the cells (docs/model.md §2.5).
  const auto& feet = m.feet();
  const int nv = m_->nv;
  for (std::size_t f = 0; f < feet.size(); ++f) {
    if (!welded_[f]) continue;
    double q[3] = {0.0, 0.0, 0.0};
    for (int r = 0; r < d_->nefc; ++r) {
      if (d_->efc_type[r] != mjCNSTR_EQUALITY || d_->efc_id[r] != weld_eq_[f]) continue;
      const double* J = d_->efc_J + static_cast<std::ptrdiff_t>(r) * nv + root_dof_;
      for (int k = 0; k < 3; ++k) q[k] += J[k] * d_->efc_force[r];
    }
    const double* anchor = d_->xanchor + 3 * root_hinge_joint_;
    const int b = body_[feet[f].link];
    const double* x = d_->xipos + 3 * b;  // body frame = CoM
    const double* R = d_->xmat + 9 * b;
    const Vec2 com = m.links()[feet[f].link].com_m;
    auto world = [&](Vec2 p) {
      const Vec2 l = p - com;
      return Vec2{x[0] + R[0] * l.x + R[1] * l.y, x[1] + R[3] * l.x + R[4] * l.y};
    };
    const Vec2 a = world(m.load_cells()[feet[f].inner_cell].position_m);
    const Vec2 c = world(m.load_cells()[feet[f].outer_cell].position_m);
    const CellPair split = split_vertical_load({q[0], q[1]}, q[2], {anchor[0], anchor[1]}, a, c);
    cell_force_n_[feet[f].inner_cell] = split.a;
    cell_force_n_[feet[f].outer_cell] = split.b;
  }
}

void MujocoBackend::do_apply_torques(const std::array<double, kMaxJoints>& tau_nm) noexcept {
  const auto& joints = model().joints();
  for (std::size_t j = 0; j < joints.size(); ++j) hinge_torque_nm_[j] = joints[j].hinge_torque(tau_nm[j]);
}

Status MujocoBackend::step_once(double t_before_s) noexcept {
  const RobotModel& m = model();
  for (std::size_t j = 0; j < m.joints().size(); ++j) d_->qfrc_applied[dof_adr_[j]] = hinge_torque_nm_[j];
  const double engine_time_before = d_->time;
  if (!guarded([this] { mj_step(m_, d_); })) {
    char msg[640];
    std::snprintf(msg, sizeof msg, "mujoco: error at t = %.6f s: %s", t_before_s, guard_state().error);
    return latch_fault(Status::engine_error, msg);
  }
  // MuJoCo hides a divergence: mj_checkPos/Vel/Acc reset the data (time back to 0) and count a
  // warning. That is a fault of this run at this time, never a silent restart.
  for (const int w : {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC}) {
    if (d_->warning[w].number == 0 && !(d_->time < engine_time_before)) continue;
    const int dof = d_->warning[w].lastinfo;
    const char* what = w == mjWARN_BADQPOS ? "position" : w == mjWARN_BADQVEL ? "velocity" : "acceleration";
    const char* signal = dof == root_dof_       ? "root x"
                         : dof == root_dof_ + 1 ? "root y"
                         : dof == root_dof_ + 2 ? "root angle"
                                                : "";
    for (std::size_t j = 0; j < m.joints().size() && !*signal; ++j)
      if (dof_adr_[j] == dof) signal = m.joints()[j].name.c_str();
    char msg[512];
    std::snprintf(msg, sizeof msg,
                  "mujoco: the simulation diverged at t = %.6f s: a non-finite or huge %s of dof %d (%s); "
                  "MuJoCo reset its state, the run stops here",
                  t_before_s, d_->warning[w].number ? what : "state", dof, signal);
    return latch_fault(Status::not_finite, msg);
  }
  if (d_->warning[mjWARN_CONTACTFULL].number > 0 || d_->warning[mjWARN_CNSTRFULL].number > 0) {
    char msg[256];
    std::snprintf(msg, sizeof msg, "mujoco: the contact or constraint buffer overflowed at t = %.6f s", t_before_s);
    return latch_fault(Status::engine_error, msg);
  }
  update_cell_forces();
  for (int i = 0; i < m_->nq; ++i)
    if (!std::isfinite(d_->qpos[i])) return latch_fault(Status::not_finite, "mujoco: the state is not finite");
  for (int i = 0; i < m_->nv; ++i) {
    if (!std::isfinite(d_->qvel[i])) return latch_fault(Status::not_finite, "mujoco: the state is not finite");
    const bool slide = i == root_dof_ || i == root_dof_ + 1;
    if (std::abs(d_->qvel[i]) > (slide ? kMaxSpeed_mps : kMaxAngularSpeed_radps) ||
        (slide && std::abs(d_->qpos[root_qpos_ + (i - root_dof_)]) > kMaxDistance_m))
      return latch_fault(Status::runaway, "mujoco: " ZMPCTL_RUNAWAY_MESSAGE);
  }
  for (std::size_t c = 0; c < m.load_cells().size(); ++c)
    if (!std::isfinite(cell_force_n_[c])) return latch_fault(Status::not_finite, "mujoco: a cell force is not finite");
  return Status::ok;
}

Status MujocoBackend::do_step(double h_s) noexcept {
  m_->opt.timestep = h_s;
  const Status s = step_once(t_s_);
  if (s != Status::ok) return s;
  t_s_ += h_s;
  return Status::ok;
}

Status MujocoBackend::do_read(SensorFrame& frame) noexcept {
  return fill_sim_frame(
      model(), t_s_, ++sequence_, [this](std::size_t j) { return d_->qpos[qpos_adr_[j]]; },
      [this](std::size_t j) { return d_->qvel[dof_adr_[j]]; }, cell_force_n_, frame);
}

Status MujocoBackend::do_write(const ActuatorCommand& command, const ContactRequest& contacts) noexcept {
  (void)command;  // its torques reach the engine in do_apply_torques, once per step
  const RobotModel& m = model();
  if (environment().contact == ContactMode::welded && fault() == Status::ok)
    for (std::size_t f = 0; f < m.feet().size(); ++f)
      if (contacts.weld[f] != welded_[f]) set_weld(f, contacts.weld[f]);
  return Status::ok;
}

bool MujocoBackend::do_joint_rates(std::array<double, kMaxJoints>& rate_radps) const noexcept {
  if (!d_) return false;
  const auto& joints = model().joints();
  for (std::size_t j = 0; j < joints.size(); ++j) rate_radps[j] = joints[j].angle_sign * d_->qvel[dof_adr_[j]];
  return true;
}

bool MujocoBackend::do_ground_truth(LinkPoses& poses) const noexcept {
  if (!d_) return false;
  const RobotModel& m = model();
  std::array<double, kMaxJoints> theta{};
  for (std::size_t j = 0; j < m.joints().size(); ++j) theta[j] = m.joints()[j].theta_from_q(d_->qpos[qpos_adr_[j]]);
  forward_kinematics(m, m.root_link(), root_pose(), std::span<const double>(theta.data(), m.joints().size()), poses);
  return true;
}

BackendInfo MujocoBackend::do_describe() const {
  BackendInfo info;
  info.name = "mujoco";
  info.engine = "MuJoCo";
  info.engine_version = mj_versionString();
  info.capabilities = string_list(kCapabilities);
  info.honoured = {"slope_rad", "gravity_mps2", "external_force_n", "external_force_link", "friction", "contact"};
  if (stage() != BackendStage::created && m_ && d_) {
    for (std::size_t i = 0; i < model().links().size(); ++i) info.links.push_back(built_links_[i]);
    summarise_mass(info);
    for (std::size_t c = 0; c < model().load_cells().size(); ++c)
      info.cells.push_back(BuiltCell{model().load_cells()[c].name, built_cells_[c]});
    const unsigned long w = guard_state().warnings - warnings_at_reset_;
    if (w > 0)
      info.warnings.push_back(std::to_string(w) +
                              " MuJoCo warnings since the last reset; last: " + guard_state().warning);
    if (d_->warning[mjWARN_INERTIA].number > 0)
      info.warnings.push_back(std::to_string(d_->warning[mjWARN_INERTIA].number) +
                              " steps with a (near) singular inertia matrix");
  }
  return info;
}

}  // namespace zmpctl::mujoco
