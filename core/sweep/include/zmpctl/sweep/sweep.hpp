#pragma once
/// @file One sweep from start to end, whoever executes its runs (`zmpctl sweep --jobs N`, or the
/// ranks of `zmpctl-sweep-mpi`): load and expand the spec, check every run before any starts,
/// resume from DIR/results.csv (every run id there is done, except runs that could not be started), append each
/// finished run's row at once (one write(2) per row, so a killed master loses only the runs in flight), and at the end
/// write results.csv sorted by run index, sweep.json, the figures and report.md.
#include <chrono>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "zmpctl/sweep/expand.hpp"
#include "zmpctl/sweep/pool.hpp"
#include "zmpctl/sweep/spec.hpp"

namespace zmpctl::sweep {

struct Options {
  std::string spec;
  std::size_t jobs = 0;  ///< 0: one per core
  std::string out;       ///< "" : out/sweep-<spec name>
  bool resume = false;
  bool keep_runs = false;
  std::vector<std::string> set;
  std::string executor = "jobs";  ///< how the runs are executed, for sweep.json ("jobs", "mpi")
  std::string log_format;         ///< --log-format of every run ("" the scenario's; mcap: kept runs have log.mcap)
  /// --shard i/N: only the runs whose index is i modulo N (0 ≤ i < N); count 0: all of them.
  std::size_t shard_index = 0, shard_count = 0;
};

/// Parse "i/N" (0 ≤ i < N) into @p o's shard fields; throws ConfigError naming --shard.
void parse_shard(const std::string& text, Options& o);

/// `zmpctl sweep-merge DIR... --out OUT`: the shards of one sweep (each `zmpctl sweep --shard i/N`)
/// merged into OUT's results.csv, sweep.json and report.md, as one unsharded sweep writes them
/// (sweep.json's executor and wall time aside). A missing, duplicated or foreign shard (another
/// spec, another N), or a shard whose runs are not all done, is a ConfigError naming it.
int merge_shards(const std::vector<std::string>& dirs, const std::string& out, std::filesystem::path zmpctl);

/// Quote a CSV cell when it holds a comma, a quote or a line break.
std::string csv_cell(const std::string& s);
/// A CSV line → cells (quoted cells as csv_cell() writes them).
std::vector<std::string> split_csv(const std::string& line);

class Sweep {
 public:
  /// Load the spec, expand it and check every run's scenario (and each backend's plugins, once);
  /// throws ConfigError naming the spec or scenario and the pointer. Nothing is written.
  Sweep(const Options& options, std::filesystem::path zmpctl);

  /// Create the output directory and open results.csv (creating it, or with --resume reading the
  /// runs already done). Throws ConfigError on an unusable directory or a results.csv of another sweep.
  void open_outputs();

  const Spec& spec() const noexcept { return spec_; }
  const Plan& plan() const noexcept { return plan_; }
  const RunContext& context() const noexcept { return ctx_; }
  const std::filesystem::path& out() const noexcept { return ctx_.out; }
  /// Run indices still to do (all of them without --resume).
  const std::vector<std::size_t>& todo() const noexcept { return todo_; }
  std::vector<std::string> header() const;

  /// The results.csv row of @p r (wall-time columns last).
  std::string row(const RunRecord& r) const;
  /// Append @p r's row to results.csv and update the progress line.
  void record(const RunRecord& r);

  /// results.csv sorted, sweep.json, figures, report.md; prints the totals. Returns the exit code:
  /// 130 if @p interrupted, 1 if any run failed (crash, timeout, bad input), else 0.
  int finish(bool interrupted, const std::string& workers);

 private:
  friend int merge_shards(const std::vector<std::string>&, const std::string&, std::filesystem::path);
  void progress(bool final);
  Options options_;
  Spec spec_;
  Plan plan_;
  RunContext ctx_;
  std::vector<std::size_t> todo_;
  std::set<std::string> done_ids_;
  int fd_ = -1;
  std::size_t done_now_ = 0, failed_now_ = 0, skipped_ = 0;
  std::vector<RunRecord> records_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_progress_{};
  bool tty_ = false;
};

}  // namespace zmpctl::sweep

namespace zmpctl::sweep {

/// Execute the sweep's remaining runs on this machine, @p jobs child processes at a time, until
/// done or until Runner::stop_flag() is set (SIGINT/SIGTERM: the runs in flight are stopped and
/// lost). Returns Sweep::finish()'s exit code.
int run_with_jobs(Sweep& sweep, std::size_t jobs);

}  // namespace zmpctl::sweep
