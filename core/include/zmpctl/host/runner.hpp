#pragma once
/// @file Runner: owns time. Builds a run from a Scenario (backend, estimator, phase
/// machine, actuator output — every plugin through the loader), then runs the lockstep
/// loop of DESIGN.md: read → estimate → phases/laws → actuator limits → write → advance,
/// recording every tick. Writes log.csv, summary.json and config.resolved.json.
#include <atomic>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "zmpctl/host/actuator.hpp"
#include "zmpctl/backend.hpp"
#include "zmpctl/estimator.hpp"
#include "zmpctl/host/loop_stats.hpp"
#include "zmpctl/host/phase_machine.hpp"
#include "zmpctl/host/plugin_loader.hpp"
#include "zmpctl/host/realtime_clock.hpp"
#include "zmpctl/host/recorder.hpp"
#include "zmpctl/host/scenario.hpp"

namespace zmpctl {

/// Exit codes of the command line (DESIGN.md): 0 ran to the end, 1 fell or a run-time
/// fault stopped it, 2 bad input.
enum ExitCode : int { kExitOk = 0, kExitFell = 1, kExitBadInput = 2 };

struct RunResult {
  int exit_code = kExitOk;
  bool fell = false;
  std::string message;  ///< why the run stopped early ("" if it ran to the end)
  double t_end_s = 0.0;
  std::uint64_t ticks = 0;
  int steps_completed = 0;
  double wall_time_s = 0.0;
};

/// The model as the backend built it (total mass, CoM, links, contact points), as written
/// to summary.json's backend.model; `compare` checks that every backend built the same one.
nlohmann::json backend_model_json(const BackendInfo& info);

class Runner {
 public:
  /// Build everything; throws ConfigError (all issues) or PluginError.
  Runner(const Scenario& scenario, const PluginRegistry& registry);
  ~Runner();

  /// Run to the end (or fall/fault/stop request); writes the outputs into @p out_dir
  /// (created). The resolved config is written before the first tick.
  RunResult run(const std::filesystem::path& out_dir);

  /// For tests and benchmarks: start, then tick one control period at a time.
  void start();
  /// One control tick including the physics sub-steps. Returns false when the run is over.
  bool tick() noexcept;
  const State& state() const noexcept { return state_; }
  const ActuatorCommand& command() const noexcept { return command_; }
  const Recorder& recorder() const noexcept { return *recorder_; }
  const PhaseMachine& phases() const noexcept { return *phases_; }
  const LoopStats& loop_stats() const noexcept { return loop_; }
  /// True when the loop sleeps to absolute deadlines on the steady clock (realtime backends).
  bool paced() const noexcept { return paced_; }
  Backend& backend() noexcept { return *backend_; }
  const BackendInfo& backend_info() const noexcept { return info_; }
  const RunResult& result() const noexcept { return result_; }
  nlohmann::json summary() const;

  /// Set by SIGINT/SIGTERM handlers: the loop stops after the current tick.
  static std::atomic<bool>& stop_flag() noexcept;

 private:
  void finish(int code, bool fell, std::string message);
  void record() noexcept;

  const Scenario& scenario_;
  SetupContext ctx_;
  PluginPtr<Backend> backend_;
  PluginPtr<StateEstimator> estimator_;
  std::unique_ptr<PhaseMachine> phases_;
  ActuatorOutput actuator_;
  std::unique_ptr<Recorder> recorder_;
  BackendInfo info_;
  std::vector<PluginInfo> plugins_used_;

  InitialState initial_{};
  std::size_t substeps_ = 1;
  double physics_dt_ = 0.0;
  std::uint64_t max_ticks_ = 0;
  std::uint64_t tick_ = 0;
  SensorFrame frame_{};
  State state_{};
  JointTorques torques_{}, previous_{};
  ActuatorCommand command_{};
  ContactRequest contacts_{};
  FaultCounter faults_;
  double unloaded_since_s_ = -1.0;
  std::uint32_t cop_ref_channel_ = 0;
  bool over_ = false;
  RunResult result_;
  // Where a run-time fault was seen (formatted only after the loop stops).
  Status stop_status_ = Status::ok;
  int stop_signal_ = -1;  // index of the signal that failed (column of the log), -1 none
  double stop_value_ = 0.0;

  // Loop timing (DESIGN.md: real-time backends run on a steady clock with absolute deadlines).
  void end_tick_timing(std::int64_t written_ns) noexcept;
  LoopStats loop_;
  std::unique_ptr<Recorder> loop_log_;  // loop.csv: per logged tick timing
  bool paced_ = false;
  RealtimeSetup realtime_{};
  std::int64_t period_ns_ = 0;
  std::int64_t wake_ns_ = 0;       // this tick's wake-up (paced) or start (not paced)
  std::int64_t prev_wake_ns_ = 0;
  std::int64_t deadline_ns_ = 0;   // the next absolute deadline (paced)
};

}  // namespace zmpctl
