#pragma once
/// @file Fall detection and the run-time faults that stop a run: a measurement that is not
/// finite or a joint faster than fall.max_joint_speed_radps (a simulation blow-up), |φ| beyond
/// fall.max_abs_phi_rad, or no load for longer than fall.max_unloaded_s. What stopped the run
/// is kept as a StopCause (status, the log column of the signal and its value) and formatted
/// only after the loop (stop_message). No allocation, no throw on the per-tick path.
#include <string>

#include "zmpctl/host/run_setup.hpp"
#include "zmpctl/host/scenario.hpp"
#include "zmpctl/sensors.hpp"
#include "zmpctl/state.hpp"
#include "zmpctl/status.hpp"

namespace zmpctl {

struct StopCause {
  Status status = Status::ok;  ///< the run-time fault, ok for none (or a fall)
  bool fell = false;           ///< a fall criterion was met
  int signal = -1;             ///< log column of the signal that failed, -1 none
  double value = 0.0;          ///< its value
  bool any() const noexcept { return status != Status::ok || fell; }
};

class FallDetector {
 public:
  FallDetector(const FallSpec& fall, const LogSchema& schema) noexcept : fall_(fall), schema_(schema) {}

  void reset() noexcept { unloaded_since_s_ = -1.0; }
  /// A measurement that cannot be controlled: a non-finite angle, rate or cell force
  /// (Status::not_finite) or a joint rate beyond the limit (Status::runaway). The last
  /// failing signal is kept in @p cause. Returns true if one was found.
  bool check_measurement(const SensorFrame& frame, StopCause& cause) const noexcept;
  /// After the tick's control: |φ| beyond the limit, or unloaded for too long (then
  /// @p cause.fell). Returns true on a fall.
  bool check_fall(const State& state, StopCause& cause) noexcept;

 private:
  FallSpec fall_;
  LogSchema schema_;
  double unloaded_since_s_ = -1.0;
};

}  // namespace zmpctl
