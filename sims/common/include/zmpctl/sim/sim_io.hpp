#pragma once
// The per-tick conversion every simulated backend makes from the engine to the framework
// (docs/model.md §2.2 sign conventions): the engine's hinge readings and cell forces → a
// SensorFrame in paper angles θ. Engine-specific is only how a hinge angle and rate are read.
// (The other way, τ → u = angle_sign·τ, is Joint::hinge_torque in each do_apply_torques; the
// base Backend has replaced non-finite torques by then.) It neither allocates nor throws.
#include <array>
#include <cmath>
#include <cstdint>

#include "zmpctl/model.hpp"
#include "zmpctl/sensors.hpp"
#include "zmpctl/status.hpp"
#include "zmpctl/types/limits.hpp"

namespace zmpctl {

/// Fill @p frame (time, sequence, θ, θ', cells, simulated flag) from hinge readings
/// @p angle(j), @p rate(j) in engine coordinates and the cell forces. Returns ok, or
/// not_finite for the first non-finite reading, or engine_error if a reader threw.
template <class AngleFn, class RateFn>
Status fill_sim_frame(const RobotModel& model, double t_s, std::uint64_t sequence, AngleFn angle, RateFn rate,
                      const std::array<double, kMaxCells>& cell_force_n, SensorFrame& frame) noexcept {
  Status s = Status::ok;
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
