#include "zmpctl/replay/closed_loop.hpp"

#include <cmath>
#include <fstream>

#include "zmpctl/compare/compare.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/host/runner.hpp"
#include "zmpctl/replay/measured_band.hpp"

namespace zmpctl::replay {

namespace {

/// A signal on strictly increasing stamps: a robot's log can repeat a frame's time (a stale
/// tick); such rows are dropped.
compare::Series increasing(const compare::Series& s) {
  compare::Series out;
  for (std::size_t i = 0; i < s.t_s.size(); ++i)
    if (out.t_s.empty() || s.t_s[i] > out.t_s.back()) {
      out.t_s.push_back(s.t_s[i]);
      out.value.push_back(s.value[i]);
    }
  return out;
}

}  // namespace

EngineClosedLoop replay_closed_loop(const RecordedRun& run, const std::string& backend, const PluginRegistry& registry,
                                    double tolerance_factor, double contact_settle_s,
                                    const std::filesystem::path& out_dir) {
  EngineClosedLoop e;
  e.backend = backend;
  e.dir = out_dir / backend;
  LoadOptions lo;
  lo.set = run.set;
  lo.backend = backend;
  Scenario sc = load_scenario((run.dir / "config.resolved.json").string(), lo);
  // From the recorded initial posture.
  sc.initial.balanced = false;
  for (const Joint& j : sc.robot.joints()) sc.initial.joint_angles_rad[j.name] = run.log.values("q." + j.name).front();
  {
    Runner runner(std::move(sc), registry);
    if (runner.physics_step_s() == 0.0)
      throw ConfigError(ConfigIssue{"--backends", "", "not a simulator",
                                    "a backend with a physics step (ode, simbody, mujoco)", backend,
                                    "closed-loop replay runs the scenario on a simulator"});
    const RunResult r = runner.run(e.dir);
    e.engine = runner.backend_info().engine;
    e.exit_code = r.exit_code;
    e.fell = r.fell;
    e.message = r.message;
  }
  const LogTable sim = LogTable::read_csv(e.dir / "log.csv");
  nlohmann::json sim_summary;
  {
    std::ifstream in(e.dir / "summary.json");
    sim_summary = nlohmann::json::parse(in);
  }
  for (const auto& s : compare::compared_signals(run.scenario.robot)) {
    SignalAgreement a;
    a.signal = s;
    a.unit = compare::signal_unit(s);
    const compare::Series recorded = increasing(compare::series(run.log, s));
    a.noise = noise_sigma(recorded.value);
    a.tolerance = measured_tolerance(s, a.noise, tolerance_factor);
    compare::Difference d = compare::difference(increasing(compare::series(sim, s)), recorded);
    // The simulator's contacts settle after its reset: forces are compared from contact_settle_s on.
    if (force_signal(s))
      for (std::size_t i = 0; i < d.t_s.size(); ++i)
        if (d.t_s[i] < contact_settle_s - 1e-12) d.diff[i] = NAN;
    const compare::Stats st = compare::statistics(d, compare::signal_floor(s));
    a.rms = st.rms;
    a.max_abs = st.max_abs;
    a.t_max_s = st.t_max_s;
    a.nrms = st.nrms;
    compare::Band band;
    band.floor = a.tolerance;
    const compare::BandCheck bc = compare::check_band(d, band);
    a.first_exit_s = std::isnan(bc.first_exit_t_s) ? -1.0 : bc.first_exit_t_s;
    e.signals.push_back(a);
  }
  const auto rows = compare::align_events({compare::phase_events(run.summary), compare::phase_events(sim_summary)});
  for (const auto& r : rows) {
    PhaseSwitch p;
    for (std::size_t k = 0; k < r.cells.size(); ++k)
      if (r.cells[k]) {
        p.phase = r.cells[k]->name;
        (k == 0 ? p.recorded_s : p.simulated_s) = r.cells[k]->t_s;
      }
    e.phases.push_back(p);
  }
  return e;
}

nlohmann::json to_json(const EngineClosedLoop& e) {
  nlohmann::json j;
  j["backend"] = e.backend;
  j["engine"] = e.engine;
  j["dir"] = e.dir.string();
  j["exit_code"] = e.exit_code;
  j["fell"] = e.fell;
  j["message"] = e.message;
  nlohmann::json sig = nlohmann::json::array();
  for (const auto& s : e.signals)
    sig.push_back({{"signal", s.signal},
                   {"unit", s.unit},
                   {"rms", s.rms},
                   {"max_abs", s.max_abs},
                   {"t_max_s", s.t_max_s},
                   {"nrms", s.nrms},
                   {"noise_sigma", s.noise},
                   {"tolerance", s.tolerance},
                   {"first_exit_s", s.first_exit_s < 0 ? nlohmann::json(nullptr) : nlohmann::json(s.first_exit_s)}});
  j["signals"] = sig;
  nlohmann::json ph = nlohmann::json::array();
  for (const auto& p : e.phases)
    ph.push_back({{"phase", p.phase},
                  {"recorded_s", p.recorded_s ? nlohmann::json(*p.recorded_s) : nlohmann::json(nullptr)},
                  {"simulated_s", p.simulated_s ? nlohmann::json(*p.simulated_s) : nlohmann::json(nullptr)}});
  j["phases"] = ph;
  return j;
}

}  // namespace zmpctl::replay
