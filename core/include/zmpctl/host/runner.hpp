#pragma once
/// @file Runner: owns time. Owns its Scenario; builds the run from it (host/run_setup.hpp:
/// plugins, checks, initial posture, log schema) without side effects outside the process,
/// so that `validate` can build a Runner and stop there. run() activates the backend (binds
/// sockets, starts the dry read), then ticks the lockstep loop of docs/architecture.md, each tick in the
/// order it happens:
///   read → estimate → fault / fall checks → phase (exits) → laws → actuator limits →
///   record → stop conditions → write → advance → pace (host/loop_pacer.hpp)
/// (a sensor delay of a ticks + r physics steps, r > 0, reads the backend once more S − r steps
/// into advance: host/sensor_model.hpp).
/// The log's t is 0 at the first tick on every backend; tau.<joint> is what the backend applied
/// (Backend::applied_command); the last tick before any stop is logged whatever run.log_every.
/// and writes log.csv, loop.csv, summary.json (host/run_report.hpp) and config.resolved.json.
#include <atomic>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "zmpctl/host/actuator.hpp"
#include "zmpctl/backend.hpp"
#include "zmpctl/estimator.hpp"
#include "zmpctl/host/fall_detector.hpp"
#include "zmpctl/host/loop_pacer.hpp"
#include "zmpctl/host/run_setup.hpp"
#include "zmpctl/host/loop_stats.hpp"
#include "zmpctl/host/phase_machine.hpp"
#include "zmpctl/host/plugin_loader.hpp"
#include "zmpctl/host/recorder.hpp"
#include "zmpctl/host/scenario.hpp"
#include "zmpctl/host/sensor_model.hpp"
#include "zmpctl/host/success_checks.hpp"

namespace zmpctl {

/// Exit codes of the command line (docs/exit_codes.md): 0 ran to the end (and met its success
/// checks), 1 fell or a run-time fault stopped it, 2 bad input, 4 ran to the end but did not meet
/// its success checks, 130 stopped by SIGINT/SIGTERM (not a fall). 3 (internal error) is the
/// command line's own (core/app/commands.hpp).
enum ExitCode : int { kExitOk = 0, kExitFell = 1, kExitBadInput = 2, kExitUnmet = 4, kExitStopped = 130 };

struct RunResult {
  int exit_code = kExitOk;
  bool fell = false;
  std::string message;  ///< why the run stopped early ("" if it ran to the end)
  double t_end_s = 0.0;
  std::uint64_t ticks = 0;
  int steps_completed = 0;
  double wall_time_s = 0.0;
  /// One per check of the scenario's "success" list, in its order; empty when the scenario has
  /// none or the checks were not evaluated (the run fell, faulted or was stopped).
  std::vector<SuccessOutcome> success;
};

class Runner {
 public:
  /// Build everything (configure only: no socket is bound, no hardware touched); throws
  /// ConfigError (all issues) or PluginError. The runner keeps its own @p scenario.
  Runner(Scenario scenario, const PluginRegistry& registry);
  /// The same, with @p backend (loaded here) instead of the scenario's: `zmpctl replay` plays
  /// recorded frames through the controller this way. Null: the scenario's backend.
  Runner(Scenario scenario, const PluginRegistry& registry, PluginPtr<Backend> backend);
  ~Runner();
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  /// Start, run to the end (or fall/fault/stop request), write the outputs into @p out_dir
  /// (created). The resolved config is written before the first tick.
  RunResult run(const std::filesystem::path& out_dir);

  /// For tests and benchmarks: activate the backend (once) and reset it to the initial
  /// posture, then tick one control period at a time.
  void start();
  /// One control tick including the physics sub-steps. Returns false when the run is over.
  bool tick() noexcept;

