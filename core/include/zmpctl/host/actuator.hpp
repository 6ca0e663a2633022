#pragma once
/// @file ActuatorOutput: the last stage before the backend — torque limits, rate limits,
/// safe mode (zero torque or damping). Enforced on every command whatever the law asks.
#include <array>

#include "zmpctl/command.hpp"
#include "zmpctl/model.hpp"
#include "zmpctl/state.hpp"
#include "zmpctl/status.hpp"

namespace zmpctl {

enum class SafeMode { zero_torque, damping };

struct ActuatorLimits {
  std::array<double, kMaxJoints> torque_limit_nm{};  ///< |τ| ≤ limit (from model, may be lowered)
  std::array<double, kMaxJoints> rate_limit_nmps{};  ///< |dτ/dt| ≤ limit (inf = none)
  SafeMode safe_mode = SafeMode::damping;
  double safe_damping_nms = 0.5;  ///< τ = −d·θ' in safe mode with damping
};

class ActuatorOutput {
 public:
  ActuatorOutput() = default;
  ActuatorOutput(const RobotModel& model, const ActuatorLimits& limits, double period_s);

  /// Clamp @p in to the limits and fill @p out. Returns limit_clamped if anything was
  /// clamped (informational), not_finite if a torque was NaN (that joint gets 0).
  Status apply(double t_s, const JointTorques& in, ActuatorCommand& out) noexcept;
  /// Safe command (zero torque or damping), used on faults and at shutdown.
  void safe(double t_s, const State& state, ActuatorCommand& out) noexcept;
  void reset() noexcept { last_ = {}; }
  /// The safe mode's damping gain: safe_damping_nms with damping, 0 with zero_torque.
  double safe_damping() const noexcept {
    return limits_.safe_mode == SafeMode::damping ? limits_.safe_damping_nms : 0.0;
  }

 private:
  std::size_t n_ = 0;
  ActuatorLimits limits_{};
  double period_s_ = 1e-3;
  std::array<double, kMaxJoints> last_{};
};

}  // namespace zmpctl
