#include "zmpctl/replay/open_loop.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "zmpctl/compare/compare.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/host/recorder.hpp"
#include "zmpctl/host/run_setup.hpp"
#include "zmpctl/replay/measured_band.hpp"

namespace zmpctl::replay {

namespace fs = std::filesystem;

void require_full_rate_log(const RecordedRun& run) {
  const auto every = run.summary.value("log_every", std::uint64_t{0});
  if (every != 1)
    throw ConfigError(
        ConfigIssue{(run.dir / "summary.json").string(), "/log_every",
                    "a decimated log: open-loop replay drives the simulator with the command of every tick",
                    "run.log_every = 1", "run.log_every = " + (every ? std::to_string(every) : std::string("unknown")),
                    "record the run again with --set run.log_every=1"});
  const auto ticks = run.summary.value("ticks", std::uint64_t{0});
  if (run.log.rows() != ticks || ticks < 2)
    throw ConfigError(ConfigIssue{(run.dir / "log.csv").string(), "", "rows missing (an interrupted log)",
                                  std::to_string(ticks) + " rows (summary.json ticks)",
                                  std::to_string(run.log.rows()) + " rows", "record the run again and let it finish"});
}

namespace {

/// What a simulator predicts at each tick of a stretch of the recorded run.
struct Prediction {
  std::size_t start = 0, count = 0;
  std::vector<std::vector<double>> values;  // per signal, per tick
};

class Predictor {
 public:
  Predictor(const RecordedRun& run, const std::string& backend, const PluginRegistry& registry) {
    LoadOptions lo;
    lo.set = run.set;
    lo.backend = backend;
    scenario_ = load_scenario((run.dir / "config.resolved.json").string(), lo);
    IssueList issues;
    plugins_ = build_plugins(scenario_, registry, issues);
    issues.throw_if_any();
    if (plugins_.backend->physics_step_s() == 0.0)
      throw ConfigError(ConfigIssue{"--backends", "", "not a simulator",
                                    "a backend with a physics step (ode, simbody, mujoco)", backend,
                                    "open-loop replay predicts the robot with a simulator"});
    plugins_.backend->activate();
    engine_ = plugins_.backend->describe().engine;
    const RobotModel& m = scenario_.robot;
    for (const auto& s : compare::compared_signals(m))
      if (s.rfind("tau.", 0) != 0) signals_.push_back(s);
    signals_.push_back("force_total");
    // The steps of the prediction: one per distinct sensor frame. A robot log repeats a frame
    // at a stale tick and skips the frames a late tick superseded; its robot clock and
    // sequence numbers say how much robot time passed (t_robot, sequence). The command in
    // force from one frame to the next is the newest one computed before the next frame came:
    // that of the last tick that used the frame (the emulator and a robot apply the newest
    // command at each period). A simulator's log has one step per tick.
    const bool robot = run.log.has("sequence") && run.log.has("t_robot");
    const std::size_t rows = run.log.rows();
    std::vector<std::size_t> first, last;
    if (robot) {
      const auto& seq = run.log.values("sequence");
      for (std::size_t i = 0; i < rows; ++i) {
        if (i == 0 || seq[i] != seq[i - 1]) first.push_back(i);
        if (i + 1 == rows || seq[i + 1] != seq[i]) last.push_back(i);
      }
    } else {
      for (std::size_t i = 0; i < rows; ++i) first.push_back(i), last.push_back(i);
    }
    const std::vector<double>* clock = robot ? &run.log.values("t_robot") : nullptr;
    const double period = scenario_.run.control_period_s;
    for (std::size_t k = 0; k < first.size(); ++k) {
      t_.push_back(clock ? (*clock)[first[k]] - (*clock)[first[0]] : static_cast<double>(k) * period);
    }
    for (std::size_t k = 0; k < first.size(); ++k) dt_.push_back(k + 1 < first.size() ? t_[k + 1] - t_[k] : period);
    for (const auto& s : signals_) recorded_.push_back(pick(run.log.values(s), first));
    // Rates and the applied torques at full precision from frames.csv when the run wrote one
    // (the robot's), else from log.csv (%.10g).
    const LogTable& src = run.frames ? *run.frames : run.log;
    for (const auto& j : m.joints()) {
      q_.push_back(pick(run.log.values("q." + j.name), first));
      qd_.push_back(pick(src.values((run.frames ? "theta_dot." : "qd.") + j.name), first));
      tau_.push_back(pick(src.values("tau." + j.name), last));
    }
  }

