#pragma once
// The two per-tick conversions every simulated backend makes between the engine and the
// framework (docs/model.md §2.2 sign conventions): a command → engine hinge torques, and the engine's
// hinge readings and cell forces → a SensorFrame in paper angles θ. Engine-specific is only how
// a hinge angle and rate are read. Neither allocates nor throws.
#include <array>
#include <cmath>
#include <cstdint>

#include "zmpctl/command.hpp"
#include "zmpctl/model.hpp"
#include "zmpctl/sensors.hpp"
#include "zmpctl/status.hpp"
#include "zmpctl/types/limits.hpp"

namespace zmpctl {

/// Engine hinge torques u = angle_sign·τ for @p command (zero unless in torque mode). A non-finite
/// torque is replaced by 0 and reported as not_finite: never let a NaN into the engine state.
inline Status hinge_torques_from(const RobotModel& model, const ActuatorCommand& command,
                                 std::array<double, kMaxJoints>& hinge_torque_nm) noexcept {
  Status s = Status::ok;
  const bool torque_mode = command.mode == ActuatorMode::torque;
  for (std::size_t j = 0; j < model.joints().size(); ++j) {
    double tau = torque_mode ? command.tau_nm[j] : 0.0;
    if (!std::isfinite(tau)) {
      s = Status::not_finite;
      tau = 0.0;
    }
    hinge_torque_nm[j] = model.joints()[j].hinge_torque(tau);
  }
  return s;
}

/// Fill @p frame (time, sequence, θ, θ', cells, simulated flag) from hinge readings
/// @p angle(j), @p rate(j) in engine coordinates and the cell forces. Returns @p status, or
/// not_finite for the first non-finite reading, or engine_error if a reader threw.
template <class AngleFn, class RateFn>
Status fill_sim_frame(const RobotModel& model, Status status, double t_s, std::uint64_t sequence, AngleFn angle,
                      RateFn rate, const std::array<double, kMaxCells>& cell_force_n, SensorFrame& frame) noexcept {
  Status s = status;
  frame.t_s = t_s;
  frame.sequence = sequence;
  frame.theta_rad.fill(0.0);
  frame.theta_dot_radps.fill(0.0);
  frame.cell_force_n.fill(0.0);
  try {
    const auto& joints = model.joints();
    for (std::size_t j = 0; j < joints.size(); ++j) {
      frame.theta_rad[j] = joints[j].theta_from_q(angle(j));
      frame.theta_dot_radps[j] = joints[j].angle_sign * rate(j);
      if (s == Status::ok && !(std::isfinite(frame.theta_rad[j]) && std::isfinite(frame.theta_dot_radps[j])))
        s = Status::not_finite;
    }
  } catch (...) {
    s = Status::engine_error;
  }
  for (std::size_t c = 0; c < model.load_cells().size(); ++c) {
    frame.cell_force_n[c] = cell_force_n[c];
    if (s == Status::ok && !std::isfinite(cell_force_n[c])) s = Status::not_finite;
  }
  frame.status = kSensorSimulated;
  return s;
}

}  // namespace zmpctl
