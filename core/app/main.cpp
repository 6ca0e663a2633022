// zmpctl: compose a ZMP-feedback controller from JSON plugins and run it on a backend.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "zmpctl/host/provenance.hpp"
#include "zmpctl/host/runner.hpp"

namespace {
extern "C" void on_signal(int) { zmpctl::Runner::stop_flag().store(true); }
}  // namespace

int main(int argc, char** argv) {
  zmpctl::set_command_line(argc, argv);  // the provenance of every output (host/provenance.hpp)
  CLI::App app{"zmpctl — biped balance by ZMP (CoP) feedback, composed from JSON plugins"};
  app.require_subcommand(1);
  zmpctl::app::RunOptions run_opts, validate_opts;
  bool plugins_json = false;

  auto* run = app.add_subcommand("run", "run a scenario; writes log.csv, summary.json, config.resolved.json");
  run->add_option("config", run_opts.config, "scenario file (configs/scenarios/*.json)")->required();
  run->add_option("--backend", run_opts.backend, "pick another parameter block of backends.<name>");
  run->add_option("--set", run_opts.set, "override a value: KEY=VALUE, e.g. environment.slope_rad=0.2")->take_all();
  run->add_option("--out", run_opts.out, "output directory (default out/<scenario name>)");
  run->add_option("--log-format", run_opts.log_format,
                  "csv (log.csv, the default) or mcap (log.mcap beside log.csv; docs/logs.md): run.log_format");

  auto* validate = app.add_subcommand("validate", "check a scenario and report every error at once");
  validate->add_option("config", validate_opts.config, "scenario file")->required();
  validate->add_option("--backend", validate_opts.backend, "check with this backend block");
  validate->add_option("--set", validate_opts.set, "override a value: KEY=VALUE")->take_all();

  auto* plugins = app.add_subcommand("plugins", "list every plugin found, with kind, version and parameters");
  plugins->add_flag("--json", plugins_json, "print as JSON");
  std::string schemas_dir;
  plugins->add_option("--schemas", schemas_dir, "write each plugin's parameter schema to DIR/<name>.schema.json");

  std::vector<std::string> plot_runs;
  std::string plot_out, plot_title;
  auto* plot = app.add_subcommand("plot", "draw the paper's figures (CoP, CoM x, phi vs time) from runs, overlaid");
  plot->add_option("runs", plot_runs, "output directories of `zmpctl run`")->required();
  plot->add_option("--out", plot_out, "directory for cop.png, com_x.png, phi.png (default: the first run's)");
  plot->add_option("--title", plot_title, "figure title prefix");

  zmpctl::app::RunOptions describe_opts;
  auto* describe = app.add_subcommand(
      "describe",
      "load a scenario on a backend and reset it, without running; print the backend and its model as built (JSON)");
  describe->add_option("config", describe_opts.config, "scenario file")->required();
  describe->add_option("--backend", describe_opts.backend, "pick another parameter block of backends.<name>");
  describe->add_option("--set", describe_opts.set, "override a value: KEY=VALUE")->take_all();

  zmpctl::app::CompareOptions cmp;
  auto* compare = app.add_subcommand("compare",
                                     "run a scenario on several backends (child processes), each also at half its "
                                     "physics step, and report where and how much they differ");
  compare->add_option("config", cmp.config, "scenario file")->required();
  compare->add_option("--backends", cmp.backends, "backends to compare, comma-separated, e.g. ode,simbody")
      ->required()
      ->delimiter(',');
  compare->add_option("--set", cmp.set, "override a value on every backend: KEY=VALUE")->take_all();
  compare->add_option("--out", cmp.out, "output directory (default out/compare-<scenario name>)");
  compare->add_option("--reference", cmp.reference,
                      "external reference time series (CSV with a t column), one more column in every table");
  compare->add_option("--reference-map", cmp.reference_map,
                      "reference columns to signals, COL=SIGNAL,COL=- (ignore); default: log names and docs/model.md "
                      "§3.3 names (P, phi, thRA, FRO, ...)");
  compare->add_option("--fail-above", cmp.fail_above, "exit 1 if any normalised RMS difference exceeds X")
      ->check(CLI::NonNegativeNumber);
  compare->add_flag("--no-self-check", cmp.no_self_check, "do not run each simulator again at half its physics step");
  compare
      ->add_option("--band-factor", cmp.band_factor,
                   "k of the tolerance band max(floor, k*self-error A, k*self-error B) (default 4)")
      ->check(CLI::PositiveNumber);
  compare->add_option("--jobs", cmp.jobs, "child processes at a time (default: one per core)")
      ->check(CLI::PositiveNumber);

  zmpctl::app::AnalyzeCliOptions an;
  auto* analyze = app.add_subcommand("analyze",
                                     "linearise each phase's closed loop: poles, stability conditions, margins, root "
                                     "locus, step response; optional gain design");
  analyze->add_option("config", an.config, "scenario file")->required();
  analyze->add_option("--phase", an.phase, "analyse only this phase");
  analyze->add_option("--set", an.set, "override a value: KEY=VALUE")->take_all();
  analyze->add_option("--out", an.out, "output directory (default out/analyze-<scenario name>)");
  analyze->add_option("--design", an.design, "gain design for each phase's balance law: poles=P1,P2,P3 (1/s) or lqr");
  analyze->add_option("--q", an.q, "LQR state weights on [theta or phi, its rate, tau_f], e.g. 100,1,1");
  analyze->add_option("--r", an.r, "LQR input weight, e.g. 1");
  analyze->add_option("--from", an.from, "a zmpctl run output directory: linearise the holds at its recorded entries");

  zmpctl::app::ViewOptions view_opts;
  auto* view = app.add_subcommand("view",
                                  "write one self-contained HTML page (no network needed) to see runs (overlaid) or a "
                                  "comparison: the robot animated, synchronised plots");
  view->add_option("dirs", view_opts.dirs, "output directories of `zmpctl run` (overlaid), or one of `zmpctl compare`")
      ->required();
  view->add_option("--out", view_opts.out, "the page to write (default DIR/view.html for one directory)");
  view->add_flag("--open", view_opts.open, "open the page in a browser (xdg-open)");
  zmpctl::sweep::Options sw;
  auto* sweep = app.add_subcommand("sweep",
                                   "run a scenario over a grid of --set values and random perturbations, on several "
                                   "backends, N child processes at a time; results.csv, sweep.json, report.md");
  sweep->add_option("spec", sw.spec, "sweep spec (configs/sweeps/*.json)")->required();
  sweep->add_option("--jobs", sw.jobs, "runs at a time (default: one per core)")->check(CLI::PositiveNumber);
  sweep->add_option("--out", sw.out, "output directory (default out/sweep-<spec name>)");
  sweep->add_flag("--resume", sw.resume, "go on with the sweep in --out: skip the runs already in results.csv");
  sweep->add_flag("--keep-runs", sw.keep_runs, "keep every run's folder under runs/ (default: only the failed ones)");
  sweep->add_option("--set", sw.set, "override a value in every run: KEY=VALUE")->take_all();
  std::string shard;
  sweep->add_option("--shard", shard,
                    "run only shard i of N (0 <= i < N: the runs whose index is i mod N); merge with sweep-merge");
  sweep->add_option("--log-format", sw.log_format, "every run's --log-format (mcap: kept runs have log.mcap)");
  std::vector<std::string> merge_dirs;
  std::string merge_out;
  auto* merge = app.add_subcommand(
      "sweep-merge",
      "merge the folders of `zmpctl sweep --shard i/N` (i = 0..N-1) into one results.csv, sweep.json, "
      "report.md, as one unsharded sweep writes them");
  merge->add_option("dirs", merge_dirs, "the shards' --out folders")->required();
  merge->add_option("--out", merge_out, "output directory of the merged sweep")->required();
  zmpctl::app::ConvertOptions conv;
  auto* convert = app.add_subcommand("convert", "convert a run's log: log.csv to log.mcap, or log.mcap to log.csv");
  convert->add_option("run", conv.dir, "output directory of `zmpctl run`")->required();
  convert->add_option("--to", conv.to, "mcap or csv")->required();
  convert->add_option("--out", conv.out, "the file to write (default RUN/log.mcap or RUN/log.csv; never overwritten)");

  // Defined beside the emulator (sims/robot/emulator/cmd_emulate.cpp), linked into this executable.
  const zmpctl::app::Subcommand emulate = zmpctl::app::add_emulate(app);
  const zmpctl::app::Subcommand replay = zmpctl::app::add_replay(app);

  // An unknown command is named (CLI11 would only say that an argument was not expected).
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> names;
    for (const auto* sub : app.get_subcommands([](const CLI::App*) { return true; })) names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      const std::string near = zmpctl::did_you_mean(argv[1], names);
      std::cerr << "error: unknown command \"" << argv[1] << "\"; expected one of " << list
                << (near.empty() ? std::string("; see zmpctl --help") : "; did you mean \"" + near + "\"?") << '\n';
      return zmpctl::kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : zmpctl::kExitBadInput;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  auto dispatch = [&]() -> int {
    if (*run) return zmpctl::app::cmd_run(run_opts);
    if (*validate) return zmpctl::app::cmd_validate(validate_opts);
    if (*plugins) return zmpctl::app::cmd_plugins(plugins_json, schemas_dir);
    if (*describe) return zmpctl::app::cmd_describe(describe_opts);
    if (*compare) return zmpctl::app::cmd_compare(cmp);
    if (*sweep) {
      if (!shard.empty()) zmpctl::sweep::parse_shard(shard, sw);
      return zmpctl::app::cmd_sweep(sw);
    }
    if (*merge) return zmpctl::app::cmd_sweep_merge(merge_dirs, merge_out);
    if (*convert) return zmpctl::app::cmd_convert(conv);
    if (*analyze) return zmpctl::app::cmd_analyze(an);
    if (*emulate.cli) return emulate.run();
    if (*view) return zmpctl::app::cmd_view(view_opts);
    if (*replay.cli) return replay.run();
    if (*plot) return zmpctl::app::cmd_plot(plot_runs, plot_out, plot_title);
    return zmpctl::kExitBadInput;
  };
  // Every command turns its failures into a message and an exit code; this is the last line
  // of defence, so that no exception ever ends the process with a raw abort.
  try {
    return dispatch();
  } catch (const zmpctl::ConfigError& e) {
    return zmpctl::app::report_setup_error(e);
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "error: " << e.path1().string() << ": " << e.code().message() << '\n';
    return zmpctl::kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory\n";
    return zmpctl::app::kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << " (a bug in zmpctl; please report it with the command line)\n";
    return zmpctl::app::kExitInternal;
  } catch (...) {
    std::cerr << "internal error: unknown exception (a bug in zmpctl; please report it with the command line)\n";
    return zmpctl::app::kExitInternal;
  }
}