  static std::vector<double> pick(const std::vector<double>& v, const std::vector<std::size_t>& rows) {
    std::vector<double> out;
    out.reserve(rows.size());
    for (std::size_t r : rows) out.push_back(v[r]);
    return out;
  }

  const std::vector<std::string>& signals() const { return signals_; }
  const std::vector<double>& recorded(std::size_t s) const { return recorded_[s]; }
  const std::vector<double>& t() const { return t_; }
  const std::string& engine() const { return engine_; }
  void set_contact_settle(double s) { settle_s_ = s; }
  const Scenario& scenario() const { return scenario_; }

  /// From the recorded posture at tick @p start, driven by the recorded torques, for @p count ticks.
  Prediction predict(std::size_t start, std::size_t count) {
    Prediction p;
    p.start = start;
    p.values.assign(signals_.size(), {});
    Scenario sc = scenario_;
    sc.initial.balanced = false;
    for (std::size_t j = 0; j < q_.size(); ++j) sc.initial.joint_angles_rad[sc.robot.joints()[j].name] = q_[j][start];
    IssueList issues;
    InitialState initial = initial_posture(sc, issues);
    issues.throw_if_any();
    for (std::size_t j = 0; j < qd_.size(); ++j) initial.theta_dot_radps[j] = qd_[j][start];
    Backend& b = *plugins_.backend;
    StateEstimator& est = *plugins_.estimator;
    b.reset(initial);
    SensorFrame frame;
    State state;
    ActuatorCommand cmd;
    cmd.mode = ActuatorMode::torque;
    const ContactRequest contacts{};
    for (std::size_t i = 0; i < count && start + i < t_.size(); ++i) {
      const Status rs = b.read(frame);
      if (rs != Status::ok && rs != Status::no_contact) break;
      if (i == 0) est.reset(frame);
      (void)est.update(frame, state);
      // A reset engine has not solved its contacts yet: its first frame has no forces, and its
      // contacts settle in the first milliseconds (ODE ~8 ms from rest at zero penetration):
      // the forces are not compared (NaN) before OpenLoopOptions::contact_settle_s.
      for (std::size_t s = 0; s < signals_.size(); ++s)
        p.values[s].push_back(force_signal(signals_[s]) && (i == 0 || t_[start + i] - t_[start] < settle_s_ - 1e-12)
                                  ? NAN
                                  : value(signals_[s], frame, state, sc.robot));
      ++p.count;
      for (std::size_t j = 0; j < q_.size(); ++j) cmd.tau_nm[j] = tau_[j][start + i];
      cmd.t_s = frame.t_s;
      if (b.write(cmd, contacts) == Status::engine_error) break;
      bool ok = true;
      const auto steps = static_cast<std::size_t>(std::max(1.0, std::round(dt_[start + i] / plugins_.physics_step_s)));
      for (std::size_t k = 0; k < steps && ok; ++k) ok = b.advance(plugins_.physics_step_s) == Status::ok;
      if (!ok) break;
    }
    return p;
  }

 private:
  static double value(const std::string& s, const SensorFrame& f, const State& st, const RobotModel& m) {
    if (s == "cop") return st.cop_valid ? st.cop_m : NAN;
    if (s == "phi") return st.phi_rad;
    if (s == "com_x") return st.com_x_m;
    if (s == "force_total") return st.force_total_n;
    if (s.rfind("q.", 0) == 0) return f.theta_rad[m.joint_index(s.substr(2))];
    if (s.rfind("f.", 0) == 0) return f.cell_force_n[m.cell_index(s.substr(2))];
    return NAN;
  }

