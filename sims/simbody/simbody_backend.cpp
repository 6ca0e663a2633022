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
#include "zmpctl/sim/lockstep.hpp"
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
      throw ConfigError(ConfigIssue{"", "/joints/" + std::to_string(j) + "/actuator/rotor_inertia_kgm2",
                                    "joint \"" + joint.name +
                                        "\": a compliant transmission (stiffness_nm_per_rad > 0) needs a rotor "
                                        "inertia: the rotor is a degree of freedom of its own (simbody)",
                                    "a number > 0", std::to_string(joint.actuator.rotor_inertia_kgm2),
                                    "give the motor's rotor inertia, or make the transmission rigid "
                                    "(stiffness_nm_per_rad 0)"});
  }
}

}  // namespace

SimbodyBackend::SimbodyBackend(const nlohmann::json& params) : params_(parse_params(params)) {}

SimbodyBackend::~SimbodyBackend() = default;

void SimbodyBackend::load(const RobotModel& model, const Environment& environment) {
  external_link_ = sim::check_environment(model, environment);
  check_drives(model);
  ready_ = false;
  engine_.reset();
  model_.emplace(model);
  environment_ = environment;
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
  const RobotModel& m = *model_;
  engine_.reset();
  engine_ = std::make_unique<Engine>(m, environment_, params_, external_link_);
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
  engine_->place(poses, q, root_u, u, environment_.contact == ContactMode::welded);
}

void SimbodyBackend::reset(const InitialState& initial) {
  if (!model_) throw std::logic_error("simbody: reset() called before load()");
  const RobotModel& m = *model_;
  if (initial.base_link >= m.links().size())
    throw std::invalid_argument("simbody: reset(): base_link " + std::to_string(initial.base_link) +
                                " out of range (the robot has " + std::to_string(m.links().size()) + " links)");
  for (std::size_t j = 0; j < m.joints().size(); ++j)
    if (!std::isfinite(initial.theta_rad[j]))
      throw std::invalid_argument("simbody: reset(): initial angle of joint \"" + m.joints()[j].name +
                                  "\" is not finite");
  ready_ = false;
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
  fault_ = Status::ok;
  fault_message_[0] = '\0';
  ready_ = true;
}

void SimbodyBackend::latch(Status s, const char* message) noexcept {
  fault_ = s;
  set_fault_message(fault_message_, message);
}

Status SimbodyBackend::advance(double dt_s) noexcept {
  if (const Status pre = lockstep_precheck(ready_, fault_, dt_s); pre != Status::ok) return pre;
  if (dt_s == 0.0) return Status::ok;
  const LockstepSplit split = lockstep_split(dt_s, params_.physics_step_s);
  try {
    for (std::uint64_t i = 0; i < split.n; ++i) {
      engine_->advance(split.step_s);
      t_s_ += split.step_s;
      switch (engine_->check()) {
        case Health::ok:
          break;
        case Health::not_finite:
          latch(Status::not_finite, "simbody: the state is not finite");
          return fault_;
        case Health::runaway:
          latch(Status::runaway, "simbody: " ZMPCTL_RUNAWAY_MESSAGE);
          return fault_;
      }
    }
  } catch (const std::exception& e) {
    latch(Status::engine_error, e.what());
    return fault_;
  } catch (...) {
    latch(Status::engine_error, "simbody: unknown exception");
    return fault_;
  }
  return Status::ok;
}

Status SimbodyBackend::read(SensorFrame& frame) noexcept {
  if (!ready_) return Status::not_configured;
  // q(j), u(j) may throw a SimTK exception: fill_sim_frame reports it as engine_error.
  return fill_sim_frame(
      *model_, fault_, t_s_, ++sequence_, [this](std::size_t j) { return engine_->q(j); },
      [this](std::size_t j) { return engine_->u(j); }, engine_->cell_forces_n(), frame);
}

Status SimbodyBackend::write(const ActuatorCommand& command, const ContactRequest& contacts) noexcept {
  if (!ready_) return Status::not_configured;
  const RobotModel& m = *model_;
  const Status s = hinge_torques_from(m, command, hinge_torque_nm_);
  engine_->set_hinge_torques(hinge_torque_nm_);
  if (environment_.contact == ContactMode::welded && fault_ == Status::ok) {
    try {
      for (std::size_t f = 0; f < m.feet().size(); ++f)
        if (contacts.weld[f] != engine_->welded(f)) engine_->set_weld(f, contacts.weld[f]);
    } catch (const std::exception& e) {
      latch(Status::engine_error, e.what());
    } catch (...) {
      latch(Status::engine_error, "simbody: unknown exception while switching a weld");
    }
  }
  return fault_ != Status::ok ? fault_ : s;
}

bool SimbodyBackend::ground_truth(LinkPoses& poses) const noexcept {
  if (!ready_ || !engine_ || fault_ == Status::engine_error) return false;
  try {
    engine_->link_poses(poses);
  } catch (...) {
    return false;
  }
  return true;
}

BackendInfo SimbodyBackend::describe() const {
  BackendInfo info;
  info.name = "simbody";
  info.engine = "Simbody";
  info.engine_version = Engine::version();
  info.capabilities = string_list(kCapabilities);
  info.honoured = {"slope_rad", "gravity_mps2", "external_force_n", "external_force_link", "friction", "contact"};
  info.physics_step_s = params_.physics_step_s;
  if (model_ && engine_) {
    // Read back from the Simbody system at the last reset (or the reference pose after load).
    const auto& links = model_->links();
    for (std::size_t i = 0; i < links.size(); ++i) {
      BuiltLink b;
      b.name = links[i].name;
      b.mass_kg = engine_->built_mass_kg(i);
      b.inertia_kgm2 = engine_->built_inertia_kgm2(i);
      b.com_m = engine_->built_com_m(i);
      info.links.push_back(b);
    }
    summarise_mass(info);
    const auto& cells = model_->load_cells();
    for (std::size_t c = 0; c < cells.size(); ++c)
      info.cells.push_back(BuiltCell{cells[c].name, engine_->built_cell_m(c)});
    if (std::string w = engine_->warnings(); !w.empty()) info.warnings.push_back(std::move(w));
  }
  return info;
}

}  // namespace zmpctl::simbody
