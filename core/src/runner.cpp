// The lockstep loop (runner.hpp). Building the run, fall detection, pacing and the report
// live in their own pieces: run_setup.cpp, fall_detector.cpp, loop_pacer.cpp, run_report.cpp.
#include "zmpctl/host/runner.hpp"

#include <chrono>
#include <cmath>
#include <fstream>

#include "zmpctl/host/run_report.hpp"

namespace zmpctl {

namespace {

// Written beside and renamed over: a reader (or a kill) never sees half a file.
void write_json(const std::filesystem::path& path, const nlohmann::json& j) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace

std::atomic<bool>& Runner::stop_flag() noexcept {
  static std::atomic<bool> flag{false};
  return flag;
}

Runner::Runner(Scenario scenario, const PluginRegistry& registry)
    : Runner(std::move(scenario), registry, PluginPtr<Backend>{}) {}

Runner::Runner(Scenario scenario, const PluginRegistry& registry, PluginPtr<Backend> backend)
    : scenario_(std::move(scenario)), schema_(scenario_.robot), falls_(scenario_.fall, schema_) {
  IssueList issues;
  RunPlugins plugins = build_plugins(scenario_, registry, issues, std::move(backend));
  initial_ = initial_posture(scenario_, issues);
  {
    std::vector<std::string> phase_names;  // the phase machine's indices: the scenario's order
    for (const auto& p : scenario_.phases) phase_names.push_back(p.name);
    success_ = SuccessChecks(scenario_, phase_names, issues);
  }
  issues.throw_if_any();

  backend_ = std::move(plugins.backend);
  estimator_ = std::move(plugins.estimator);
  phases_ = std::move(plugins.phases);
  plugins_used_ = std::move(plugins.used);
  substeps_ = plugins.substeps;
  physics_dt_ = plugins.physics_step_s;
  const RunSpec& run = scenario_.run;
  actuator_ = ActuatorOutput(scenario_.robot, scenario_.actuator, run.control_period_s);
  cop_ref_channel_ = phases_->channel_id("cop");
  if (scenario_.sensors.active() && backend_->realtime())
    throw ConfigError(ConfigIssue{scenario_.file, "/sensors", "a real-time backend has real sensors",
                                  "no \"sensors\" block with backend \"" + scenario_.backend_name + "\"",
                                  "a sensor model", "the sensor model is for the simulated backends"});
  // Delays in seconds are resolved on the backend's physics step; the robot's own encoders
  // (actuator.encoder_counts_per_rev) are modelled on a simulator only: a backend without a
  // physics step plays back or measures real, already quantised, angles.
  sensors_ = SensorModel(scenario_.sensors, scenario_.robot, SensorTiming{run.control_period_s, physics_dt_, substeps_},
                         scenario_.file, !backend_->realtime() && physics_dt_ > 0.0);
  sample_encoders_after_ = sensors_.encoder_sample_after();
  sample_cells_after_ = sensors_.cell_sample_after();

  // Log tables, sized for the whole run so that recording never allocates.
  max_ticks_ = static_cast<std::uint64_t>(std::llround(run.duration_s / run.control_period_s));
  const std::size_t rows = max_ticks_ / run.log_every + 2;
  // A backend with a clock of its own (the robot: realtime) also logs that clock, the sensor
  // sequence number and the frame's flags, after the model's columns (LogSchema).
  std::vector<std::string> columns = LogSchema::names(scenario_.robot);
  if (backend_->physics_step_s() == 0.0) {
    robot_columns_ = columns.size();
    for (const char* c : LogSchema::robot_columns()) columns.emplace_back(c);
  }
  recorder_ = std::make_unique<Recorder>(std::move(columns), rows);
  auto phase_labels = phases_->phase_names();
  phase_labels.push_back("end");
  recorder_->set_labels(LogSchema::kPhase, std::move(phase_labels));
  recorder_->set_labels(LogSchema::kSupport, LogSchema::support_labels());
  if (robot_columns_ != 0) {
    frames_ = std::make_unique<Recorder>(LogSchema::frame_names(scenario_.robot), rows);
    frames_->set_digits(17);
  }
  pacer_ = std::make_unique<LoopPacer>(run.control_period_s, backend_->realtime(), run.log_every, rows);
}

Runner::~Runner() = default;

void Runner::start() {
  if (!activated_) {
    backend_->activate();  // sockets, hardware: never in `validate`
    activated_ = true;
  }
  recorder_->allocate();
  if (frames_) frames_->allocate();
  pacer_->allocate();
  backend_->reset(initial_);
  info_ = backend_->describe();
  tick_ = 0;
  over_ = false;
  first_tick_ = true;
  t0_s_ = 0.0;
  row_ = nullptr;
  frame_row_ = nullptr;
  row_kept_ = false;
  row_written_ = false;
  result_ = RunResult{};
  cause_ = StopCause{};
  falls_.reset();
  sensors_.reset();
  pacer_->start();
}

bool Runner::tick() noexcept {
  if (over_) return false;
  read_and_estimate();
  // A backend fault (advance or read) ends the run before any control.
  if (cause_.status != Status::ok && cause_.signal < 0) {
    over_ = true;
    result_.exit_code = kExitFell;
    return false;
  }
  (void)falls_.check_measurement(frame_, cause_);
  control();
  record();
  ++tick_;
  result_.steps_completed = static_cast<int>(phases_->steps());
  if (stop_condition()) return false;
  write_and_advance();
  return true;
}

void Runner::read_and_estimate() noexcept {
  const Status read = backend_->read(frame_);
  if (read != Status::ok) faults_.count(read);
  sensors_.apply(frame_);  // noise, quantisation, delay (off by default: the frame as read)
  if (first_tick_) {
    // The first frame initialises the estimator's filters and the phase machine.
    first_tick_ = false;
    estimator_->reset(frame_);
    (void)estimator_->update(frame_, state_);
    t0_s_ = state_.t_s;  // the log's t is 0 here, whatever the backend's clock reads
    phases_->start(state_);
    return;
  }
  if (read == Status::not_finite || read == Status::engine_error) cause_.status = read;
  const Status s = estimator_->update(frame_, state_);
  if (s != Status::ok) faults_.count(s);
}

void Runner::control() noexcept {
  if (cause_.status != Status::ok) {
    actuator_.safe(state_.t_s, state_, command_);
    return;
  }
  Status s = phases_->step(state_, previous_, torques_, contacts_);  // exits, then the phase's laws
  if (s != Status::ok) faults_.count(s);
  s = actuator_.apply(state_.t_s, torques_, command_);
  if (s != Status::ok) faults_.count(s);
}

// Every tick fills the pending row; every log_every-th keeps it. The last filled row is kept
// when the run stops (keep_last_row), so a decimated log still ends at the stop.
void Runner::record() noexcept {
  const bool keep = tick_ % scenario_.run.log_every == 0;
  double* row = recorder_->pending_row();
  row_ = row;
  row_kept_ = false;
  row_written_ = false;
  frame_row_ = frames_ ? frames_->pending_row() : nullptr;
  if (frame_row_) record_frame(frame_row_);
  if (!row) {
    if (keep) {
      recorder_->commit_row();  // full: counted as dropped
      if (frames_) frames_->commit_row();
    }
    return;
  }
  row[LogSchema::kT] = state_.t_s - t0_s_;
  row[LogSchema::kPhase] =
      phases_->ended() ? static_cast<double>(phases_->phase_names().size()) : static_cast<double>(phases_->current());
  row[LogSchema::kSupport] = static_cast<double>(static_cast<int>(state_.support));
  row[LogSchema::kCop] = state_.cop_valid ? state_.cop_m : NAN;
  row[LogSchema::kCopRef] = phases_->reference(cop_ref_channel_);
  row[LogSchema::kPhi] = state_.phi_rad;
  row[LogSchema::kComX] = state_.com_x_m;
  row[LogSchema::kForce] = state_.force_total_n;
  for (std::size_t j = 0; j < schema_.joints; ++j) {
    row[schema_.q(j)] = state_.theta_rad[j];
    row[schema_.qd(j)] = state_.theta_dot_radps[j];
    row[schema_.tau(j)] = command_.tau_nm[j];
  }
  for (std::size_t k = 0; k < schema_.cells; ++k) row[schema_.force(k)] = state_.cell_force_n[k];
  if (robot_columns_ != 0) {
    row[robot_columns_ + LogSchema::kTRobot] = frame_.t_s;
    row[robot_columns_ + LogSchema::kSequence] = static_cast<double>(frame_.sequence);
    row[robot_columns_ + LogSchema::kFlags] = static_cast<double>(frame_.status);
  }
  if (keep) {
    recorder_->commit_row();
    if (frames_) frames_->commit_row();
    row_kept_ = true;
  }
}

void Runner::record_frame(double* f) noexcept {
  const LogSchema::FrameColumns c = schema_.frame_columns();
  f[c.kTick] = static_cast<double>(tick_);
  f[c.kT] = frame_.t_s;
  f[c.kSequence] = static_cast<double>(frame_.sequence);
  f[c.kFlags] = static_cast<double>(frame_.status);
  for (std::size_t j = 0; j < schema_.joints; ++j) {
    f[c.theta(j)] = frame_.theta_rad[j];
    f[c.theta_dot(j)] = frame_.theta_dot_radps[j];
    f[c.tau_cmd(j)] = command_.tau_nm[j];
    f[c.tau(j)] = command_.tau_nm[j];
  }
  for (std::size_t k = 0; k < schema_.cells; ++k) f[c.force(k)] = frame_.cell_force_n[k];
  f[c.mode_cmd()] = f[c.mode()] = static_cast<double>(static_cast<int>(command_.mode));
}

void Runner::log_applied(ActuatorCommand& command) noexcept {
  // The backend may have sent something else than it was given (the robot's safe command on a
  // fault bit or the watchdog): the log shows what was applied.
  row_written_ = true;
  if (!backend_->applied_command(command)) return;
  if (row_)
    for (std::size_t j = 0; j < schema_.joints; ++j) row_[schema_.tau(j)] = command.tau_nm[j];
  if (frame_row_) {
    const LogSchema::FrameColumns c = schema_.frame_columns();
    for (std::size_t j = 0; j < schema_.joints; ++j) frame_row_[c.tau(j)] = command.tau_nm[j];
    frame_row_[c.mode()] = static_cast<double>(static_cast<int>(command.mode));
  }
}

void Runner::keep_last_row() noexcept {
  if (row_ && !row_kept_) {
    recorder_->commit_row();
    if (frames_) frames_->commit_row();
    row_kept_ = true;
  }
}

/// In order: a fault, a fall, the end of the phase graph, the duration, a stop request.
bool Runner::stop_condition() noexcept {
  if (cause_.status != Status::ok) {
    over_ = true;
    result_.exit_code = kExitFell;
    return true;
  }
  if (falls_.check_fall(state_, cause_)) {
    over_ = true;
    result_.fell = true;
    result_.exit_code = kExitFell;
    return true;
  }
  if (phases_->ended() || tick_ >= max_ticks_ || stop_flag().load(std::memory_order_relaxed)) {
    over_ = true;
    return true;
  }
  return false;
}

void Runner::write_and_advance() noexcept {
  previous_ = torques_;
  for (std::size_t j = 0; j < schema_.joints; ++j) previous_.tau_nm[j] = command_.tau_nm[j];
  Status s = backend_->write(command_, contacts_);
  if (s != Status::ok) faults_.count(s);
  log_applied(command_);
  const std::int64_t written_ns = monotonic_ns();
  for (std::size_t k = 0; k < substeps_; ++k) {
    // A stop request takes effect within ~1000 physics steps even inside one long tick.
    if ((k & 1023u) == 1023u && stop_flag().load(std::memory_order_relaxed)) break;
    s = backend_->advance(physics_dt_);
    if (s != Status::ok) {
      faults_.count(s);
      cause_.status = s;
      break;
    }
    // A sensor delay of a whole ticks + r physics steps samples the backend S − r steps into the tick.
    const std::size_t done = k + 1;
    if (done == sample_encoders_after_ || done == sample_cells_after_) sample_between_ticks(done);
  }
  pacer_->end_tick(tick_ - 1, state_.t_s, written_ns);  // paced: sleeps to the next deadline here
}

void Runner::sample_between_ticks(std::size_t steps_done) noexcept {
  const Status s = backend_->read(sample_frame_);
  if (s != Status::ok) faults_.count(s);
  sensors_.sample(sample_frame_, steps_done == sample_encoders_after_, steps_done == sample_cells_after_);
}

void Runner::finish_result() {
  result_.t_end_s = state_.t_s;
  result_.ticks = tick_;
  result_.message = stop_message(*this);
  if (cause_.status != Status::ok) {
    result_.exit_code = kExitFell;
    result_.fell = false;
  } else if (cause_.fell) {
    result_.exit_code = kExitFell;
    result_.fell = true;
  } else if (stop_flag().load()) {
    result_.exit_code = kExitStopped;  // a user's stop, not a fall
    result_.fell = false;
  } else if (result_.exit_code == kExitOk && !success_.empty()) {
    // Ran to its end: the scenario's success checks decide whether that is a success.
    result_.success = success_.evaluate(state_, *phases_);
    const std::string failed = success_failure_message(scenario_, result_.success, state_.t_s);
    if (!failed.empty()) {
      result_.exit_code = kExitUnmet;
      result_.message = failed;
    }
  }
}

RunResult Runner::run(const std::filesystem::path& out_dir) {
  std::filesystem::create_directories(out_dir);
  write_json(out_dir / "config.resolved.json", scenario_.resolved);
  const auto wall0 = std::chrono::steady_clock::now();
  start();
  // The logs stream to disk while the run goes on (recorder.hpp); until the final summary
  // replaces it, summary.json says that the run has not finished.
  write_json(out_dir / "summary.json",
             {{"complete", false},
              {"scenario", scenario_.file},
              {"control_period_s", scenario_.run.control_period_s},
              {"message",
               "the run started and did not finish: it was interrupted (killed, or it crashed); "
               "log.csv and loop.csv hold the ticks up to shortly before"}});
  if (scenario_.run.log_format == "mcap") recorder_->also_mcap(out_dir / "log.mcap", scenario_.robot);
  recorder_->stream_to(out_dir / "log.csv");
  if (frames_) frames_->stream_to(out_dir / "frames.csv");
  pacer_->stream_to(out_dir / "loop.csv");
  while (tick()) {
  }
  // Whatever stopped the loop (end, fall, fault, watchdog, SIGINT/SIGTERM), the last command
  // a backend sees is the safe one.
  {
    ActuatorCommand safe{};
    actuator_.safe(state_.t_s, state_, safe);
    (void)backend_->write(safe, contacts_);
    // The stop tick's command was never sent: on a backend that says what it applied, the
    // safe one was, in its place.
    if (!row_written_) log_applied(safe);
  }
  keep_last_row();
  pacer_->stop();
  result_.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  finish_result();
  recorder_->close();
  if (frames_) frames_->close();
  pacer_->close();
  const nlohmann::json final_summary = summary();
  write_json(out_dir / "summary.json", final_summary);
  recorder_->finish_mcap(final_summary.dump(2));
  return result_;
}

nlohmann::json Runner::summary() const { return run_summary(*this); }

}  // namespace zmpctl
