#pragma once
/// @file Interpolator: a reference signal of time (ramp, minimum jerk, raised cosine, hold),
/// started from the state at phase entry so that references adapt to the terrain.
///
/// Lifecycle: configure (throws) → start(t0, y0) at phase entry → sample per
/// tick. The public methods are not virtual: they check the stage and the control period,
/// then call the protected do_* an interpolator implements.
#include <cmath>

#include "zmpctl/reference.hpp"
#include "zmpctl/setup.hpp"

namespace zmpctl {

class Interpolator {
 public:
  virtual ~Interpolator() = default;
  Interpolator(const Interpolator&) = delete;
  Interpolator& operator=(const Interpolator&) = delete;

  /// Check the control period, keep a copy of the setup, then check parameters against the
  /// model/environment (do_configure). Throws ConfigError.
  void configure(const SetupContext& ctx) {
    stage_ = Stage::created;
    setup_.bind(ctx, name_);
    do_configure();
    stage_ = Stage::configured;
  }
  /// Anchor the profile: at @p t0_s the reference equals @p y0 (the state at phase entry).
  /// Ignored before configure().
  void start(double t0_s, double y0) noexcept {
    if (stage_ == Stage::created) return;
    do_start(t0_s, y0);
    stage_ = Stage::started;
  }
  /// Reference value and rate at @p t_s (t_s ≥ t0). Must not allocate or throw. NaN before
  /// start().
  RefSample sample(double t_s) const noexcept {
    if (stage_ != Stage::started) return {NAN, NAN};
    return do_sample(t_s);
  }
  /// True once the profile has reached its final segment's end (a guard may use it); false
  /// before start().
  bool finished(double t_s) const noexcept { return stage_ == Stage::started && do_finished(t_s); }
  Stage stage() const noexcept { return stage_; }

 protected:
  /// @p name: the plugin name, for messages (static storage).
  explicit Interpolator(const char* name) noexcept : name_(name) {}

  const PluginSetup& setup() const noexcept { return setup_; }

  /// May assume setup() is bound and its control period > 0. Default: nothing to check.
  virtual void do_configure() {}
  /// May assume do_configure succeeded.
  virtual void do_start(double t0_s, double y0) noexcept = 0;
  /// May assume do_start ran.
  virtual RefSample do_sample(double t_s) const noexcept = 0;
  virtual bool do_finished(double t_s) const noexcept = 0;

 private:
  const char* name_;
  PluginSetup setup_;
  Stage stage_ = Stage::created;
};

}  // namespace zmpctl
