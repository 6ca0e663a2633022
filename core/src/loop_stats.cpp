#include "zmpctl/host/loop_stats.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

namespace zmpctl {

namespace {
// Two linear tiers: fine bins for the sub-200 µs world of compute times, 1 µs bins for
// latencies and periods up to 200 ms; anything longer lands in the last bin (max is exact).
constexpr double kFineBin = 50e-9, kFineEnd = 200e-6;
constexpr double kCoarseBin = 1e-6, kCoarseEnd = 200e-3;
constexpr std::size_t kFine = static_cast<std::size_t>(kFineEnd / kFineBin + 0.5);
constexpr std::size_t kCoarse = static_cast<std::size_t>((kCoarseEnd - kFineEnd) / kCoarseBin + 0.5);

std::size_t bin_of(double s) noexcept {
  if (!(s > 0.0)) return 0;
  if (s < kFineEnd) return std::min(kFine - 1, static_cast<std::size_t>(s / kFineBin));
  const auto k = static_cast<std::size_t>((s - kFineEnd) / kCoarseBin);
  return kFine + std::min(kCoarse - 1, k);
}

double upper_edge(std::size_t b) noexcept {
  if (b < kFine) return static_cast<double>(b + 1) * kFineBin;
  return kFineEnd + static_cast<double>(b - kFine + 1) * kCoarseBin;
}

nlohmann::json summary_us(const DurationHistogram& h) {
  if (h.count() == 0) return nullptr;
  return {{"p50", h.quantile(0.50) * 1e6}, {"p99", h.quantile(0.99) * 1e6}, {"max", h.max() * 1e6}};
}
}  // namespace

DurationHistogram::DurationHistogram() : bins_(kFine + kCoarse, 0) {}

void DurationHistogram::add(double seconds) noexcept {
  if (!std::isfinite(seconds)) return;
  seconds = std::max(0.0, seconds);
  ++bins_[bin_of(seconds)];
  if (count_ == 0 || seconds > max_) max_ = seconds;
  if (count_ == 0 || seconds < min_) min_ = seconds;
  ++count_;
}

double DurationHistogram::quantile(double q) const noexcept {
  if (count_ == 0) return 0.0;
  const auto target = static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < bins_.size(); ++b) {
    seen += bins_[b];
    if (seen >= std::max<std::uint64_t>(target, 1)) return std::min(upper_edge(b), max_);
  }
  return max_;
}

LoopStats::LoopStats(double nominal_period_s) : nominal_(nominal_period_s) {}

void LoopStats::reset(double nominal_period_s) noexcept {
  nominal_ = nominal_period_s;
  ticks_ = missed_ = run_ = longest_run_ = 0;
  min_slack_ = 0.0;
  latency_ = DurationHistogram();  // only before a run: this allocates
  compute_ = DurationHistogram();
  slack_ = DurationHistogram();
  period_error_ = DurationHistogram();
}

void LoopStats::add(const LoopSample& s) noexcept {
  latency_.add(s.wake_latency_s);
  compute_.add(s.compute_s);
  slack_.add(s.slack_s);
  if (s.period_s > 0.0) period_error_.add(std::abs(s.period_s - nominal_));
  if (ticks_ == 0 || s.slack_s < min_slack_) min_slack_ = s.slack_s;
  ++ticks_;
  // A tick that wrote its command after the deadline is a miss; so is every deadline that
  // passed while the loop was not running at all (woken more than a period late).
  const std::uint64_t misses = (s.slack_s < 0.0 ? 1u : 0u) + s.skipped_periods;
  if (misses > 0) {
    missed_ += misses;
    run_ += misses;
    longest_run_ = std::max(longest_run_, run_);
  } else {
    run_ = 0;
  }
}

nlohmann::json LoopStats::to_json(bool paced) const {
  nlohmann::json j;
  j["paced"] = paced;
  j["nominal_period_us"] = nominal_ * 1e6;
  j["ticks"] = ticks_;
  j["missed_deadlines"] = missed_;
  j["longest_miss_run"] = longest_run_;
  // Not paced (simulated time): nothing sleeps, so there is no wake-up latency or period.
  j["wake_latency_us"] = paced ? summary_us(latency_) : nlohmann::json(nullptr);
  j["period_error_us"] = paced ? summary_us(period_error_) : nlohmann::json(nullptr);
  j["compute_us"] = summary_us(compute_);
  // Slack matters at its low end: the median, the 1st percentile (clamped at 0: a 0 there
  // means at least 1 % of ticks missed) and the signed minimum.
  if (slack_.count() == 0) {
    j["slack_us"] = nullptr;
  } else {
    j["slack_us"] = {
        {"p50", slack_.quantile(0.50) * 1e6}, {"p1", slack_.quantile(0.01) * 1e6}, {"min", min_slack_ * 1e6}};
  }
  return j;
}

}  // namespace zmpctl