  Scenario scenario_;
  RunPlugins plugins_;
  std::string engine_;
  std::vector<std::string> signals_;
  std::vector<std::vector<double>> recorded_, q_, qd_, tau_;
  double settle_s_ = 0.0;
  std::vector<double> t_, dt_;  ///< per step: time since the first frame, to the next frame
};

compare::Series slice(const std::vector<double>& t, const std::vector<double>& v, std::size_t start, std::size_t n) {
  compare::Series s;
  s.t_s.assign(t.begin() + static_cast<long>(start), t.begin() + static_cast<long>(start + n));
  s.value.assign(v.begin() + static_cast<long>(start), v.begin() + static_cast<long>(start + n));
  return s;
}

double tolerance(const std::string& signal, double sigma, const OpenLoopOptions& o) {
  return measured_tolerance(signal, sigma, o.tolerance_factor);
}

void write_prediction_log(const fs::path& path, const Predictor& pr, const Prediction& p) {
  const RobotModel& m = pr.scenario().robot;
  Recorder rec(LogSchema::names(m), p.count);
  rec.allocate();
  const auto& sig = pr.signals();
  for (std::size_t i = 0; i < p.count; ++i) {
    double* row = rec.next_row();
    for (std::size_t c = 0; c < rec.columns(); ++c) row[c] = NAN;
    row[rec.column("t")] = pr.t()[p.start + i];
    for (std::size_t s = 0; s < sig.size(); ++s) {
      const std::size_t c = rec.column(sig[s]);
      if (c != Recorder::npos) row[c] = p.values[s][i];
    }
  }
  rec.write_csv(path);
}

}  // namespace

EngineOpenLoop replay_open_loop(const RecordedRun& run, const std::string& backend, const PluginRegistry& registry,
                                const OpenLoopOptions& o, const fs::path& out_dir) {
  require_full_rate_log(run);
  EngineOpenLoop e;
  e.backend = backend;
  e.dir = out_dir / backend;
  fs::create_directories(e.dir);
  Predictor pr(run, backend, registry);
  e.engine = pr.engine();
  const auto& t = pr.t();
  const std::size_t n = t.size();
  const auto& sig = pr.signals();
  pr.set_contact_settle(o.contact_settle_s);

  // From the start, over the whole run.
  const Prediction whole = pr.predict(0, n);
  write_prediction_log(e.dir / "log.csv", pr, whole);
  e.horizon_s = t[n - 1] - t[0];
  for (std::size_t s = 0; s < sig.size(); ++s) {
    SignalPrediction sp;
    sp.signal = sig[s];
    sp.unit = compare::signal_unit(sig[s]);
    sp.noise = noise_sigma(pr.recorded(s));
    sp.tolerance = tolerance(sig[s], sp.noise, o);
    compare::Series pred{std::vector<double>(t.begin(), t.begin() + static_cast<long>(whole.count)), whole.values[s]};
    const compare::Difference d = compare::difference(pred, slice(t, pr.recorded(s), 0, n));
    const compare::Stats st = compare::statistics(d, compare::signal_floor(sig[s]));
    sp.rms = st.rms;
    sp.max_abs = st.max_abs;
    sp.t_max_s = st.t_max_s;
    compare::Band band;
    band.floor = sp.tolerance;
    const compare::BandCheck bc = compare::check_band(d, band);
    sp.horizon_s = std::isnan(bc.first_exit_t_s) ? t[whole.count - 1] - t[0] : bc.first_exit_t_s - t[0];
    e.horizon_s = std::min(e.horizon_s, sp.horizon_s);
    e.signals.push_back(sp);
  }

  // The prediction-error curve: restarts every T seconds.
  // (On the steps' clock: a robot log's steps are not evenly spaced.)
  std::vector<std::size_t> starts;
  for (std::size_t k = 0; k + 1 < n; ++k)
    if (starts.empty() || t[k] - t[starts.back()] >= o.restart_every_s - 1e-9) starts.push_back(k);
  std::vector<double> early_sum(sig.size(), 0.0);
  std::size_t restarts = 0;
  std::ofstream curve(e.dir / "curve.csv");
  curve << "t_start_s,horizon_s,capped,first_signal\n";
  for (const std::size_t start : starts) {
    std::size_t end = start;
    while (end < n && t[end] - t[start] <= o.max_horizon_s + 1e-9) ++end;
    const std::size_t count = std::max<std::size_t>(2, end - start);
    const Prediction p = pr.predict(start, count);
    if (p.count < 2) continue;
    CurvePoint c;
    c.t_start_s = t[start];
    c.horizon_s = t[start + p.count - 1] - t[start];
    c.capped = true;
    for (std::size_t s = 0; s < sig.size(); ++s) {
      compare::Series pred = slice(t, p.values[s], 0, 0);
      pred.t_s.assign(t.begin() + static_cast<long>(start), t.begin() + static_cast<long>(start + p.count));
      pred.value = p.values[s];
      const compare::Difference d = compare::difference(pred, slice(t, pr.recorded(s), start, p.count));
      compare::Band band;
      band.floor = e.signals[s].tolerance;
      const compare::BandCheck bc = compare::check_band(d, band);
      if (!std::isnan(bc.first_exit_t_s) && bc.first_exit_t_s - t[start] < c.horizon_s) {
        c.horizon_s = bc.first_exit_t_s - t[start];
        c.capped = false;
        c.first_signal = sig[s];
      }
      // The early error: mean |difference| over ticks 1 … 20 (the first 20 ms at 1 ms).
      double sum = 0.0;
      std::size_t k = 0;
      for (std::size_t i = 1; i <= 20 && i < p.count; ++i)
        if (std::isfinite(d.diff[i])) {
          sum += std::abs(d.diff[i]);
          ++k;
        }
      if (k) early_sum[s] += sum / static_cast<double>(k);
    }
    ++restarts;
    curve << c.t_start_s << ',' << c.horizon_s << ',' << (c.capped ? 1 : 0) << ',' << c.first_signal << '\n';
    e.curve.push_back(c);
  }
  for (std::size_t s = 0; s < sig.size(); ++s)
    e.signals[s].error_at_start = restarts ? early_sum[s] / static_cast<double>(restarts) : NAN;
  std::vector<double> h;
  for (const auto& c : e.curve) h.push_back(c.horizon_s);
  if (!h.empty()) {
    std::sort(h.begin(), h.end());
    e.median_horizon_s = h.size() % 2 ? h[h.size() / 2] : 0.5 * (h[h.size() / 2 - 1] + h[h.size() / 2]);
  }
  return e;
}

nlohmann::json to_json(const EngineOpenLoop& e) {
  nlohmann::json j;
  j["backend"] = e.backend;
  j["engine"] = e.engine;
  j["dir"] = e.dir.string();
  j["horizon_s"] = e.horizon_s;
  j["median_horizon_s"] = e.median_horizon_s;
  nlohmann::json sig = nlohmann::json::array();
  for (const auto& s : e.signals)
    sig.push_back({{"signal", s.signal},
                   {"unit", s.unit},
                   {"rms", s.rms},
                   {"max_abs", s.max_abs},
                   {"t_max_s", s.t_max_s},
                   {"tolerance", s.tolerance},
                   {"noise_sigma", s.noise},
                   {"horizon_s", s.horizon_s},
                   {"early_error", s.error_at_start}});
  j["signals"] = sig;
  nlohmann::json curve = nlohmann::json::array();
  for (const auto& c : e.curve)
    curve.push_back({{"t_start_s", c.t_start_s},
                     {"horizon_s", c.horizon_s},
                     {"capped", c.capped},
                     {"first_signal", c.first_signal}});
  j["curve"] = curve;
  if (!e.failure.empty()) j["failure"] = e.failure;
  return j;
}

}  // namespace zmpctl::replay
