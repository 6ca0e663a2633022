// zmpctl: compose a ZMP-feedback controller from JSON plugins and run it on a backend.
#include <CLI/CLI.hpp>

#include <csignal>
#include <iostream>

#include "commands.hpp"
#include "zmpctl/runner.hpp"

namespace {
extern "C" void on_signal(int) { zmpctl::Runner::stop_flag().store(true); }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"zmpctl — biped balance by ZMP (CoP) feedback, composed from JSON plugins"};
  app.require_subcommand(1);
  zmpctl::app::RunOptions run_opts, validate_opts;
  bool plugins_json = false;

  auto* run = app.add_subcommand("run", "run a scenario; writes log.csv, summary.json, config.resolved.json");
  run->add_option("config", run_opts.config, "scenario file (configs/scenarios/*.json)")->required();
  run->add_option("--backend", run_opts.backend, "pick another parameter block of backends.<name>");
  run->add_option("--set", run_opts.set, "override a value: KEY=VALUE, e.g. environment.slope_rad=0.2")->take_all();
  run->add_option("--out", run_opts.out, "output directory (default out/<scenario name>)");

  auto* validate = app.add_subcommand("validate", "check a scenario and report every error at once");
  validate->add_option("config", validate_opts.config, "scenario file")->required();
  validate->add_option("--backend", validate_opts.backend, "check with this backend block");
  validate->add_option("--set", validate_opts.set, "override a value: KEY=VALUE")->take_all();

  auto* plugins = app.add_subcommand("plugins", "list every plugin found, with kind, version and parameters");
  plugins->add_flag("--json", plugins_json, "print as JSON");

  std::vector<std::string> plot_runs;
  std::string plot_out, plot_title;
  auto* plot = app.add_subcommand("plot", "draw the paper's figures (CoP, CoM x, phi vs time) from runs, overlaid");
  plot->add_option("runs", plot_runs, "output directories of `zmpctl run`")->required();
  plot->add_option("--out", plot_out, "directory for cop.png, com_x.png, phi.png (default: the first run's)");
  plot->add_option("--title", plot_title, "figure title prefix");

  zmpctl::app::RunOptions describe_opts;
  auto* describe = app.add_subcommand("describe", "load a scenario on a backend and reset it, without running; print the backend and its model as built (JSON)");
  describe->add_option("config", describe_opts.config, "scenario file")->required();
  describe->add_option("--backend", describe_opts.backend, "pick another parameter block of backends.<name>");
  describe->add_option("--set", describe_opts.set, "override a value: KEY=VALUE")->take_all();

  zmpctl::app::CompareOptions cmp;
  auto* compare = app.add_subcommand(
      "compare", "run a scenario on several backends (child processes), each also at half its physics step, and report where and how much they differ");
  compare->add_option("config", cmp.config, "scenario file")->required();
  compare->add_option("--backends", cmp.backends, "backends to compare, comma-separated, e.g. ode,simbody")
      ->required()
      ->delimiter(',');
  compare->add_option("--set", cmp.set, "override a value on every backend: KEY=VALUE")->take_all();
  compare->add_option("--out", cmp.out, "output directory (default out/compare-<scenario name>)");
  compare->add_option("--reference", cmp.reference, "external reference time series (CSV with a t column), one more column in every table");
  compare->add_option("--reference-map", cmp.reference_map,
                      "reference columns to signals, COL=SIGNAL,COL=- (ignore); default: log names and MODEL.md names (P, phi, thRA, FRO, ...)");
  compare->add_option("--fail-above", cmp.fail_above, "exit 1 if any normalised RMS difference exceeds X")
      ->check(CLI::NonNegativeNumber);
  compare->add_flag("--no-self-check", cmp.no_self_check, "do not run each simulator again at half its physics step");
  compare->add_option("--band-factor", cmp.band_factor, "k of the tolerance band max(floor, k*self-error A, k*self-error B) (default 4)")
      ->check(CLI::PositiveNumber);
  compare->add_option("--jobs", cmp.jobs, "child processes at a time (default: one per core)")->check(CLI::PositiveNumber);

  zmpctl::app::AnalyzeCliOptions an;
  auto* analyze = app.add_subcommand("analyze", "linearise each phase's closed loop: poles, stability conditions, margins, root locus, step response; optional gain design");
  analyze->add_option("config", an.config, "scenario file")->required();
  analyze->add_option("--phase", an.phase, "analyse only this phase");
  analyze->add_option("--set", an.set, "override a value: KEY=VALUE")->take_all();
  analyze->add_option("--out", an.out, "output directory (default out/analyze-<scenario name>)");
  analyze->add_option("--design", an.design, "gain design for each phase's balance law: poles=P1,P2,P3 (1/s) or lqr");
  analyze->add_option("--q", an.q, "LQR state weights on [theta or phi, its rate, tau_f], e.g. 100,1,1");
  analyze->add_option("--r", an.r, "LQR input weight, e.g. 1");

  zmpctl::app::EmulateOptions emu;
  emu.emulator.listen.clear();
  double delay_ms = 0.0, jitter_ms = 0.0, command_timeout_ms = emu.emulator.command_timeout_s * 1e3;
  auto* emulate = app.add_subcommand("emulate", "play the robot's I/O computer over UDP, backed by a simulator");
  emulate->add_option("config", emu.config, "scenario file")->required();
  emulate->add_option("--listen", emu.emulator.listen, "HOST:PORT to listen on (default: backends.robot.address; port 0: any)");
  emulate->add_option("--backend", emu.backend, "the simulator (default: the scenario's backend, e.g. ode)");
  emulate->add_option("--set", emu.set, "override a value: KEY=VALUE")->take_all();
  emulate->add_option("--drop", emu.emulator.drop, "probability that a sensor frame is lost, e.g. 0.05");
  emulate->add_option("--delay-ms", delay_ms, "delay of every sensor frame in ms");
  emulate->add_option("--jitter-ms", jitter_ms, "plus a uniform delay in [-J, +J] ms (frames may reorder)");
  emulate->add_option("--corrupt", emu.emulator.corrupt, "probability that a bit of a sensor frame is flipped");
  emulate->add_option("--duplicate", emu.emulator.duplicate, "probability that a sensor frame is sent twice");
  emulate->add_option("--die-after-s", emu.emulator.die_after_s, "the I/O computer dies at this robot time in s");
  emulate->add_option("--seed", emu.emulator.seed, "seed of the fault draws (same seed: same frames hit)");
  emulate->add_option("--encoder-counts", emu.emulator.encoder_counts_per_rev, "encoder counts per revolution (0: no quantisation)");
  emulate->add_option("--cell-noise-n", emu.emulator.cell_noise_n, "load-cell noise sigma in N");
  emulate->add_option("--dead-cell", emu.emulator.dead_cells, "a load cell that reads raw 0 (repeatable)");
  emulate->add_option("--command-timeout-ms", command_timeout_ms, "no valid command this long: zero torque");
  emulate->add_option("--rt-priority", emu.emulator.realtime_priority, "SCHED_FIFO priority when permitted (0: normal scheduling)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : zmpctl::kExitBadInput;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (*run) return zmpctl::app::cmd_run(run_opts);
  if (*validate) return zmpctl::app::cmd_validate(validate_opts);
  if (*plugins) return zmpctl::app::cmd_plugins(plugins_json);
  if (*describe) return zmpctl::app::cmd_describe(describe_opts);
  if (*compare) return zmpctl::app::cmd_compare(cmp);
  if (*analyze) return zmpctl::app::cmd_analyze(an);
  if (*emulate) {
    emu.emulator.delay_s = delay_ms * 1e-3;
    emu.emulator.jitter_s = jitter_ms * 1e-3;
    emu.emulator.command_timeout_s = command_timeout_ms * 1e-3;
    // Given but not > 0: let the option check report it (negative means "never" only by default).
    if (emulate->count("--die-after-s") > 0 && !(emu.emulator.die_after_s > 0.0)) emu.emulator.die_after_s = 0.0;
    return zmpctl::app::cmd_emulate(emu);
  }
  if (*plot) return zmpctl::app::cmd_plot(plot_runs, plot_out, plot_title);
  return zmpctl::kExitBadInput;
}