  const Scenario& scenario() const noexcept { return scenario_; }
  const State& state() const noexcept { return state_; }
  const ActuatorCommand& command() const noexcept { return command_; }
  const Recorder& recorder() const noexcept { return *recorder_; }
  /// frames.csv's table (LogSchema::frame_names) for a backend without a physics step, else null.
  const Recorder* frames() const noexcept { return frames_.get(); }
  const PhaseMachine& phases() const noexcept { return *phases_; }
  const LoopStats& loop_stats() const noexcept { return pacer_->stats(); }
  const LoopPacer& pacer() const noexcept { return *pacer_; }
  /// True when the loop sleeps to absolute deadlines on the steady clock (realtime backends).
  bool paced() const noexcept { return pacer_->paced(); }
  Backend& backend() noexcept { return *backend_; }
  const Backend& backend() const noexcept { return *backend_; }
  const BackendInfo& backend_info() const noexcept { return info_; }
  const std::vector<PluginInfo>& plugins_used() const noexcept { return plugins_used_; }
  const FaultCounter& faults() const noexcept { return faults_; }
  const StopCause& stop_cause() const noexcept { return cause_; }
  double physics_step_s() const noexcept { return physics_dt_; }
  std::uint64_t ticks() const noexcept { return tick_; }
  /// The backend's clock at the first tick; the log's t (and summary.json's times) = backend time − this.
  double t_offset_s() const noexcept { return t0_s_; }
  /// Physics steps per control tick (1 for a backend without a physics step).
  std::size_t substeps() const noexcept { return substeps_; }
  const RunResult& result() const noexcept { return result_; }
  nlohmann::json summary() const;

  /// Set by SIGINT/SIGTERM handlers: the loop stops after the current tick.
  static std::atomic<bool>& stop_flag() noexcept;

 private:
  // The steps of one tick, in order.
  void read_and_estimate() noexcept;
  void control() noexcept;
  void record() noexcept;
  bool stop_condition() noexcept;
  void write_and_advance() noexcept;
  void record_frame(double* row) noexcept;                     // frames.csv: the frame read, the command
  void log_applied(ActuatorCommand& command) noexcept;         // tau.* of the current row = what the backend applied
  void keep_last_row() noexcept;                               // the last tick is in the log, whatever log_every
  void sample_between_ticks(std::size_t steps_done) noexcept;  // a sensor delay's sub-tick read
  void finish_result();

  Scenario scenario_;
  LogSchema schema_;
  PluginPtr<Backend> backend_;
  PluginPtr<StateEstimator> estimator_;
  std::unique_ptr<PhaseMachine> phases_;
  ActuatorOutput actuator_;
  std::unique_ptr<Recorder> recorder_;
  std::unique_ptr<Recorder> frames_;  // frames.csv, backends without a physics step only
  std::unique_ptr<LoopPacer> pacer_;
  FallDetector falls_;
  SuccessChecks success_;
  BackendInfo info_;
  std::vector<PluginInfo> plugins_used_;

  InitialState initial_{};
  std::size_t substeps_ = 1;
  double physics_dt_ = 0.0;
  std::uint64_t max_ticks_ = 0;
  std::uint64_t tick_ = 0;
  bool activated_ = false;
  bool first_tick_ = true;  // the first tick resets the estimator and enters the initial phase
  SensorFrame frame_{};
  SensorModel sensors_;                    // the simulated backends' sensor model, between read and estimator
  SensorFrame sample_frame_{};             // its reads between ticks (a delay of a ticks + r steps)
  std::size_t sample_encoders_after_ = 0;  // physics steps into a tick of those reads, 0: none
  std::size_t sample_cells_after_ = 0;
  State state_{};
  JointTorques torques_{}, previous_{};
  ActuatorCommand command_{};
  ContactRequest contacts_{};
  FaultCounter faults_;
  std::uint32_t cop_ref_channel_ = 0;
  bool over_ = false;
  double t0_s_ = 0.0;              // backend time of the first tick: the log's t = state t − t0
  std::size_t robot_columns_ = 0;  // first of t_robot, sequence, flags; 0 = not logged
  double* row_ = nullptr;          // the row of the last recorded tick (until the next tick's)
  double* frame_row_ = nullptr;    // ... and its frames.csv row
  bool row_kept_ = false;          // ... committed to the log
  bool row_written_ = false;       // ... its command went to the backend
  RunResult result_;
  StopCause cause_;  // formatted only after the loop stops
};

}  // namespace zmpctl
