#pragma once
/// @file ActuatorChain: the signal processing of each joint's drive as built (model.hpp, struct
/// Actuator, items 1–5), run by the host once per physics step between the controller's commanded
/// joint torque and the torque the engine applies to the joint. Engines realise the mechanics
/// (items 6–7) themselves. A joint without an actuator block passes its torque through untouched,
/// so a robot without any is bit-identical to an ideal torque source. docs/model.md §6.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "zmpctl/model.hpp"
#include "zmpctl/types/limits.hpp"

namespace zmpctl {

class ActuatorChain {
 public:
  ActuatorChain() = default;
  /// The chain of @p model's joints at the engine's step @p physics_step_s. Throws ConfigError
  /// naming the model's file and <prefix>/joints/<i>/actuator/<key> (RobotModel::source_file,
  /// actuator_pointer) if a delay_s is not a whole number of physics steps, or dac_bits is set
  /// without a finite peak_torque_nm (no D/A range).
  ActuatorChain(const RobotModel& model, double physics_step_s);
  /// The same from the per-joint drives directly (@p has_actuator[j] false: an ideal source);
  /// the two spans have one entry per joint (at most kMaxJoints); errors name @p robot_file and
  /// @p pointer_prefix + /joints/<i>/actuator/<key>.
  ActuatorChain(std::span<const Actuator> actuators, std::span<const bool> has_actuator, double physics_step_s,
                const std::string& robot_file = "<robot>", const std::string& pointer_prefix = "");

  /// Whether any joint has an actuator (otherwise step() is a copy and need not be called).
  bool active() const noexcept { return active_; }
  /// A new run: empty delay lines (zero torque before the first command), lags and I²t cold.
  void reset() noexcept;
  /// One physics step: @p tau_cmd_nm, the commanded joint torques held since the last write;
  /// @p rate_radps, the joints' rates now (θ', for the speed–torque line) → @p tau_out_nm, the
  /// torque each drive delivers to its joint during this step. No allocation, no throw.
  void step(const std::array<double, kMaxJoints>& tau_cmd_nm, const std::array<double, kMaxJoints>& rate_radps,
            std::array<double, kMaxJoints>& tau_out_nm) noexcept;

  /// The torque joint @p j received in the last step (= tau_out_nm[j]), for logging.
  double delivered_nm(std::size_t j) const noexcept { return j < kMaxJoints ? delivered_[j] : 0.0; }
  /// The I²t state x of joint @p j (N²m²; the continuous limit holds while x ≥ continuous²).
  double thermal_state_nm2(std::size_t j) const noexcept { return j < kMaxJoints ? thermal_[j] : 0.0; }
  /// The transport delay of joint @p j in physics steps.
  std::uint64_t delay_steps(std::size_t j) const noexcept { return j < kMaxJoints ? delay_steps_[j] : 0; }
  /// The D/A quantum of joint @p j (2·peak/2^bits), 0 when exact.
  double dac_quantum_nm(std::size_t j) const noexcept { return j < kMaxJoints ? dac_quantum_[j] : 0.0; }

 private:
  void build(std::span<const Actuator> actuators, std::span<const bool> has_actuator, double physics_step_s,
             const std::string& robot_file, const std::string& pointer_prefix);

  bool active_ = false;
  std::array<bool, kMaxJoints> has_{};
  std::array<Actuator, kMaxJoints> act_{};
  // Per-joint constants derived once from the step (no exp() in step()).
  std::array<double, kMaxJoints> dac_quantum_{};    // 0: exact
  std::array<double, kMaxJoints> lag_alpha_{};      // 1 − e^{−h/lag_s}, 1 without lag
  std::array<double, kMaxJoints> thermal_alpha_{};  // 1 − e^{−h/T}
  std::array<double, kMaxJoints> continuous_sq_{};  // continuous_torque²
  std::array<std::uint64_t, kMaxJoints> delay_steps_{};
  // State.
  std::vector<std::array<double, kMaxJoints>> line_;  // delay ring: max delay + 1 slots, sized once
  std::uint64_t steps_ = 0;
  std::array<double, kMaxJoints> lag_{};
  std::array<double, kMaxJoints> thermal_{};
  std::array<double, kMaxJoints> delivered_{};
};

}  // namespace zmpctl
