#pragma once
/// @file LoopStats: timing of the control loop, tick by tick, without allocation — wake-up
/// latency (how late the loop woke after its deadline), compute time (wake-up to command
/// written), slack (deadline minus the moment the command was written; negative = missed),
/// the period actually achieved (wake-up to wake-up), missed deadlines and the longest run
/// of consecutive misses. Distributions are kept in fixed histograms (50 ns bins up to
/// 200 µs, 1 µs bins up to 200 ms, the exact extremes on the side), so percentiles over
/// runs of any length cost a fixed 3 MB and no per-tick allocation.
#include <array>
#include <cstdint>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace zmpctl {

/// Histogram of non-negative durations in seconds with exact min/max.
class DurationHistogram {
 public:
  DurationHistogram();
  void add(double seconds) noexcept;
  std::uint64_t count() const noexcept { return count_; }
  double max() const noexcept { return max_; }
  double min() const noexcept { return min_; }
  /// Quantile q ∈ [0, 1] (upper edge of the bin that holds it, capped by max), 0 if empty.
  double quantile(double q) const noexcept;

 private:
  std::vector<std::uint32_t> bins_;  // allocated once in the constructor
  std::uint64_t count_ = 0;
  double max_ = 0.0;
  double min_ = 0.0;
};

struct LoopSample {
  double wake_latency_s = 0.0;  ///< wake-up − deadline (0 when not paced)
  double compute_s = 0.0;       ///< wake-up → command written
  double slack_s = 0.0;         ///< deadline − command written (< 0: missed)
  double period_s = 0.0;        ///< this wake-up − previous wake-up (0 on the first tick)
  /// Deadlines that passed with no tick at all (the loop woke more than a period late): each is
  /// a missed deadline, and they extend the current run of misses.
  std::uint32_t skipped_periods = 0;
};

class LoopStats {
 public:
  explicit LoopStats(double nominal_period_s = 1e-3);
  void reset(double nominal_period_s) noexcept;
  void add(const LoopSample& s) noexcept;

  std::uint64_t ticks() const noexcept { return ticks_; }
  std::uint64_t missed() const noexcept { return missed_; }
  std::uint64_t longest_miss_run() const noexcept { return longest_run_; }
  const DurationHistogram& wake_latency() const noexcept { return latency_; }
  const DurationHistogram& compute() const noexcept { return compute_; }
  const DurationHistogram& period_error() const noexcept { return period_error_; }  ///< |period − nominal|
  /// Slack: histogram of max(slack, 0) plus the signed minimum.
  const DurationHistogram& slack() const noexcept { return slack_; }
  double min_slack_s() const noexcept { return min_slack_; }

  /// {"ticks", "missed_deadlines", "longest_miss_run", "wake_latency_us" / "compute_us" /
  /// "period_error_us": {p50, p99, max}, "slack_us": {p50, p1, min}} in microseconds, with
  /// "paced" telling whether the loop slept on a steady clock (latency and period are null
  /// when it did not).
  nlohmann::json to_json(bool paced) const;

 private:
  double nominal_ = 1e-3;
  std::uint64_t ticks_ = 0, missed_ = 0, run_ = 0, longest_run_ = 0;
  double min_slack_ = 0.0;
  DurationHistogram latency_, compute_, slack_, period_error_;
};

}  // namespace zmpctl
