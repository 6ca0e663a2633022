#pragma once
/// @file Running the runs of a sweep: each one a child process of the ordinary `zmpctl run`, at most
/// N at a time, each killed beyond the per-run wall-time limit. Non-blocking (poll()), so that the
/// same pool serves `zmpctl sweep --jobs N` and every rank of `zmpctl-sweep-mpi`.
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "zmpctl/sweep/expand.hpp"
#include "zmpctl/sweep/metrics.hpp"

namespace zmpctl::sweep {

/// What every run of one sweep shares.
struct RunContext {
  std::filesystem::path zmpctl;  ///< the zmpctl executable the runs are started with
  std::string scenario;          ///< the scenario file
  std::filesystem::path out;     ///< the sweep's output directory (runs go to out/runs/<id>)
  double wall_time_s = 600.0;
  bool keep_runs = false;
  std::string log_format;           ///< "" or "mcap": --log-format of each run (kept runs keep log.mcap)
  std::vector<std::string> joints;  ///< for the metric columns
  std::vector<MetricSpec> metrics;  ///< the spec's extra metrics
};

/// One finished run: its row of results.csv (without the wall-time columns) and its outcome.
struct RunRecord {
  std::size_t index = 0;
  std::string id;
  RunOutcome outcome;
  std::vector<std::string> metrics;  ///< metric_cells()
  double loop_wall_s = -1.0;         ///< the run's own wall time of its control loop (summary.json), < 0 if none
};

class Pool {
 public:
  Pool(const RunContext& context, std::size_t slots);
  ~Pool();
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;

  bool full() const noexcept { return running_.size() >= slots_; }
  std::size_t running() const noexcept { return running_.size(); }
  /// Start @p run (the pool must not be full). A run that cannot be started is finished at once.
  void start(const RunPoint& run);
  /// Reap the runs that ended and kill those beyond the wall-time limit; never blocks.
  std::vector<RunRecord> poll();
  /// Stop every running child (SIGTERM, SIGKILL after 2 s) and reap them; their results are lost.
  void stop_all();

 private:
  struct Child {
    std::size_t index;
    std::string id;
    std::chrono::steady_clock::time_point start;
    bool killed = false;
  };
  RunRecord finish(const Child& c, RunOutcome outcome);
  const RunContext& ctx_;
  std::size_t slots_;
  std::map<pid_t, Child> running_;
  std::vector<RunRecord> not_started_;
};

}  // namespace zmpctl::sweep
