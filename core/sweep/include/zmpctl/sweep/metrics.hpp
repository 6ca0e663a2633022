#pragma once
/// @file What one run of a sweep measured: its outcome (exit code, signal, wall-time kill) and the
/// metrics read back from its summary.json and log.csv. Every value is a CSV cell; a metric that a
/// run cannot give (no log, a fall before the phase) is "nan".
#include <filesystem>
#include <string>
#include <vector>

#include "zmpctl/sweep/spec.hpp"

namespace zmpctl::sweep {

/// How the child process of one run ended.
struct RunOutcome {
  bool started = false;
  bool exited = false;     ///< exited normally (else killed by a signal)
  int code = -1;           ///< exit code if exited
  int signal = 0;          ///< the signal if killed
  bool timed_out = false;  ///< killed by the sweep beyond limits.wall_time_s
  double wall_s = 0.0;     ///< wall time of the process, as the sweep measured it
  std::string error;       ///< first error line of the run's output (or why it was not started)
  /// ok, fell (exit code 1: a fall, or a runaway / backend fault, which the `fell` metric tells
  /// apart), unmet (ran to its end, failed a success check), bad_input, internal, stopped,
  /// crashed (killed by a signal), timeout, not_started, exit_<n>.
  std::string status() const;
  /// The exit code, or 128 + signal when killed (as a shell reports it).
  int exit_code() const;
  /// Not a result of the physics: a crash, a wall-time kill, bad input, an internal error.
  bool failed() const;
};

/// The first line of @p log that reports an error ("error: …", "internal error: …"), else the
/// last non-empty line; "" if the file is empty or missing. At most 300 characters.
std::string first_error_line(const std::filesystem::path& log);

/// Column names of the metrics, in the order metric_cells() gives them. @p joints: the robot's
/// joint names (a peak |τ| column each).
std::vector<std::string> metric_columns(const std::vector<std::string>& joints, const std::vector<MetricSpec>& extra);

/// The metric cells of the run in @p dir (summary.json, log.csv, config.resolved.json), in the order
/// of metric_columns(). Never throws: what cannot be read is "nan".
std::vector<std::string> metric_cells(const std::filesystem::path& dir, const std::vector<std::string>& joints,
                                      const std::vector<MetricSpec>& extra);

/// The wall_time_s of the run's summary.json (its control loop), or -1.
double summary_wall_time(const std::filesystem::path& dir);

/// Number formatting of every metric cell: shortest form that reads back the same double, "nan".
std::string format_number(double x);

}  // namespace zmpctl::sweep
