#include "zmpctl/host/runner.hpp"

#include <chrono>
#include <cmath>
#include <fstream>

#include "zmpctl/host/posture.hpp"

namespace zmpctl {

namespace {

constexpr std::size_t kColT = 0, kColPhase = 1, kColSupport = 2, kColCop = 3, kColCopRef = 4, kColPhi = 5,
                      kColComX = 6, kColForce = 7, kColFirstJoint = 8;

void write_json(const std::filesystem::path& path, const nlohmann::json& j) {
  std::ofstream out(path);
  out << j.dump(2) << '\n';
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

bool contains(const std::vector<std::string>& v, const std::string& x) {
  for (const auto& e : v)
    if (e == x) return true;
  return false;
}

/// A setting the backend cannot honour is an error, never silently ignored: every
/// environment key that differs from its default must be in the backend's `honoured` list,
/// and the contact mode must be one of its capabilities.
void check_honoured(const Scenario& sc, const BackendInfo& info, IssueList& issues) {
  const Environment& env = sc.environment;
  const Environment def;
  const std::string who = "backend \"" + sc.backend.plugin + "\" (" + info.engine + ")";
  auto need = [&](bool set, const char* key, std::string found) {
    if (set && !contains(info.honoured, key))
      issues.add({sc.file, std::string("/environment/") + key, who + " cannot honour this setting",
                  "the default (or a backend that honours " + std::string(key) + ")", std::move(found),
                  "remove environment." + std::string(key) + " or pick another backend with --backend; `zmpctl "
                  "plugins` lists what each backend honours"});
  };
  need(env.slope_rad != def.slope_rad, "slope_rad", std::to_string(env.slope_rad));
  need(env.gravity_mps2 != def.gravity_mps2, "gravity_mps2", std::to_string(env.gravity_mps2));
  need(env.external_force_n.x != 0.0 || env.external_force_n.y != 0.0, "external_force_n",
       "[" + std::to_string(env.external_force_n.x) + ", " + std::to_string(env.external_force_n.y) + "]");
  need(env.external_force_link != def.external_force_link && (env.external_force_n.x != 0.0 || env.external_force_n.y != 0.0),
       "external_force_link", env.external_force_link);
  need(env.friction != def.friction, "friction", std::to_string(env.friction));
  const std::string mode = to_string(env.contact);
  if (!contains(info.capabilities, mode))
    issues.add({sc.file, "/environment/contact", who + " does not support this contact mode",
                "one of its capabilities", mode, "use another environment.contact or another backend"});
}

nlohmann::json model_json(const BackendInfo& info) {
  nlohmann::json m;
  m["total_mass_kg"] = info.total_mass_kg;
  m["com_m"] = {info.com_m.x, info.com_m.y};
  nlohmann::json links = nlohmann::json::array();
  for (const auto& l : info.links)
    links.push_back({{"name", l.name}, {"mass_kg", l.mass_kg}, {"inertia_kgm2", l.inertia_kgm2},
                     {"com_m", {l.com_m.x, l.com_m.y}}});
  m["links"] = links;
  nlohmann::json cells = nlohmann::json::array();
  for (const auto& c : info.cells) cells.push_back({{"name", c.name}, {"position_m", {c.position_m.x, c.position_m.y}}});
  m["contact_points"] = cells;
  return m;
}

}  // namespace

nlohmann::json backend_model_json(const BackendInfo& info) { return model_json(info); }

std::atomic<bool>& Runner::stop_flag() noexcept {
  static std::atomic<bool> flag{false};
  return flag;
}

Runner::Runner(const Scenario& scenario, const PluginRegistry& registry)
    : scenario_(scenario),
      ctx_{scenario.robot, scenario.environment, scenario.run.control_period_s, scenario.file, ""} {
  IssueList issues;
  const std::string& file = scenario.file;
  const RobotModel& model = scenario.robot;

  // Backend: parameters validated against its schema, then the model is built.
  try {
    backend_ = registry.create<Backend>(scenario.backend.plugin, scenario.backend.params, file, scenario.backend.pointer);
    plugins_used_.push_back(registry.find("backend", scenario.backend.plugin, file, scenario.backend.pointer));
    backend_->load(model, scenario.environment);
    check_honoured(scenario, backend_->describe(), issues);
    physics_dt_ = backend_->physics_step_s();
    const double ratio = scenario.run.control_period_s / physics_dt_;
    if (!backend_->realtime()) {
      if (!(physics_dt_ > 0.0) || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || std::round(ratio) < 1.0) {
        issues.add({file, "/run/control_period_s", "control period is not an integer multiple of the physics step",
                    "a multiple of " + std::to_string(physics_dt_) + " s (backend \"" + scenario.backend.plugin + "\")",
                    std::to_string(scenario.run.control_period_s) + " s",
                    "change run.control_period_s or " + scenario.backend.pointer + "/physics_step_s"});
      }
      substeps_ = static_cast<std::size_t>(std::max(1.0, std::round(ratio)));
    }
  } catch (const ConfigError& e) {
    issues.add_all(e.issues());
  } catch (const std::exception& e) {
    issues.add({file, scenario.backend.pointer, std::string("backend failed to load: ") + e.what(), "", "", ""});
  }

  try {
    estimator_ = registry.create<StateEstimator>(scenario.estimator.plugin, scenario.estimator.params, file,
                                                 scenario.estimator.pointer);
    plugins_used_.push_back(registry.find("estimator", scenario.estimator.plugin, file, scenario.estimator.pointer));
    SetupContext ectx = ctx_;
    ectx.pointer = scenario.estimator.pointer;
    estimator_->configure(ectx);
  } catch (const ConfigError& e) {
    issues.add_all(e.issues());
  } catch (const std::exception& e) {
    issues.add({file, scenario.estimator.pointer, e.what(), "", "", ""});
  }

  try {
    phases_ = std::make_unique<PhaseMachine>(scenario, registry, ctx_);
    for (const auto& p : scenario.phases)
      for (const auto& l : p.laws) {
        bool seen = false;
        for (const auto& u : plugins_used_) seen = seen || u.name == l.plugin.plugin;
        if (!seen) plugins_used_.push_back(registry.find("law", l.plugin.plugin, file, l.plugin.pointer));
      }
  } catch (const ConfigError& e) {
    issues.add_all(e.issues());
  } catch (const std::exception& e) {
    issues.add({file, "/phases", e.what(), "", "", ""});
  }
  // Initial posture: as written, or solved from the environment ("balanced").
  for (std::size_t j = 0; j < model.joints().size(); ++j) {
    auto it = scenario.initial.joint_angles_rad.find(model.joints()[j].name);
    initial_.theta_rad[j] = it == scenario.initial.joint_angles_rad.end() ? 0.0 : it->second;
  }
  initial_.base_link = model.link_index(scenario.initial.base_link);
  if (initial_.base_link == RobotModel::npos) initial_.base_link = model.root_link();
  if (scenario.initial.balanced) {
    const PostureResult p =
        balanced_posture(model, scenario.environment, initial_.base_link, initial_.theta_rad, scenario.initial.cop_m);
    if (!p.converged)
      issues.add({file, "/initial/balanced", "no balanced posture found near the given joint angles",
                  "a posture with every foot flat and the static CoP at " + std::to_string(scenario.initial.cop_m) + " m",
                  "residual " + std::to_string(p.residual), "give initial.joint_angles_rad closer to a standing posture"});
    initial_.theta_rad = p.theta_rad;
  }
  issues.throw_if_any();

  actuator_ = ActuatorOutput(model, scenario.actuator, scenario.run.control_period_s);
  cop_ref_channel_ = phases_->channel_id("cop");

  // Log table, sized for the whole run so that recording never allocates.
  std::vector<std::string> cols = {"t", "phase", "support", "cop", "cop_ref", "phi", "com_x", "force_total"};
  for (const auto& j : model.joints()) cols.push_back("q." + j.name);
  for (const auto& j : model.joints()) cols.push_back("qd." + j.name);
  for (const auto& j : model.joints()) cols.push_back("tau." + j.name);
  for (const auto& c : model.load_cells()) cols.push_back("f." + c.name);
  max_ticks_ = static_cast<std::uint64_t>(std::llround(scenario.run.duration_s / scenario.run.control_period_s));
  recorder_ = std::make_unique<Recorder>(cols, max_ticks_ / scenario.run.log_every + 2);
  recorder_->set_labels(kColPhase, [&] {
    auto names = phases_->phase_names();
    names.push_back("end");
    return names;
  }());
  recorder_->set_labels(kColSupport, {"none", "double", "left", "right", "single"});
  loop_log_ = std::make_unique<Recorder>(
      std::vector<std::string>{"t", "wake_latency_us", "compute_us", "slack_us", "period_us"},
      max_ticks_ / scenario.run.log_every + 2);
  paced_ = backend_->realtime();
  period_ns_ = static_cast<std::int64_t>(std::llround(scenario.run.control_period_s * 1e9));
}

Runner::~Runner() = default;

void Runner::start() {
  backend_->reset(initial_);
  info_ = backend_->describe();
  tick_ = 0;
  over_ = false;
  result_ = RunResult{};
  const Status rs = backend_->read(frame_);
  if (rs != Status::ok) faults_.count(rs);
  estimator_->reset(frame_);
  (void)estimator_->update(frame_, state_);
  phases_->start(state_);
  loop_.reset(scenario_.run.control_period_s);
  // Real-time backends: real-time scheduling when permitted, then the first deadline one
  // period from now (the runner sleeps to absolute deadlines, never on simulated time).
  if (paced_) realtime_ = enter_realtime(80);
  wake_ns_ = prev_wake_ns_ = monotonic_ns();
  deadline_ns_ = wake_ns_ + period_ns_;
}

void Runner::end_tick_timing(std::int64_t written_ns) noexcept {
  LoopSample smp;
  smp.compute_s = 1e-9 * static_cast<double>(written_ns - wake_ns_);
  if (paced_) {
    const std::int64_t deadline = deadline_ns_;
    smp.slack_s = 1e-9 * static_cast<double>(deadline - written_ns);
    sleep_until_ns(deadline);
    prev_wake_ns_ = wake_ns_;
    wake_ns_ = monotonic_ns();
    smp.wake_latency_s = 1e-9 * static_cast<double>(wake_ns_ - deadline);
    smp.period_s = 1e-9 * static_cast<double>(wake_ns_ - prev_wake_ns_);
    // Keep the grid: the next deadline is one period later; after waking more than a period
    // late the slots that passed without a tick are skipped and counted as missed deadlines.
    deadline_ns_ = deadline + period_ns_;
    while (deadline_ns_ <= wake_ns_) {
      deadline_ns_ += period_ns_;
      ++smp.skipped_periods;
    }
  } else {
    // Simulated time: no sleeping; the "deadline" is one control period of wall time per
    // tick, i.e. slack < 0 means this run could not have kept up in real time.
    const std::int64_t end = monotonic_ns();
    smp.slack_s = 1e-9 * static_cast<double>(period_ns_ - (end - wake_ns_));
    prev_wake_ns_ = wake_ns_;
    wake_ns_ = end;
  }
  loop_.add(smp);
  if ((tick_ - 1) % scenario_.run.log_every == 0)
    if (double* row = loop_log_->next_row()) {
      row[0] = state_.t_s;
      row[1] = smp.wake_latency_s * 1e6;
      row[2] = smp.compute_s * 1e6;
      row[3] = smp.slack_s * 1e6;
      row[4] = smp.period_s * 1e6;
    }
}

void Runner::record() noexcept {
  if (tick_ % scenario_.run.log_every != 0) return;
  double* row = recorder_->next_row();
  if (!row) return;
  const std::size_t nj = scenario_.robot.joints().size();
  row[kColT] = state_.t_s;
  row[kColPhase] = phases_->ended() ? static_cast<double>(phases_->phase_names().size())
                                    : static_cast<double>(phases_->current());
  row[kColSupport] = static_cast<double>(static_cast<int>(state_.support));
  row[kColCop] = state_.cop_valid ? state_.cop_m : NAN;
  row[kColCopRef] = phases_->reference(cop_ref_channel_);
  row[kColPhi] = state_.phi_rad;
  row[kColComX] = state_.com_x_m;
  row[kColForce] = state_.force_total_n;
  std::size_t c = kColFirstJoint;
  for (std::size_t j = 0; j < nj; ++j) row[c++] = state_.theta_rad[j];
  for (std::size_t j = 0; j < nj; ++j) row[c++] = state_.theta_dot_radps[j];
  for (std::size_t j = 0; j < nj; ++j) row[c++] = command_.tau_nm[j];
  for (std::size_t k = 0; k < scenario_.robot.load_cells().size(); ++k) row[c++] = state_.cell_force_n[k];
}

bool Runner::tick() noexcept {
  if (over_) return false;
  const RobotModel& model = scenario_.robot;
  const std::size_t nj = model.joints().size();

  // Check the measurement (state_ was estimated from frame_ at the end of the last tick).
  Status s = Status::ok;
  for (std::size_t j = 0; j < nj; ++j) {
    if (!std::isfinite(frame_.theta_rad[j]) || !std::isfinite(frame_.theta_dot_radps[j])) {
      stop_status_ = Status::not_finite;
      stop_signal_ = static_cast<int>(kColFirstJoint + (std::isfinite(frame_.theta_rad[j]) ? nj + j : j));
      stop_value_ = std::isfinite(frame_.theta_rad[j]) ? frame_.theta_dot_radps[j] : frame_.theta_rad[j];
    } else if (std::abs(frame_.theta_dot_radps[j]) > scenario_.fall.max_joint_speed_radps) {
      stop_status_ = Status::runaway;
      stop_signal_ = static_cast<int>(kColFirstJoint + nj + j);
      stop_value_ = frame_.theta_dot_radps[j];
    }
  }
  for (std::size_t k = 0; k < model.load_cells().size(); ++k)
    if (!std::isfinite(frame_.cell_force_n[k])) {
      stop_status_ = Status::not_finite;
      stop_signal_ = static_cast<int>(kColFirstJoint + 3 * nj + k);
      stop_value_ = frame_.cell_force_n[k];
    }

  // Controller.
  if (stop_status_ == Status::ok) {
    s = phases_->step(state_, previous_, torques_, contacts_);
    if (s != Status::ok) faults_.count(s);
    s = actuator_.apply(state_.t_s, torques_, command_);
    if (s != Status::ok) faults_.count(s);
  } else {
    actuator_.safe(state_.t_s, state_, command_);
  }
  record();
  ++tick_;

  result_.steps_completed = static_cast<int>(phases_->steps());

  // Stop conditions, in order: fault, fall, end of the phase graph, duration, stop request.
  if (stop_status_ != Status::ok) {
    over_ = true;
    result_.exit_code = kExitFell;
    return false;
  }
  if (std::abs(state_.phi_rad) > scenario_.fall.max_abs_phi_rad) {
    over_ = true;
    result_.fell = true;
    result_.exit_code = kExitFell;
    stop_signal_ = static_cast<int>(kColPhi);
    stop_value_ = state_.phi_rad;
    return false;
  }
  if (state_.force_total_n < 1.0) {
    if (unloaded_since_s_ < 0.0) unloaded_since_s_ = state_.t_s;
    if (state_.t_s - unloaded_since_s_ > scenario_.fall.max_unloaded_s) {
      over_ = true;
      result_.fell = true;
      result_.exit_code = kExitFell;
      stop_signal_ = static_cast<int>(kColForce);
      stop_value_ = state_.force_total_n;
      return false;
    }
  } else {
    unloaded_since_s_ = -1.0;
  }
  if (phases_->ended() || tick_ >= max_ticks_ || stop_flag().load(std::memory_order_relaxed)) {
    over_ = true;
    return false;
  }

  // Actuate and advance the physics by one control period.
  previous_ = torques_;
  for (std::size_t j = 0; j < nj; ++j) previous_.tau_nm[j] = command_.tau_nm[j];
  s = backend_->write(command_, contacts_);
  if (s != Status::ok) faults_.count(s);
  const std::int64_t written_ns = monotonic_ns();
  for (std::size_t k = 0; k < substeps_; ++k) {
    s = backend_->advance(physics_dt_);
    if (s != Status::ok) {
      faults_.count(s);
      stop_status_ = s;
      break;
    }
  }
  end_tick_timing(written_ns);  // paced: sleeps to the next deadline here
  s = backend_->read(frame_);
  if (s != Status::ok) {
    faults_.count(s);
    if (s == Status::not_finite || s == Status::engine_error) stop_status_ = s;
  }
  s = estimator_->update(frame_, state_);
  if (s != Status::ok) faults_.count(s);
  if (stop_status_ != Status::ok && stop_signal_ < 0) {
    over_ = true;
    result_.exit_code = kExitFell;
    return false;
  }
  return true;
}

void Runner::finish(int code, bool fell, std::string message) {
  result_.exit_code = code;
  result_.fell = fell;
  result_.message = std::move(message);
}

RunResult Runner::run(const std::filesystem::path& out_dir) {
  std::filesystem::create_directories(out_dir);
  write_json(out_dir / "config.resolved.json", scenario_.resolved);
  const auto wall0 = std::chrono::steady_clock::now();
  start();
  while (tick()) {
  }
  // Whatever stopped the loop (end, fall, fault, watchdog, SIGINT/SIGTERM), the last command
  // a backend sees is the safe one.
  {
    ActuatorCommand safe{};
    actuator_.safe(state_.t_s, state_, safe);
    (void)backend_->write(safe, contacts_);
  }
  if (paced_) leave_realtime(realtime_);
  result_.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  result_.t_end_s = state_.t_s;
  result_.ticks = tick_;
  // Explain an early stop (formatting happens here, after the loop).
  char buf[256];
  const std::string signal = stop_signal_ >= 0 ? recorder_->names()[static_cast<std::size_t>(stop_signal_)] : "";
  if (stop_status_ != Status::ok) {
    if (stop_signal_ >= 0)
      std::snprintf(buf, sizeof buf, "simulation blew up at t = %.4f s: %s = %g (%s)", state_.t_s, signal.c_str(),
                    stop_value_, to_string(stop_status_));
    else
      std::snprintf(buf, sizeof buf, "run-time fault at t = %.4f s: backend reported %s%s%s", state_.t_s,
                    to_string(stop_status_), backend_->fault_message()[0] ? ": " : "", backend_->fault_message());
    finish(kExitFell, false, buf);
  } else if (result_.fell) {
    std::snprintf(buf, sizeof buf, "the robot fell at t = %.4f s: %s = %g beyond the fall criterion", state_.t_s,
                  signal.c_str(), stop_value_);
    finish(kExitFell, true, buf);
  } else if (stop_flag().load()) {
    finish(kExitFell, false, "stopped by a signal (SIGINT/SIGTERM)");
  }
  recorder_->write_csv(out_dir / "log.csv");
  loop_log_->write_csv(out_dir / "loop.csv");
  write_json(out_dir / "summary.json", summary());
  return result_;
}

nlohmann::json Runner::summary() const {
  const RobotModel& model = scenario_.robot;
  nlohmann::json s;
  s["scenario"] = scenario_.file;
  s["exit_code"] = result_.exit_code;
  s["fell"] = result_.fell;
  s["message"] = result_.message;
  s["ran_to_end"] = result_.exit_code == kExitOk;
  s["t_end_s"] = state_.t_s;
  s["ticks"] = tick_;
  s["control_period_s"] = scenario_.run.control_period_s;
  s["physics_step_s"] = physics_dt_;
  s["wall_time_s"] = result_.wall_time_s;
  s["steps_completed"] = result_.steps_completed;
  nlohmann::json phases = nlohmann::json::array();
  for (std::size_t i = 0; i < phases_->history_size(); ++i) {
    const auto& e = phases_->history(i);
    phases.push_back({{"phase", phases_->phase_name(e.phase)}, {"t_s", e.t_s}});
  }
  s["phases"] = phases;
  s["phase_history_dropped"] = phases_->history_dropped();
  nlohmann::json fin;
  fin["t_s"] = state_.t_s;
  fin["cop_m"] = state_.cop_valid ? nlohmann::json(state_.cop_m) : nlohmann::json(nullptr);
  fin["phi_rad"] = state_.phi_rad;
  fin["com_x_m"] = state_.com_x_m;
  fin["force_total_n"] = state_.force_total_n;
  fin["support"] = to_string(state_.support);
  for (std::size_t j = 0; j < model.joints().size(); ++j) {
    fin["theta_rad"][model.joints()[j].name] = state_.theta_rad[j];
    fin["tau_nm"][model.joints()[j].name] = command_.tau_nm[j];
  }
  for (std::size_t k = 0; k < model.load_cells().size(); ++k)
    fin["cell_force_n"][model.load_cells()[k].name] = state_.cell_force_n[k];
  s["final"] = fin;
  nlohmann::json b;
  b["name"] = info_.name;
  b["engine"] = info_.engine;
  b["engine_version"] = info_.engine_version;
  b["capabilities"] = info_.capabilities;
  b["honoured"] = info_.honoured;
  {
    const BackendInfo now = backend_->describe();  // warnings and counters as of the end of the run
    b["warnings"] = now.warnings;
    nlohmann::json counters = nlohmann::json::object();
    for (const auto& [name, n] : now.counters) counters[name] = n;
    b["counters"] = counters;
  }
  b["physics_step_s"] = info_.physics_step_s;
  b["model"] = model_json(info_);
  s["backend"] = b;
  nlohmann::json plugins = nlohmann::json::array();
  for (const auto& p : plugins_used_)
    plugins.push_back({{"name", p.name}, {"kind", p.kind}, {"version", p.version}, {"path", p.path.string()}});
  s["plugins"] = plugins;
  nlohmann::json faults = nlohmann::json::object();
  for (std::size_t k = 1; k < static_cast<std::size_t>(Status::kCount); ++k) {
    const auto st = static_cast<Status>(k);
    if (faults_.get(st)) faults[to_string(st)] = faults_.get(st);
  }
  s["faults"] = faults;
  nlohmann::json loop = loop_.to_json(paced_);
  if (paced_)
    loop["realtime"] = {{"sched_fifo", realtime_.sched_fifo},
                        {"priority", realtime_.priority},
                        {"memory_locked", realtime_.memory_locked},
                        {"note", realtime_.note}};
  s["loop"] = loop;
  s["log_rows"] = recorder_->rows();
  s["log_rows_dropped"] = recorder_->dropped();
  s["environment"] = {{"slope_rad", scenario_.environment.slope_rad},
                      {"external_force_n", {scenario_.environment.external_force_n.x, scenario_.environment.external_force_n.y}},
                      {"contact", to_string(scenario_.environment.contact)}};
  return s;
}

}  // namespace zmpctl
