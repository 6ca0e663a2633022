#pragma once
/// @file JointTorques (what laws produce) and ActuatorCommand (what reaches a backend).
/// Torques are the generalised torques τ_i conjugate to the paper angles θ_i (docs/model.md §2.2).
#include <array>
#include <cstdint>

#include "zmpctl/types/limits.hpp"

namespace zmpctl {

struct JointTorques {
  std::array<double, kMaxJoints> tau_nm{};
  std::array<bool, kMaxJoints> driven{};  ///< true where some law wrote this tick
};

enum class ActuatorMode : std::uint8_t {
  disabled,  ///< no torque
  torque,    ///< apply tau_nm
  safe       ///< the safe behaviour (zero torque or damping), set by ActuatorOutput
};

struct ActuatorCommand {
  double t_s = 0.0;
  ActuatorMode mode = ActuatorMode::disabled;
  std::array<double, kMaxJoints> tau_nm{};
  /// The safe behaviour's damping gain d (N·m·s/rad; 0 = zero torque, actuator.safe_mode),
  /// in every command: a backend that must fall back to its safe mode by itself (the robot's
  /// watchdog, a fault bit) applies τ = −d·θ' with the gain of the last command it was given.
  double safe_damping_nms = 0.0;
};

/// Weld requests from a phase to a backend: which feet are fixed to the ground this tick
/// (only meaningful in ContactMode::welded; a backend ignores it otherwise).
struct ContactRequest {
  std::array<bool, kMaxFeet> weld{};
};

}  // namespace zmpctl
