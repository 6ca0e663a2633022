// zmpctl replay RUN_DIR --mode controller|open-loop [--backends ode,...] [--set K=V] [--out DIR]:
// a recorded run (the robot's, or the emulator's standing in for it) played back through the
// controller alone or through the simulators (core/replay). Outputs like compare: the replayed
// runs in their own folders, comparison.json and report.md.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "gnuplot.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/host/runner.hpp"
#include "zmpctl/replay/closed_loop.hpp"
#include "zmpctl/replay/controller_replay.hpp"
#include "zmpctl/replay/open_loop.hpp"
#include "zmpctl/replay/recorded_run.hpp"

namespace zmpctl::app {

namespace {

struct ReplayOptions {
  std::string run_dir;
  std::vector<std::string> backends;
  std::string mode = "controller";
  std::vector<std::string> set;
  std::string out;
  double restart_every_s = 0.5;
  double max_horizon_s = 2.0;
  double tolerance_factor = 1.0;
  double contact_settle_s = 0.01;
};

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string controller_report(const replay::RecordedRun& run, const replay::ControllerReplayResult& r,
                              const ReplayOptions& o) {
  std::string md = "# Controller replay of " + run.dir.string() + "\n\n";
  md += "The recorded sensor frames (frames.csv, " + std::to_string(r.ticks_recorded) +
        " ticks) through the controller alone — estimator, phases, laws, actuator limits; no simulator";
  if (!o.set.empty()) {
    md += ", with";
    for (const auto& s : o.set) md += " `--set " + s + "`";
  }
  md += ".\n\n";
  if (r.exact) {
    md += "**Exact**: every command of the " + std::to_string(r.ticks_compared) +
          " ticks is bit for bit the recorded one.\n";
    return md;
  }
  md += "**Differs** in " + std::to_string(r.ticks_differing) + " of " + std::to_string(r.ticks_compared) +
        " ticks compared (recorded " + std::to_string(r.ticks_recorded) + ", replayed " +
        std::to_string(r.ticks_replayed) + ")";
  if (r.first_difference_tick >= 0)
    md += "; first at tick " + std::to_string(r.first_difference_tick) +
          " (t = " + fmt("%.4f", r.first_difference_t_s) + " s)";
  md += ".\n\n| joint | ticks differing | max abs diff, N·m | at t, s | RMS diff, N·m |\n|---|---:|---:|---:|---:|\n";
  for (const auto& d : r.joints)
    md += "| " + d.joint + " | " + std::to_string(d.ticks_differing) + " | " + fmt("%.6g", d.max_abs_nm) + " | " +
          fmt("%.4f", d.t_at_max_s) + " | " + fmt("%.6g", d.rms_nm) + " |\n";
  if (!r.replay_stop.empty()) md += "\nThe replayed run stopped: " + r.replay_stop + "\n";
  return md;
}

std::string open_loop_report(const replay::RecordedRun& run, const std::vector<replay::EngineOpenLoop>& engines,
                             const ReplayOptions& o) {
  std::string md = "# Open-loop replay of " + run.dir.string() + "\n\n";
  md +=
      "Each simulator starts from the recorded posture and joint rates and is driven by the recorded torques, tick by "
      "tick; its predicted sensors against the recorded ones. Tolerance: " +
      fmt("%g", o.tolerance_factor) +
      " × the larger of the signal's floor (the recorded run has no physics step) and 4σ of the recording's own noise "
      "(σ from its frame-to-frame differences); a restart's forces are compared from " +
      fmt("%g", o.contact_settle_s * 1e3) +
      " ms after it (an engine's contacts settle after a reset). Horizon: how long the prediction stays "
      "within tolerance.\n\n";
  for (const auto& e : engines) {
    md += "## " + e.backend + " (" + e.engine + ")\n\n";
    if (!e.failure.empty()) {
      md += "Failed: " + e.failure + "\n\n";
      continue;
    }
    md += "Predicted from t = 0: horizon **" + fmt("%.3f", e.horizon_s) + " s**.\n\n";
    md +=
        "| signal | RMS | max | at t, s | noise σ | tolerance | horizon, s | mean error, first 20 ms of each restart "
        "|\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& s : e.signals)
      md += "| " + s.signal + " (" + s.unit + ") | " + fmt("%.4g", s.rms) + " | " + fmt("%.4g", s.max_abs) + " | " +
            fmt("%.3f", s.t_max_s) + " | " + fmt("%.3g", s.noise) + " | " + fmt("%.3g", s.tolerance) + " | " +
            fmt("%.3f", s.horizon_s) + " | " + fmt("%.4g", s.error_at_start) + " |\n";
    md += "\nPrediction-error curve (restart every " + fmt("%g", o.restart_every_s) + " s, followed at most " +
          fmt("%g", o.max_horizon_s) + " s): median horizon **" + fmt("%.3f", e.median_horizon_s) + " s**.\n\n";
    md += "| start, s | horizon, s | first signal out |\n|---:|---:|---|\n";
    for (const auto& c : e.curve)
      md += "| " + fmt("%.2f", c.t_start_s) + " | " + fmt("%.3f", c.horizon_s) + (c.capped ? " (capped)" : "") + " | " +
            (c.first_signal.empty() ? "—" : c.first_signal) + " |\n";
    md += "\n";
  }
  return md;
}

/// horizon.png: the prediction-error curve of every engine; <signal>.png: recorded against predicted.
void open_loop_figures(const std::filesystem::path& out, const replay::RecordedRun& run,
                       const std::vector<replay::EngineOpenLoop>& engines) {
  const auto gp = find_gnuplot();
  if (gp.empty()) return;
  std::string script = "set terminal pngcairo size 900,500\nset datafile separator ','\nset key autotitle columnhead\n";
  script += "set output " + gnuplot_string((out / "horizon.png").string()) + "\n";
  script += "set xlabel 'restart time, s'\nset ylabel 'prediction horizon, s'\nset grid\n";
  std::string plot;
  for (const auto& e : engines) {
    if (!e.failure.empty()) continue;
    plot += std::string(plot.empty() ? "plot " : ", ") + gnuplot_string((e.dir / "curve.csv").string()) +
            " using 1:2 with linespoints title " + gnuplot_string(e.backend);
  }
  if (plot.empty()) return;
  script += plot + "\n";
  for (const std::string& sig :
       std::vector<std::string>{"q." + run.scenario.robot.joints()[0].name, "cop", "force_total"}) {
    script += "set output " + gnuplot_string((out / (sig + ".png")).string()) + "\n";
    script += "set xlabel 't, s'\nset ylabel " + gnuplot_string(sig) + "\n";
    script += "plot " + gnuplot_string((run.dir / "log.csv").string()) + " using (column(" + gnuplot_string("t") +
              ")):(column(" + gnuplot_string(sig) + ")) with lines title " + gnuplot_string("recorded");
    for (const auto& e : engines)
      if (e.failure.empty())
        script += ", " + gnuplot_string((e.dir / "log.csv").string()) + " using (column(" + gnuplot_string("t") +
                  ")):(column(" + gnuplot_string(sig) + ")) with lines title " +
                  gnuplot_string(e.backend + " predicted");
    script += "\n";
  }
  const auto file = out / "figures.gp";
  write_text(file, script);
  (void)run_gnuplot(gp, file, out / "gnuplot.log");
}

std::string closed_loop_report(const replay::RecordedRun& run, const std::vector<replay::EngineClosedLoop>& engines,
                               const ReplayOptions& o) {
  std::string md = "# Closed-loop replay of " + run.dir.string() + "\n\n";
  md +=
      "The recorded scenario and controller on each simulator, from the recorded initial posture (at rest), "
      "against the recorded run (one more column). Tolerance: " +
      fmt("%g", o.tolerance_factor) +
      " × the larger of the signal's floor and 4σ of the recording's own noise; forces from " +
      fmt("%g", o.contact_settle_s * 1e3) + " ms on (the simulator's contacts settle after its reset).\n\n";
  md += "| signal |";
  for (const auto& e : engines) md += " " + e.backend + " RMS | max | first out of tolerance, s |";
  md += "\n|---|";
  for (std::size_t i = 0; i < engines.size(); ++i) md += "---:|---:|---:|";
  md += "\n";
  if (!engines.empty())
    for (std::size_t s = 0; s < engines[0].signals.size(); ++s) {
      md += "| " + engines[0].signals[s].signal + " (" + engines[0].signals[s].unit + ") |";
      for (const auto& e : engines) {
        const auto& a = e.signals[s];
        md += " " + fmt("%.4g", a.rms) + " | " + fmt("%.4g", a.max_abs) + " | " +
              (a.first_exit_s < 0 ? std::string("never") : fmt("%.3f", a.first_exit_s)) + " |";
      }
      md += "\n";
    }
  md += "\n| phase | recorded, s |";
  for (const auto& e : engines) md += " " + e.backend + ", s |";
  md += "\n|---|---:|";
  for (std::size_t i = 0; i < engines.size(); ++i) md += "---:|";
  md += "\n";
  if (!engines.empty())
    for (std::size_t p = 0; p < engines[0].phases.size(); ++p) {
      const auto& ph = engines[0].phases[p];
      md += "| " + ph.phase + " | " + (ph.recorded_s ? fmt("%.3f", *ph.recorded_s) : std::string("—")) + " |";
      for (const auto& e : engines)
        md += " " +
              (p < e.phases.size() && e.phases[p].simulated_s ? fmt("%.3f", *e.phases[p].simulated_s)
                                                              : std::string("—")) +
              " |";
      md += "\n";
    }
  md += "\nRecorded: " + std::string(run.summary.value("fell", false) ? "fell" : "did not fall") + " (exit " +
        std::to_string(run.summary.value("exit_code", -1)) + ").";
  for (const auto& e : engines)
    md += " " + e.backend + ": " + (e.fell ? "fell" : "did not fall") + " (exit " + std::to_string(e.exit_code) + ")" +
          (e.message.empty() ? "" : ", " + e.message) + ".";
  return md + "\n";
}

int cmd_replay(const ReplayOptions& o) {
  std::unique_ptr<replay::RecordedRun> run;
  try {
    run = std::make_unique<replay::RecordedRun>(replay::load_recorded_run(o.run_dir, o.set));
    if (o.mode == "controller") replay::require_full_rate_frames(*run);
  } catch (const std::exception& e) {
    return report_setup_error(e);
  }
  const std::filesystem::path out =
      o.out.empty() ? std::filesystem::path("out") / ("replay-" + std::filesystem::path(o.run_dir).filename().string())
                    : std::filesystem::path(o.out);
  if (!prepare_output_dir(out, o.out.empty() ? "output directory" : "--out")) return kExitBadInput;
  if (o.mode == "controller") {
    const PluginRegistry registry;
    replay::ControllerReplayResult r;
    try {
      r = replay::replay_controller(*run, registry, out / "controller");
    } catch (const ConfigError& e) {
      return report_setup_error(e);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << '\n';
      return kExitFell;
    }
    nlohmann::json j = replay::to_json(r);
    j["recorded"] = run->dir.string();
    j["set"] = o.set;
    write_text(out / "comparison.json", j.dump(2) + "\n");
    write_text(out / "report.md", controller_report(*run, r, o));
    std::cout << "zmpctl replay --mode controller: " << run->dir.string() << ": "
              << (r.exact
                      ? "exact, " + std::to_string(r.ticks_compared) + " ticks bit for bit"
                      : std::to_string(r.ticks_differing) + " of " + std::to_string(r.ticks_compared) + " ticks differ")
              << '\n';
    for (const auto& d : r.joints)
      if (d.ticks_differing)
        std::cout << "  " << d.joint << ": max |diff| " << fmt("%.6g", d.max_abs_nm)
                  << " N m at t = " << fmt("%.4f", d.t_at_max_s) << " s, RMS " << fmt("%.6g", d.rms_nm) << " N m\n";
    std::cout << "  outputs: " << (out / "report.md").string() << ", " << (out / "comparison.json").string() << ", "
              << (out / "controller").string() << "/\n";
    // Exit 1 when the commands differ, so that a script can use it as a regression test.
    return r.exact ? 0 : 1;
  }
  if (o.mode == "open-loop") {
    const PluginRegistry registry;
    replay::OpenLoopOptions ol;
    ol.restart_every_s = o.restart_every_s;
    ol.max_horizon_s = o.max_horizon_s;
    ol.tolerance_factor = o.tolerance_factor;
    ol.contact_settle_s = o.contact_settle_s;
    std::vector<replay::EngineOpenLoop> engines;
    const std::vector<std::string> backends = o.backends.empty() ? std::vector<std::string>{"ode"} : o.backends;
    try {
      replay::require_full_rate_log(*run);
      for (const auto& b : backends) engines.push_back(replay::replay_open_loop(*run, b, registry, ol, out));
    } catch (const ConfigError& e) {
      return report_setup_error(e);
    } catch (const PluginError& e) {
      return report_setup_error(e);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << '\n';
      return kExitFell;
    }
    nlohmann::json j;
    j["mode"] = "open-loop";
    j["recorded"] = run->dir.string();
    j["set"] = o.set;
    j["restart_every_s"] = o.restart_every_s;
    j["max_horizon_s"] = o.max_horizon_s;
    j["tolerance_factor"] = o.tolerance_factor;
    j["engines"] = nlohmann::json::array();
    for (const auto& e : engines) j["engines"].push_back(replay::to_json(e));
    write_text(out / "comparison.json", j.dump(2) + "\n");
    write_text(out / "report.md", open_loop_report(*run, engines, o));
    open_loop_figures(out, *run, engines);
    std::cout << "zmpctl replay --mode open-loop: " << run->dir.string() << '\n';
    for (const auto& e : engines)
      std::cout << "  " << e.backend << ": horizon from t = 0 " << fmt("%.3f", e.horizon_s)
                << " s, median over restarts " << fmt("%.3f", e.median_horizon_s) << " s\n";
    std::cout << "  outputs: " << (out / "report.md").string() << ", " << (out / "comparison.json").string() << '\n';
    return 0;
  }
  // closed-loop
  const PluginRegistry registry;
  std::vector<replay::EngineClosedLoop> engines;
  const std::vector<std::string> backends = o.backends.empty() ? std::vector<std::string>{"ode"} : o.backends;
  try {
    for (const auto& b : backends)
      engines.push_back(replay::replay_closed_loop(*run, b, registry, o.tolerance_factor, o.contact_settle_s, out));
  } catch (const ConfigError& e) {
    return report_setup_error(e);
  } catch (const PluginError& e) {
    return report_setup_error(e);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kExitFell;
  }
  nlohmann::json j;
  j["mode"] = "closed-loop";
  j["recorded"] = run->dir.string();
  j["set"] = o.set;
  j["engines"] = nlohmann::json::array();
  for (const auto& e : engines) j["engines"].push_back(replay::to_json(e));
  write_text(out / "comparison.json", j.dump(2) + "\n");
  write_text(out / "report.md", closed_loop_report(*run, engines, o));
  std::cout << "zmpctl replay --mode closed-loop: " << run->dir.string() << '\n';
  for (const auto& e : engines) {
    std::cout << "  " << e.backend << ": exit " << e.exit_code;
    for (const auto& a : e.signals)
      if (a.signal == "cop" || a.signal == "phi")
        std::cout << ", " << a.signal << " RMS " << fmt("%.4g", a.rms) << ' ' << a.unit;
    std::cout << '\n';
  }
  std::cout << "  outputs: " << (out / "report.md").string() << ", " << (out / "comparison.json").string() << '\n';
  return 0;
}

}  // namespace

Subcommand add_replay(CLI::App& app) {
  auto opts = std::make_shared<ReplayOptions>();
  auto* sub = app.add_subcommand(
      "replay", "play a recorded run (the robot's) back through the controller alone or through the simulators");
  sub->add_option("run_dir", opts->run_dir, "output directory of `zmpctl run` (a robot run)")->required();
  sub->add_option("--mode", opts->mode, "controller (recorded frames -> controller), open-loop, closed-loop")
      ->check(CLI::IsMember({"controller", "open-loop", "closed-loop"}));
  sub->add_option("--backends", opts->backends, "simulators for open-loop / closed-loop, comma-separated")
      ->delimiter(',');
  sub->add_option("--set", opts->set, "override a value of the recorded scenario: KEY=VALUE")->take_all();
  sub->add_option("--out", opts->out, "output directory (default out/replay-<run dir name>)");
  sub->add_option("--restart-every-s", opts->restart_every_s,
                  "open-loop: restart the prediction every T s (default 0.5)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--max-horizon-s", opts->max_horizon_s,
                  "open-loop: follow each restart at most this long (default 2)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--tolerance-factor", opts->tolerance_factor,
                  "open-loop: tolerance = factor x signal floor (default 1)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--contact-settle-s", opts->contact_settle_s,
                  "open-loop / closed-loop: compare the forces (f.*, force_total, cop) from this long after a "
                  "simulator's reset (default 0.01)")
      ->check(CLI::NonNegativeNumber);
  return {sub, [opts] { return cmd_replay(*opts); }};
}

}  // namespace zmpctl::app
