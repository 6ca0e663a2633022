// summary.json and the explanation of an early stop (host/run_report.hpp).
#include "zmpctl/host/run_report.hpp"

#include <cmath>
#include <cstdio>

#include "zmpctl/host/runner.hpp"

namespace zmpctl {

nlohmann::json backend_model_json(const BackendInfo& info) {
  nlohmann::json m;
  m["total_mass_kg"] = info.total_mass_kg;
  m["com_m"] = {info.com_m.x, info.com_m.y};
  nlohmann::json links = nlohmann::json::array();
  for (const auto& l : info.links)
    links.push_back({{"name", l.name},
                     {"mass_kg", l.mass_kg},
                     {"inertia_kgm2", l.inertia_kgm2},
                     {"com_m", {l.com_m.x, l.com_m.y}}});
  m["links"] = links;
  nlohmann::json cells = nlohmann::json::array();
  for (const auto& c : info.cells)
    cells.push_back({{"name", c.name}, {"position_m", {c.position_m.x, c.position_m.y}}});
  m["contact_points"] = cells;
  return m;
}

std::string stop_message(const Runner& runner) {
  const StopCause& cause = runner.stop_cause();
  const State& state = runner.state();
  char buf[768];  // room for the backend's fault message (512) after the prefix
  const std::string signal = cause.signal >= 0 ? runner.recorder().names()[static_cast<std::size_t>(cause.signal)] : "";
  if (cause.status != Status::ok) {
    if (cause.signal >= 0)
      std::snprintf(buf, sizeof buf, "simulation blew up at t = %.4f s: %s = %g (%s)", state.t_s, signal.c_str(),
                    cause.value, to_string(cause.status));
    else
      std::snprintf(buf, sizeof buf, "run-time fault at t = %.4f s: backend reported %s%s%s", state.t_s,
                    to_string(cause.status), runner.backend().fault_message()[0] ? ": " : "",
                    runner.backend().fault_message());
    return buf;
  }
  if (cause.fell) {
    std::snprintf(buf, sizeof buf, "the robot fell at t = %.4f s: %s = %g beyond the fall criterion", state.t_s,
                  signal.c_str(), cause.value);
    return buf;
  }
  if (Runner::stop_flag().load()) return "stopped by a signal (SIGINT/SIGTERM)";
  return "";
}

namespace {

nlohmann::json final_state_json(const Runner& runner) {
  const RobotModel& model = runner.scenario().robot;
  const State& state = runner.state();
  nlohmann::json fin;
  fin["t_s"] = state.t_s;
  fin["cop_m"] = state.cop_valid ? nlohmann::json(state.cop_m) : nlohmann::json(nullptr);
  fin["phi_rad"] = state.phi_rad;
  fin["com_x_m"] = state.com_x_m;
  fin["force_total_n"] = state.force_total_n;
  fin["support"] = to_string(state.support);
  for (std::size_t j = 0; j < model.joints().size(); ++j) {
    fin["theta_rad"][model.joints()[j].name] = state.theta_rad[j];
    fin["tau_nm"][model.joints()[j].name] = runner.command().tau_nm[j];
  }
  for (std::size_t k = 0; k < model.load_cells().size(); ++k)
    fin["cell_force_n"][model.load_cells()[k].name] = state.cell_force_n[k];
  return fin;
}

nlohmann::json backend_json(const Runner& runner) {
  const BackendInfo& info = runner.backend_info();
  nlohmann::json b;
  b["name"] = info.name;
  b["engine"] = info.engine;
  b["engine_version"] = info.engine_version;
  b["capabilities"] = info.capabilities;
  b["honoured"] = info.honoured;
  {
    const BackendInfo now = runner.backend().describe();  // warnings and counters as of the end of the run
    b["warnings"] = now.warnings;
    nlohmann::json counters = nlohmann::json::object();
    for (const auto& [name, n] : now.counters) counters[name] = n;
    b["counters"] = counters;
  }
  b["physics_step_s"] = info.physics_step_s;
  b["model"] = backend_model_json(info);
  return b;
}

}  // namespace

nlohmann::json run_summary(const Runner& runner) {
  const Scenario& sc = runner.scenario();
  const RunResult& result = runner.result();
  const PhaseMachine& phases = runner.phases();
  nlohmann::json s;
  s["scenario"] = sc.file;
  s["exit_code"] = result.exit_code;
  s["fell"] = result.fell;
  s["message"] = result.message;
  s["ran_to_end"] = result.exit_code == kExitOk || result.exit_code == kExitUnmet;
  s["complete"] = true;  // written at the end of the run (an interrupted run has "complete": false)
  s["stopped"] = result.exit_code == kExitStopped;  // SIGINT/SIGTERM, not a fall
  s["t_end_s"] = runner.state().t_s - runner.t_offset_s();
  // log.csv's t = the backend's clock − t_offset_s (0 on the simulators; the robot's clock at
  // the first tick on the robot, whose own clock is the column t_robot).
  s["t_offset_s"] = runner.t_offset_s();
  s["log_every"] = sc.run.log_every;
  s["ticks"] = runner.ticks();
  s["control_period_s"] = sc.run.control_period_s;
  s["physics_step_s"] = runner.physics_step_s();
  s["wall_time_s"] = result.wall_time_s;
  s["steps_completed"] = result.steps_completed;
  if (!sc.success.empty()) {
    // Each check as written, whether it passed and what was measured; null for both when the
    // checks were not evaluated (the run fell, faulted or was stopped).
    nlohmann::json checks = nlohmann::json::array();
    for (std::size_t i = 0; i < sc.success.size(); ++i) {
      nlohmann::json c = {{"check", sc.success[i].given}, {"passed", nullptr}, {"value", nullptr}};
      if (i < result.success.size()) {
        const SuccessOutcome& o = result.success[i];
        c["passed"] = o.passed;
        const bool count = sc.success[i].kind == SuccessCheckSpec::Kind::steps_at_least ||
                           sc.success[i].kind == SuccessCheckSpec::Kind::reached;
        if (count) c["value"] = static_cast<std::uint64_t>(o.value);
        else if (std::isfinite(o.value)) c["value"] = o.value;
      }
      checks.push_back(c);
    }
    s["success"] = checks;
  }
  nlohmann::json history = nlohmann::json::array();
  for (std::size_t i = 0; i < phases.history_size(); ++i) {
    const auto& e = phases.history(i);
    history.push_back({{"phase", phases.phase_name(e.phase)}, {"t_s", e.t_s - runner.t_offset_s()}});
  }
  s["phases"] = history;
  s["phase_history_dropped"] = phases.history_dropped();
  s["final"] = final_state_json(runner);
  s["backend"] = backend_json(runner);
  nlohmann::json plugins = nlohmann::json::array();
  for (const auto& p : runner.plugins_used())
    plugins.push_back({{"name", p.name}, {"kind", p.kind}, {"version", p.version}, {"path", p.path.string()}});
  s["plugins"] = plugins;
  nlohmann::json faults = nlohmann::json::object();
  for (std::size_t k = 1; k < static_cast<std::size_t>(Status::kCount); ++k) {
    const auto st = static_cast<Status>(k);
    if (runner.faults().get(st)) faults[to_string(st)] = runner.faults().get(st);
  }
  s["faults"] = faults;
  const LoopPacer& pacer = runner.pacer();
  nlohmann::json loop = pacer.stats().to_json(pacer.paced());
  if (pacer.paced())
    loop["realtime"] = {{"sched_fifo", pacer.realtime().sched_fifo},
                        {"priority", pacer.realtime().priority},
                        {"memory_locked", pacer.realtime().memory_locked},
                        {"note", pacer.realtime().note}};
  s["loop"] = loop;
  s["log_rows"] = runner.recorder().rows();
  s["log_rows_dropped"] = runner.recorder().dropped();
  s["environment"] = {{"slope_rad", sc.environment.slope_rad},
                      {"external_force_n", {sc.environment.external_force_n.x, sc.environment.external_force_n.y}},
                      {"contact", to_string(sc.environment.contact)}};
  return s;
}

}  // namespace zmpctl
