#include "zmpctl/host/actuator.hpp"

#include <algorithm>
#include <cmath>

namespace zmpctl {

ActuatorOutput::ActuatorOutput(const RobotModel& model, const ActuatorLimits& limits, double period_s)
    : n_(model.joints().size()), limits_(limits), period_s_(period_s) {
  for (std::size_t j = 0; j < n_; ++j) {
    // The model's limit always applies; the scenario may only lower it.
    limits_.torque_limit_nm[j] = std::min(limits_.torque_limit_nm[j], model.joints()[j].torque_limit_nm);
    if (!(limits_.rate_limit_nmps[j] > 0.0)) limits_.rate_limit_nmps[j] = INFINITY;
  }
}

Status ActuatorOutput::apply(double t_s, const JointTorques& in, ActuatorCommand& out) noexcept {
  Status status = Status::ok;
  out.t_s = t_s;
  out.mode = ActuatorMode::torque;
  out.safe_damping_nms = safe_damping();
  for (std::size_t j = 0; j < kMaxJoints; ++j) {
    if (j >= n_) {
      out.tau_nm[j] = 0.0;
      continue;
    }
    double tau = in.driven[j] ? in.tau_nm[j] : 0.0;
    if (!std::isfinite(tau)) {
      tau = 0.0;
      status = Status::not_finite;
    }
    const double lim = limits_.torque_limit_nm[j];
    const double step = limits_.rate_limit_nmps[j] * period_s_;
    double clamped = std::clamp(tau, -lim, lim);
    if (std::isfinite(step)) clamped = std::clamp(clamped, last_[j] - step, last_[j] + step);
    if (clamped != tau && status == Status::ok) status = Status::limit_clamped;
    out.tau_nm[j] = clamped;
    last_[j] = clamped;
  }
  return status;
}

void ActuatorOutput::safe(double t_s, const State& state, ActuatorCommand& out) noexcept {
  out.t_s = t_s;
  out.mode = ActuatorMode::safe;
  out.safe_damping_nms = safe_damping();
  for (std::size_t j = 0; j < kMaxJoints; ++j) {
    double tau = 0.0;
    if (j < n_ && limits_.safe_mode == SafeMode::damping && std::isfinite(state.theta_dot_radps[j]))
      tau = std::clamp(-limits_.safe_damping_nms * state.theta_dot_radps[j], -limits_.torque_limit_nm[j],
                       limits_.torque_limit_nm[j]);
    out.tau_nm[j] = tau;
    last_[j] = tau;
  }
}

}  // namespace zmpctl
