#include "simbody_backend.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "simbody_engine.hpp"
#include "zmpctl/sim/environment_checks.hpp"
#include "zmpctl/sim/runaway_limits.hpp"
#include "zmpctl/sim/sim_io.hpp"
#include "zmpctl/error.hpp"

namespace zmpctl::simbody {

namespace {

void check_drives(const RobotModel& model) {
  // A compliant transmission makes the rotor a degree of freedom of its own: without inertia its
  // equation of motion is singular (Simbody cannot invert the mass matrix). Refuse it here.
  for (std::size_t j = 0; j < model.joints().size(); ++j) {
    const Joint& joint = model.joints()[j];
    if (joint.has_actuator && joint.actuator.compliant() && !(joint.actuator.rotor_inertia_kgm2 > 0.0))
      throw ConfigError(ConfigIssue{model.source_file(), model.actuator_pointer(j, "rotor_inertia_kgm2"),
                                    "joint \"" + joint.name +
                                        "\": a compliant transmission (stiffness_nm_per_rad > 0) needs a rotor "
                                        "inertia: the rotor is a degree of freedom of its own (simbody)",
                                    "a number > 0", std::to_string(joint.actuator.rotor_inertia_kgm2),
                                    "give the motor's rotor inertia, or make the transmission rigid "
                                    "(stiffness_nm_per_rad 0)"});
  }
}

}  // namespace

SimbodyBackend::SimbodyBackend(const nlohmann::json& params)
    : Backend({"simbody", false}), params_(parse_params(params)) {}

SimbodyBackend::~SimbodyBackend() = default;

void SimbodyBackend::do_load() {
  const RobotModel& model = this->model();
  external_link_ = sim::check_environment(model, environment());
  check_drives(model);
  set_physics_step_s(params_.physics_step_s);
  engine_.reset();
  // Build now (so describe() can report the model as built before the first reset), in the
  // reference pose: every engine angle q = 0, the root link at the origin.
  InitialState reference;
  for (std::size_t j = 0; j < model.joints().size(); ++j) reference.theta_rad[j] = model.joints()[j].theta_from_q(0.0);
  reference.base_link = model.root_link();
  try {
    build_and_place(reference);
  } catch (const std::exception& e) {
    engine_.reset();
    throw std::runtime_error(std::string("simbody: building the model failed: ") + e.what());
  }
}

void SimbodyBackend::build_and_place(const InitialState& initial) {
  const RobotModel& m = model();
  engine_.reset();
  engine_ = std::make_unique<Engine>(m, environment(), params_, external_link_);
  LinkPoses poses{};
  forward_kinematics(m, initial.base_link, initial.base_pose,
                     std::span<const double>(initial.theta_rad.data(), m.joints().size()), poses);
  std::array<double, kMaxJoints> q{}, u{};
  for (std::size_t j = 0; j < m.joints().size(); ++j) {
    q[j] = m.joints()[j].q_from_theta(initial.theta_rad[j]);
    u[j] = m.joints()[j].angle_sign * initial.theta_dot_radps[j];
  }
  LinkRates rates{};
  link_rates(m, initial.base_link, initial.base_pose,
             std::span<const double>(initial.theta_rad.data(), m.joints().size()),
             std::span<const double>(initial.theta_dot_radps.data(), m.joints().size()), rates);
  // Welded mode: every foot starts welded where it stands (as the ODE backend).
  const std::size_t root = m.root_link();
  const std::array<double, 3> root_u = {rates[root].omega_radps, rates[root].origin_mps.x, rates[root].origin_mps.y};
  engine_->place(poses, q, root_u, u, environment().contact == ContactMode::welded);
}

void SimbodyBackend::do_reset(const InitialState& initial) {
  // A fresh system every reset: identical runs start from identical engine state, and a
  // system left behind by an engine error is never stepped again.
  try {
    build_and_place(initial);
  } catch (const std::exception& e) {
    engine_.reset();
    throw std::runtime_error(std::string("simbody: reset failed: ") + e.what());
  }
  hinge_torque_nm_.fill(0.0);
  t_s_ = 0.0;
  sequence_ = 0;
}

void SimbodyBackend::do_apply_torques(const std::array<double, kMaxJoints>& tau_nm) noexcept {
  const auto& joints = model().joints();
  for (std::size_t j = 0; j < joints.size(); ++j) hinge_torque_nm_[j] = joints[j].hinge_torque(tau_nm[j]);
  engine_->set_hinge_torques(hinge_torque_nm_);
}

Status SimbodyBackend::do_step(double h_s) noexcept {
  try {
    engine_->advance(h_s);
    t_s_ += h_s;
    switch (engine_->check()) {
      case Health::ok:
        break;
      case Health::not_finite:
        return latch_fault(Status::not_finite, "simbody: the state is not finite");
      case Health::runaway:
        return latch_fault(Status::runaway, "simbody: " ZMPCTL_RUNAWAY_MESSAGE);
    }
  } catch (const std::exception& e) {
    return latch_fault(Status::engine_error, e.what());
  } catch (...) {
    return latch_fault(Status::engine_error, "simbody: unknown exception");
  }
  return Status::ok;
}

Status SimbodyBackend::do_read(SensorFrame& frame) noexcept {
  // q(j), u(j) may throw a SimTK exception: fill_sim_frame reports it as engine_error.
  return fill_sim_frame(
      model(), t_s_, ++sequence_, [this](std::size_t j) { return engine_->q(j); },
      [this](std::size_t j) { return engine_->u(j); }, engine_->cell_forces_n(), frame);
}

Status SimbodyBackend::do_write(const ActuatorCommand& command, const ContactRequest& contacts) noexcept {
  (void)command;  // its torques reach the engine in do_apply_torques, once per step
  const RobotModel& m = model();
  if (environment().contact == ContactMode::welded && fault() == Status::ok) {
    try {
      for (std::size_t f = 0; f < m.feet().size(); ++f)
        if (contacts.weld[f] != engine_->welded(f)) engine_->set_weld(f, contacts.weld[f]);
    } catch (const std::exception& e) {
      return latch_fault(Status::engine_error, e.what());
    } catch (...) {
      return latch_fault(Status::engine_error, "simbody: unknown exception while switching a weld");
    }
  }
  return Status::ok;
}

bool SimbodyBackend::do_joint_rates(std::array<double, kMaxJoints>& rate_radps) const noexcept {
  if (!engine_) return false;
  try {  // u(j) may throw a SimTK exception
    const auto& joints = model().joints();
    for (std::size_t j = 0; j < joints.size(); ++j) rate_radps[j] = joints[j].angle_sign * engine_->u(j);
  } catch (...) {
    return false;
  }
  return true;
}

bool SimbodyBackend::do_ground_truth(LinkPoses& poses) const noexcept {
  if (!engine_) return false;
  try {
    engine_->link_poses(poses);
  } catch (...) {
    return false;
  }
  return true;
}

BackendInfo SimbodyBackend::do_describe() const {
  BackendInfo info;
  info.name = "simbody";
  info.engine = "Simbody";
  info.engine_version = Engine::version();
  info.capabilities = string_list(kCapabilities);
  info.honoured = {"slope_rad", "gravity_mps2", "external_force_n", "external_force_link", "friction", "contact"};
  if (stage() != BackendStage::created && engine_) {
    // Read back from the Simbody system at the last reset (or the reference pose after load).
    const auto& links = model().links();
    for (std::size_t i = 0; i < links.size(); ++i) {
      BuiltLink b;
      b.name = links[i].name;
      b.mass_kg = engine_->built_mass_kg(i);
      b.inertia_kgm2 = engine_->built_inertia_kgm2(i);
      b.com_m = engine_->built_com_m(i);
      info.links.push_back(b);
    }
    summarise_mass(info);
    const auto& cells = model().load_cells();
    for (std::size_t c = 0; c < cells.size(); ++c)
      info.cells.push_back(BuiltCell{cells[c].name, engine_->built_cell_m(c)});
    if (std::string w = engine_->warnings(); !w.empty()) info.warnings.push_back(std::move(w));
  }
  return info;
}

}  // namespace zmpctl::simbody
