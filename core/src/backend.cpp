// Backend's public face (backend.hpp): the lifecycle and input checks, the fault latch and the
// physics-step loop every engine shares, around the do_* hooks the engines implement.
#include "zmpctl/backend.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "zmpctl/host/actuator_chain.hpp"
#include "zmpctl/host/lockstep_split.hpp"

namespace zmpctl {

namespace {

[[noreturn]] void out_of_order(const BackendTraits& traits, const char* call, BackendStage stage, const char* needs) {
  throw std::logic_error(std::string(traits.name) + ": " + call + " called in stage " + to_string(stage) +
                         "; expected " + needs);
}

}  // namespace

Backend::Backend(const BackendTraits& traits) noexcept : traits_(traits) {}

Backend::~Backend() = default;

void Backend::load(const RobotModel& model, const Environment& environment) {
  stage_ = BackendStage::created;
  model_.emplace(model);
  environment_ = environment;
  fault_ = Status::ok;
  fault_message_[0] = '\0';
  applied_recorded_ = false;
  try {
    do_load();
  } catch (...) {
    model_.reset();
    throw;
  }
  const double h = physics_step_s_;
  if (!(std::isfinite(h) && h >= 0.0) || (traits_.realtime && h != 0.0)) {
    model_.reset();
    throw std::logic_error(std::string(traits_.name) + ": load() set physics_step_s " + std::to_string(h) +
                           " s; expected a finite step > 0 (a simulator) or 0 (hardware, recorded frames)");
  }
  // The drives' signal chain runs in the host for a simulated robot only: a real robot's drives
  // are real. Built here (it allocates its delay line) and checked against the physics step
  // (throws ConfigError for a delay that is not a whole number of steps).
  chain_.reset();
  if (h > 0.0 && model_->has_actuators()) {
    try {
      chain_ = std::make_unique<ActuatorChain>(*model_, h);
    } catch (...) {
      model_.reset();
      throw;
    }
  }
  stage_ = BackendStage::loaded;
}

void Backend::activate() {
  if (stage_ == BackendStage::created) out_of_order(traits_, "activate()", stage_, "loaded (call load() first)");
  do_activate();
}

void Backend::reset(const InitialState& initial) {
  if (stage_ == BackendStage::created) out_of_order(traits_, "reset()", stage_, "loaded (call load() first)");
  const RobotModel& m = *model_;
  const std::string who = std::string(traits_.name) + ": reset(): ";
  if (initial.base_link >= m.links().size())
    throw std::invalid_argument(who + "base_link " + std::to_string(initial.base_link) +
                                " out of range (the robot has " + std::to_string(m.links().size()) + " links)");
  for (std::size_t j = 0; j < m.joints().size(); ++j)
    if (!std::isfinite(initial.theta_rad[j]) || !std::isfinite(initial.theta_dot_radps[j]))
      throw std::invalid_argument(who + "initial angle or rate of joint \"" + m.joints()[j].name + "\" is not finite");
  stage_ = BackendStage::loaded;  // not ready until the engine has placed the robot
  fault_ = Status::ok;
  fault_message_[0] = '\0';
  applied_recorded_ = false;
  tau_cmd_nm_.fill(0.0);
  do_reset(initial);
  if (chain_) {
    chain_->reset();
    if (!do_joint_rates(rate_radps_))
      throw std::logic_error(std::string(traits_.name) +
                             ": the robot has actuators, and this backend gives no joint rates for the actuator "
                             "chain (do_joint_rates)");
  }
  stage_ = BackendStage::ready;
}

Status Backend::read(SensorFrame& frame) noexcept {
  if (stage_ != BackendStage::ready) return Status::not_configured;
  const Status s = do_read(frame);
  return fault_ != Status::ok ? fault_ : s;
}

Status Backend::write(const ActuatorCommand& command, const ContactRequest& contacts) noexcept {
  if (stage_ != BackendStage::ready) return Status::not_configured;
  // Never let a NaN into the engine state: a non-finite torque is 0, and reported.
  ActuatorCommand checked = command;
  Status s = Status::ok;
  const bool torque_mode = command.mode == ActuatorMode::torque;
  const std::size_t n = model_->joints().size();
  for (std::size_t j = 0; j < kMaxJoints; ++j) {
    if (j < n && torque_mode && !std::isfinite(checked.tau_nm[j])) {
      checked.tau_nm[j] = 0.0;
      s = Status::not_finite;
    }
    // Only a torque command drives a simulated joint; disabled and safe apply no torque.
    tau_cmd_nm_[j] = j < n && torque_mode ? checked.tau_nm[j] : 0.0;
  }
  const Status w = do_write(checked, contacts);
  if (fault_ != Status::ok) return fault_;
  if (s != Status::ok) return s;
  return w;
}

Status Backend::advance(double dt_s) noexcept {
  if (stage_ != BackendStage::ready) return Status::not_configured;
  const bool stepped = physics_step_s_ > 0.0;
  if (stepped && fault_ != Status::ok) return fault_;  // a world that faulted is never stepped again
  if (!(dt_s >= 0.0) || !std::isfinite(dt_s)) return Status::not_configured;
  if (!stepped) {  // hardware or recorded frames: the tick's time has passed
    const Status s = do_step(dt_s);
    return fault_ != Status::ok ? fault_ : s;
  }
  if (dt_s == 0.0) return Status::ok;
  const LockstepSplit split = lockstep_split(dt_s, physics_step_s_);
  for (std::uint64_t i = 0; i < split.n; ++i) {
    if (chain_) {
      // The torque each drive delivers during this step (delay, lag, D/A, limits: model.hpp
      // Actuator), from the command held since the last write and the joint rates now.
      if (!do_joint_rates(rate_radps_)) return latch_fault(Status::engine_error, nullptr);
      chain_->step(tau_cmd_nm_, rate_radps_, tau_step_nm_);
      do_apply_torques(tau_step_nm_);
    } else {
      do_apply_torques(tau_cmd_nm_);
    }
    const Status s = do_step(split.step_s);
    if (s != Status::ok) return latch_fault(s, nullptr);  // kept if the engine latched with its message
  }
  return Status::ok;
}

bool Backend::applied_command(ActuatorCommand& command) const noexcept {
  if (!applied_recorded_) return false;
  command = applied_;
  return true;
}

bool Backend::ground_truth(LinkPoses& poses) const noexcept {
  // After an engine error the engine's state is not trusted (it may be half-updated).
  if (stage_ != BackendStage::ready || fault_ == Status::engine_error) return false;
  return do_ground_truth(poses);
}

BackendInfo Backend::describe() const {
  BackendInfo info = do_describe();
  info.physics_step_s = physics_step_s_;
  return info;
}

Status Backend::latch_fault(Status s, const char* message) noexcept {
  if (s == Status::ok || fault_ != Status::ok) return fault_;  // the first fault is the one reported
  fault_ = s;
  if (message) {
    const std::size_t len = std::min(std::strlen(message), fault_message_.size() - 1);
    std::memcpy(fault_message_.data(), message, len);
    fault_message_[len] = '\0';
  } else {
    std::snprintf(fault_message_.data(), fault_message_.size(), "%s: %s", traits_.name, to_string(s));
  }
  return fault_;
}

void Backend::record_applied(const ActuatorCommand& command) noexcept {
  applied_ = command;
  applied_recorded_ = true;
}

}  // namespace zmpctl
