#pragma once
/// @file PhaseMachine: the generic controller. A phase binds laws to joints and
/// interpolated references to laws, lists its exit guards (CoP beyond a threshold,
/// touchdown, elapsed time, combinations) and which feet are welded while it runs.
/// References start from the state at phase entry, so they adapt to the terrain.
///
/// Lifecycle: build (creates and configures every plugin; throws ConfigError listing all
/// issues) → start(state) → step(state, ...) per tick (no allocation, no throw).
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "zmpctl/command.hpp"
#include "zmpctl/interpolator.hpp"
#include "zmpctl/law.hpp"
#include "zmpctl/host/plugin_loader.hpp"
#include "zmpctl/host/scenario.hpp"
#include "zmpctl/host/signal.hpp"

namespace zmpctl {

/// One entry of the phase history (preallocated; the runner reports it in summary.json).
struct PhaseEntry {
  double t_s = 0.0;
  std::uint32_t phase = 0;
};

class PhaseMachine {
 public:
  /// Sentinel phase index for "end".
  static constexpr std::uint32_t kEnd = 0xffffffffu;
  static constexpr std::size_t kMaxHistory = 4096;

  PhaseMachine(const Scenario& scenario, const PluginRegistry& registry, const SetupContext& ctx);
  ~PhaseMachine();
  PhaseMachine(const PhaseMachine&) = delete;
  PhaseMachine& operator=(const PhaseMachine&) = delete;

  /// Enter the initial phase.
  void start(const State& state) noexcept;
  /// Evaluate exits (the first true guard wins), then run the current phase's laws.
  /// @p previous: the torques applied last tick (for bumpless entry). No allocation.
  Status step(const State& state, const JointTorques& previous, JointTorques& out, ContactRequest& contacts) noexcept;

  bool ended() const noexcept { return current_ == kEnd; }
  std::uint32_t current() const noexcept { return current_; }
  const std::string& phase_name(std::uint32_t index) const;
  const std::vector<std::string>& phase_names() const noexcept { return names_; }
  std::size_t history_size() const noexcept { return history_size_; }
  const PhaseEntry& history(std::size_t i) const noexcept { return history_[i]; }
  /// Entries dropped because the history was full (reported, not silently lost).
  std::uint64_t history_dropped() const noexcept { return history_dropped_; }
  double phase_start_s() const noexcept { return entered_s_; }
  /// Steps completed: exits taken on a guard that tests a touchdown.
  std::uint64_t steps() const noexcept { return steps_; }
  /// Times @p phase was entered since start() (counted even when the history is full).
  std::uint64_t entries(std::uint32_t phase) const noexcept;
  /// The reference value of the first reference channel of the current phase named
  /// @p channel (e.g. "cop" for cop_ref in the log); NaN if the phase has none.
  double reference(std::uint32_t channel_id) const noexcept;
  /// Channel id for reference(): resolved once at set-up.
  std::uint32_t channel_id(const std::string& channel) const;

 private:
  struct Impl;
  void enter(std::uint32_t phase, const State& state, const JointTorques& previous) noexcept;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> names_;
  std::uint32_t current_ = kEnd;
  std::uint32_t initial_ = 0;
  double entered_s_ = 0.0;
  std::array<PhaseEntry, kMaxHistory> history_{};
  std::size_t history_size_ = 0;
  std::uint64_t history_dropped_ = 0;
  std::uint64_t steps_ = 0;
};

}  // namespace zmpctl
