#pragma once
// The zmpctl subcommands. Each returns the process exit code (0 ok, 1 fell/fault, 2 bad input,
// 3 internal error, 4 ran to its end but did not meet the scenario's success checks, 130 stopped
// by SIGINT/SIGTERM; docs/exit_codes.md).
#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "zmpctl/sweep/sweep.hpp"

namespace zmpctl::app {

/// An exception no command expected: a bug, reported as such (main.cpp).
constexpr int kExitInternal = 3;

/// Make @p dir usable as an output directory (created if missing). On failure prints
/// "error: OPTION DIR: why; hint" and returns false; the caller exits 2 (bad input).
bool prepare_output_dir(const std::filesystem::path& dir, const std::string& option);
/// Write @p text to @p path through a temporary file renamed over it: a reader (or a kill) never
/// sees half a report. Throws std::runtime_error naming the file.
void write_text(const std::filesystem::path& path, const std::string& text);

/// Whether the run in @p dir finished writing its outputs: its summary.json exists and does not
/// say "complete": false (a run killed part way leaves none, or the one written at its start).
struct RunCompleteness {
  bool complete = false;
  std::string why;  ///< when not complete, or when stopped by a signal: what happened, for the user
};
RunCompleteness run_completeness(const std::filesystem::path& dir);

struct RunOptions {
  std::string config;
  std::string backend;
  std::vector<std::string> set;
  std::string out;
  std::string log_format;  ///< --log-format: "" (the scenario's run.log_format), csv or mcap
};

struct CompareOptions {
  std::string config;
  std::vector<std::string> backends;  ///< --backends ode,simbody
  std::vector<std::string> set;
  std::string out;
  std::string reference;      ///< external reference CSV ("" none)
  std::string reference_map;  ///< "COL=SIGNAL,COL=-,…"
  double fail_above = -1.0;   ///< < 0: not given
  bool no_self_check = false;
  double band_factor = 4.0;
  std::size_t jobs = 0;  ///< 0: min(runs, cores)
};

int cmd_run(const RunOptions& options);
/// Load + reset without running; print the backend and its model as built (JSON).
int cmd_describe(const RunOptions& options);
/// Run a scenario on several backends (child processes) and compare them.
int cmd_compare(const CompareOptions& options);

/// A subcommand defined outside core/app: its CLI11 node and what runs it once parsed.
struct Subcommand {
  CLI::App* cli = nullptr;
  std::function<int()> run;
};

/// `zmpctl emulate CONFIG --listen HOST:PORT [faults]`: plays the robot's I/O computer until
/// SIGINT/SIGTERM or --die-after-s; exit 0, 2 on bad input (sims/robot/emulator/cmd_emulate.cpp).
Subcommand add_emulate(CLI::App& app);
/// `zmpctl replay RUN_DIR --mode M`: a recorded run back through the controller or the simulators (cmd_replay.cpp).
Subcommand add_replay(CLI::App& app);

int cmd_validate(const RunOptions& options);

struct AnalyzeCliOptions {
  std::string config;
  std::string phase;
  std::vector<std::string> set;
  std::string out;
  std::string design;  ///< "poles=..." or "lqr"
  std::string q, r;    ///< LQR weights
  std::string from;    ///< --from RUN_DIR: operating points of the phases entered from a motion
};
/// Linear analysis of each phase, figures, optional gain design (0 ok, 1 design fails its checks, 2 bad input).
int cmd_analyze(const AnalyzeCliOptions& options);
int cmd_plugins(bool json, const std::string& schemas_dir);
int cmd_plot(const std::vector<std::string>& runs, const std::string& out_dir, const std::string& title);

struct ViewOptions {
  std::vector<std::string> dirs;  ///< run directories (overlaid) or one compare directory
  std::string out;                ///< "" = DIR/view.html for one directory
  bool open = false;              ///< start a browser on the page (xdg-open)
};
/// `zmpctl view DIR... [--out FILE.html] [--open]`: the self-contained HTML viewer (core/view).
int cmd_view(const ViewOptions& options);
/// Many runs over a grid and random perturbations, child processes (0 all ran, 1 some failed, 2 bad spec, 130 stopped).
int cmd_sweep(const sweep::Options& options);
int cmd_sweep_merge(const std::vector<std::string>& dirs, const std::string& out);

struct ConvertOptions {
  std::string dir;  ///< the run's output directory
  std::string to;   ///< "mcap" or "csv"
  std::string out;  ///< "" : RUN/log.mcap or RUN/log.csv
};
int cmd_convert(const ConvertOptions& options);

/// Print set-up errors (ConfigError / PluginError / others) and return 2.
int report_setup_error(const std::exception& e);

}  // namespace zmpctl::app
