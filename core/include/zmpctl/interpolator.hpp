#pragma once
/// @file Interpolator: a reference signal of time (ramp, minimum jerk, raised cosine, hold),
/// started from the state at phase entry so that references adapt to the terrain.
///
/// Lifecycle: configure (throws) → start(t0, y0) at phase entry → sample per tick.
#include "zmpctl/reference.hpp"
#include "zmpctl/setup.hpp"

namespace zmpctl {

class Interpolator {
 public:
  virtual ~Interpolator() = default;
  /// Check parameters against the model/environment. May throw ConfigError.
  virtual void configure(const SetupContext& ctx) = 0;
  /// Anchor the profile: at @p t0_s the reference equals @p y0 (the state at phase entry).
  virtual void start(double t0_s, double y0) noexcept = 0;
  /// Reference value and rate at @p t_s (t_s ≥ t0). Must not allocate or throw.
  virtual RefSample sample(double t_s) const noexcept = 0;
  /// True once the profile has reached its final segment's end (a guard may use it).
  virtual bool finished(double t_s) const noexcept = 0;
};

}  // namespace zmpctl
