// Fall detection and the measurement checks that stop a run (host/fall_detector.hpp).
#include "zmpctl/host/fall_detector.hpp"

#include <cmath>

namespace zmpctl {

bool FallDetector::check_measurement(const SensorFrame& frame, StopCause& cause) const noexcept {
  bool found = false;
  for (std::size_t j = 0; j < schema_.joints; ++j) {
    const bool angle_ok = std::isfinite(frame.theta_rad[j]);
    if (!angle_ok || !std::isfinite(frame.theta_dot_radps[j])) {
      cause.status = Status::not_finite;
      cause.signal = static_cast<int>(angle_ok ? schema_.qd(j) : schema_.q(j));
      cause.value = angle_ok ? frame.theta_dot_radps[j] : frame.theta_rad[j];
      found = true;
    } else if (std::abs(frame.theta_dot_radps[j]) > fall_.max_joint_speed_radps) {
      cause.status = Status::runaway;
      cause.signal = static_cast<int>(schema_.qd(j));
      cause.value = frame.theta_dot_radps[j];
      found = true;
    }
  }
  for (std::size_t k = 0; k < schema_.cells; ++k)
    if (!std::isfinite(frame.cell_force_n[k])) {
      cause.status = Status::not_finite;
      cause.signal = static_cast<int>(schema_.force(k));
      cause.value = frame.cell_force_n[k];
      found = true;
    }
  return found;
}

bool FallDetector::check_fall(const State& state, StopCause& cause) noexcept {
  if (std::abs(state.phi_rad) > fall_.max_abs_phi_rad) {
    cause.fell = true;
    cause.signal = static_cast<int>(LogSchema::kPhi);
    cause.value = state.phi_rad;
    return true;
  }
  if (state.force_total_n < 1.0) {
    if (unloaded_since_s_ < 0.0) unloaded_since_s_ = state.t_s;
    if (state.t_s - unloaded_since_s_ > fall_.max_unloaded_s) {
      cause.fell = true;
      cause.signal = static_cast<int>(LogSchema::kForce);
      cause.value = state.force_total_n;
      return true;
    }
  } else {
    unloaded_since_s_ = -1.0;
  }
  return false;
}

}  // namespace zmpctl
