#pragma once
/// @file StateEstimator: SensorFrame → State (CoP by eq. (14)/(18), sway angle φ by
/// eq. (25), filtered velocities, contact/support flags, total vertical force).
///
/// Lifecycle: configure (throws ConfigError) → reset (at the first frame) →
/// update per tick. The public methods are not virtual: they check the stage, the model's
/// size against the fixed capacities and the control period once, then call the protected
/// do_* an estimator implements.
#include "zmpctl/sensors.hpp"
#include "zmpctl/setup.hpp"
#include "zmpctl/state.hpp"
#include "zmpctl/status.hpp"

namespace zmpctl {

class StateEstimator {
 public:
  virtual ~StateEstimator() = default;
  StateEstimator(const StateEstimator&) = delete;
  StateEstimator& operator=(const StateEstimator&) = delete;

  /// Check the control period and that the model fits kMaxJoints / kMaxLinks / kMaxCells /
  /// kMaxFeet, keep a copy of the setup, then resolve names and check parameters
  /// (do_configure). Throws ConfigError.
  void configure(const SetupContext& ctx) {
    stage_ = Stage::created;
    setup_.bind(ctx, name_);
    check_capacity();
    do_configure();
    stage_ = Stage::configured;
  }
  /// Initialise filters from the first frame. Ignored before configure().
  void reset(const SensorFrame& frame) noexcept {
    if (stage_ == Stage::created) return;
    do_reset(frame);
    stage_ = Stage::started;
  }
  /// One tick (resets from @p frame first if reset() was not called). Must not allocate or
  /// throw. Status::not_configured before configure().
  Status update(const SensorFrame& frame, State& out) noexcept {
    if (stage_ == Stage::created) return Status::not_configured;
    if (stage_ == Stage::configured) reset(frame);
    return do_update(frame, out);
  }
  Stage stage() const noexcept { return stage_; }

 protected:
  /// @p name: the plugin name, for messages (static storage).
  explicit StateEstimator(const char* name) noexcept : name_(name) {}

  const PluginSetup& setup() const noexcept { return setup_; }
  const RobotModel& model() const noexcept { return setup_.model(); }
  double dt_s() const noexcept { return setup_.control_period_s(); }

  /// May assume setup() is bound, the model fits the capacities and dt_s() > 0.
  virtual void do_configure() = 0;
  /// May assume do_configure succeeded.
  virtual void do_reset(const SensorFrame& frame) noexcept = 0;
  /// May assume do_reset ran.
  virtual Status do_update(const SensorFrame& frame, State& out) noexcept = 0;

 private:
  void check_capacity() const;

  const char* name_;
  PluginSetup setup_;
  Stage stage_ = Stage::created;
};

}  // namespace zmpctl
