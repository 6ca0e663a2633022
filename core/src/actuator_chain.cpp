#include "zmpctl/host/actuator_chain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "zmpctl/error.hpp"

namespace zmpctl {

namespace {
std::string number_text(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}
}  // namespace

ActuatorChain::ActuatorChain(const RobotModel& model, double physics_step_s) {
  const auto& joints = model.joints();
  const std::size_t n = std::min(joints.size(), kMaxJoints);
  std::array<Actuator, kMaxJoints> acts{};
  std::array<bool, kMaxJoints> has{};
  for (std::size_t j = 0; j < n; ++j) {
    acts[j] = joints[j].actuator;
    has[j] = joints[j].has_actuator;
  }
  build(std::span<const Actuator>(acts.data(), n), std::span<const bool>(has.data(), n), physics_step_s,
        model.source_file(), model.pointer_prefix());
}

ActuatorChain::ActuatorChain(std::span<const Actuator> actuators, std::span<const bool> has_actuator,
                             double physics_step_s, const std::string& robot_file, const std::string& pointer_prefix) {
  build(actuators, has_actuator, physics_step_s, robot_file, pointer_prefix);
}

void ActuatorChain::build(std::span<const Actuator> actuators, std::span<const bool> has_actuator,
                          double physics_step_s, const std::string& robot_file, const std::string& pointer_prefix) {
  const double h = physics_step_s;
  IssueList issues;
  if (!(h > 0.0) || !std::isfinite(h))
    issues.add({robot_file, "", "the physics step must be a positive number of seconds", "> 0", number_text(h), ""});
  const std::size_t n = std::min({actuators.size(), has_actuator.size(), kMaxJoints});
  std::uint64_t max_delay = 0;
  for (std::size_t j = 0; j < n && issues.empty(); ++j) {
    has_[j] = has_actuator[j];
    if (!has_[j]) continue;
    active_ = true;
    const Actuator& a = actuators[j];
    act_[j] = a;
    const std::string at = pointer_prefix + "/joints/" + std::to_string(j) + "/actuator/";
    // Item 2: the delay line holds whole physics steps; a delay between two steps would need an
    // interpolation the engines cannot apply (the torque is constant over a step).
    const double steps = a.delay_s / h;
    const double whole = std::round(steps);
    if (!(a.delay_s >= 0.0) || !std::isfinite(a.delay_s) || std::abs(steps - whole) > 1e-6) {
      const double below = std::max(0.0, std::floor(steps)) * h, above = std::max(1.0, std::ceil(steps)) * h;
      issues.add({robot_file, at + "delay_s",
                  "the transport delay must be a whole number of physics steps (" + number_text(h) + " s)",
                  "a non-negative multiple of " + number_text(h) + " s", number_text(a.delay_s),
                  "use " + number_text(below) + " or " + number_text(above)});
      continue;
    }
    delay_steps_[j] = static_cast<std::uint64_t>(whole);
    max_delay = std::max(max_delay, delay_steps_[j]);
    // Item 1: the D/A converter spans ±peak in 2^bits levels.
    if (a.dac_bits > 0) {
      if (!std::isfinite(a.peak_torque_nm) || !(a.peak_torque_nm > 0.0) || a.dac_bits > 52) {
        issues.add({robot_file, at + "dac_bits", "the D/A resolution needs a finite range ±peak_torque_nm",
                    "1..52 bits with a finite peak_torque_nm > 0",
                    std::to_string(a.dac_bits) + " bits, peak " + number_text(a.peak_torque_nm) + " N·m",
                    "give peak_torque_nm, or dac_bits 0 for an exact command"});
        continue;
      }
      dac_quantum_[j] = 2.0 * a.peak_torque_nm / std::ldexp(1.0, static_cast<int>(a.dac_bits));
    }
    // Item 3: exact ZOH discretisation of τ' = (u − τ)/lag_s over one step: y += (1 − e^{−h/lag_s})(u − y).
    lag_alpha_[j] = a.lag_s > 0.0 ? -std::expm1(-h / a.lag_s) : 1.0;
    // Item 4: the same exact discretisation for the I²t state x' = (τ² − x)/T.
    thermal_alpha_[j] = a.thermal_time_constant_s > 0.0 ? -std::expm1(-h / a.thermal_time_constant_s) : 1.0;
    continuous_sq_[j] = a.continuous_torque_nm * a.continuous_torque_nm;
  }
  issues.throw_if_any();
  if (active_) line_.assign(static_cast<std::size_t>(max_delay) + 1, std::array<double, kMaxJoints>{});
  reset();
}

void ActuatorChain::reset() noexcept {
  for (auto& slot : line_) slot.fill(0.0);
  steps_ = 0;
  lag_.fill(0.0);
  thermal_.fill(0.0);
  delivered_.fill(0.0);
}

void ActuatorChain::step(const std::array<double, kMaxJoints>& tau_cmd_nm,
                         const std::array<double, kMaxJoints>& rate_radps,
                         std::array<double, kMaxJoints>& tau_out_nm) noexcept {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (!active_ || line_.empty()) {
    tau_out_nm = tau_cmd_nm;
    delivered_ = tau_cmd_nm;
    return;
  }
  const std::size_t slots = line_.size();
  const std::uint64_t k = steps_++;
  auto& in = line_[static_cast<std::size_t>(k % slots)];
  for (std::size_t j = 0; j < kMaxJoints; ++j) {
    if (!has_[j]) {
      tau_out_nm[j] = tau_cmd_nm[j];  // an ideal torque source: the exact value
      delivered_[j] = tau_cmd_nm[j];
      continue;
    }
    // 1. D/A: round to the nearest level; std::round is symmetric (half away from zero), so
    //    −τ gives exactly the negated code of τ.
    const double q = dac_quantum_[j];
    in[j] = q > 0.0 ? q * std::round(tau_cmd_nm[j] / q) : tau_cmd_nm[j];
  }
  for (std::size_t j = 0; j < kMaxJoints; ++j) {
    if (!has_[j]) continue;
    const Actuator& a = act_[j];
    // 2. Transport delay: the D/A output of delay_steps ago (zero before the run's first command).
    const double u = line_[static_cast<std::size_t>((k + slots - delay_steps_[j] % slots) % slots)][j];
    // 3. Current loop: the state at the end of this step is what the drive delivers during it,
    //    so lag_s → 0 tends continuously to "no lag" (y = u, alpha = 1).
    //    Without a lag the input is taken as it is (y + (u − y) need not round to u).
    if (act_[j].lag_s > 0.0) lag_[j] += lag_alpha_[j] * (u - lag_[j]);
    else lag_[j] = u;
    double tau = lag_[j];
    // 4. Limits, the smallest bound wins: peak; continuous while the I²t state is at or above
    //    continuous² (the state at the start of the step: causal); the speed–torque line when
    //    the drive does positive work (τ·ω > 0), zero beyond the no-load speed.
    double bound = a.peak_torque_nm;
    if (thermal_[j] >= continuous_sq_[j]) bound = std::min(bound, a.continuous_torque_nm);
    const double w = rate_radps[j];
    if (std::isfinite(a.no_load_speed_radps) && tau * w > 0.0) {
      const double frac = 1.0 - std::abs(w) / a.no_load_speed_radps;
      bound = std::min(bound, frac > 0.0 ? (std::isfinite(a.peak_torque_nm) ? a.peak_torque_nm * frac : inf) : 0.0);
    }
    tau = std::clamp(tau, -bound, bound);
    // I²t: x' = (τ² − x)/T on the motor's own torque (the current), exact for τ held over the step.
    thermal_[j] += thermal_alpha_[j] * (tau * tau - thermal_[j]);
    // 5. The gear: the joint receives η·τ.
    tau_out_nm[j] = a.efficiency * tau;
    delivered_[j] = tau_out_nm[j];
  }
}

}  // namespace zmpctl
