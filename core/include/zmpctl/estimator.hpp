#pragma once
/// @file StateEstimator: SensorFrame → State (CoP by eq. (14)/(18), sway angle φ by
/// eq. (25), filtered velocities, contact/support flags, total vertical force).
///
/// Lifecycle: configure (throws ConfigError) → reset (at the first frame) → update per tick.
#include "zmpctl/sensors.hpp"
#include "zmpctl/setup.hpp"
#include "zmpctl/state.hpp"
#include "zmpctl/status.hpp"

namespace zmpctl {

class StateEstimator {
 public:
  virtual ~StateEstimator() = default;
  /// Resolve names against the model, check parameters. May throw ConfigError.
  virtual void configure(const SetupContext& ctx) = 0;
  /// Initialise filters from the first frame.
  virtual void reset(const SensorFrame& frame) noexcept = 0;
  /// One tick. Must not allocate or throw.
  virtual Status update(const SensorFrame& frame, State& out) noexcept = 0;
};

}  // namespace zmpctl
