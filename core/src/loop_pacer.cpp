// Loop pacing on the steady clock (host/loop_pacer.hpp).
#include "zmpctl/host/loop_pacer.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace zmpctl {

LoopPacer::LoopPacer(double control_period_s, bool paced, std::size_t log_every, std::size_t log_rows)
    : paced_(paced),
      control_period_s_(control_period_s),
      log_every_(log_every),
      period_ns_(static_cast<std::int64_t>(std::llround(control_period_s * 1e9))),
      stats_(control_period_s),
      log_(std::vector<std::string>{"t", "wake_latency_us", "compute_us", "slack_us", "period_us"}, log_rows) {}

void LoopPacer::start() {
  stats_.reset(control_period_s_);
  if (paced_) realtime_ = enter_realtime(80);
  wake_ns_ = prev_wake_ns_ = monotonic_ns();
  deadline_ns_ = wake_ns_ + period_ns_;
}

void LoopPacer::stop() noexcept {
  if (paced_) leave_realtime(realtime_);
}

void LoopPacer::end_tick(std::uint64_t tick, double t_s, std::int64_t written_ns) noexcept {
  LoopSample smp;
  smp.compute_s = 1e-9 * static_cast<double>(written_ns - wake_ns_);
  if (paced_) {
    const std::int64_t deadline = deadline_ns_;
    smp.slack_s = 1e-9 * static_cast<double>(deadline - written_ns);
    sleep_until_ns(deadline);
    prev_wake_ns_ = wake_ns_;
    wake_ns_ = monotonic_ns();
    smp.wake_latency_s = 1e-9 * static_cast<double>(wake_ns_ - deadline);
    smp.period_s = 1e-9 * static_cast<double>(wake_ns_ - prev_wake_ns_);
    // Keep the grid: the next deadline is one period later; after waking more than a period
    // late the slots that passed without a tick are skipped and counted as missed deadlines.
    deadline_ns_ = deadline + period_ns_;
    while (deadline_ns_ <= wake_ns_) {
      deadline_ns_ += period_ns_;
      ++smp.skipped_periods;
    }
  } else {
    // Simulated time: no sleeping; the "deadline" is one control period of wall time per
    // tick, i.e. slack < 0 means this run could not have kept up in real time.
    const std::int64_t end = monotonic_ns();
    smp.slack_s = 1e-9 * static_cast<double>(period_ns_ - (end - wake_ns_));
    prev_wake_ns_ = wake_ns_;
    wake_ns_ = end;
  }
  stats_.add(smp);
  if (tick % log_every_ == 0)
    if (double* row = log_.next_row()) {
      row[0] = t_s;
      row[1] = smp.wake_latency_s * 1e6;
      row[2] = smp.compute_s * 1e6;
      row[3] = smp.slack_s * 1e6;
      row[4] = smp.period_s * 1e6;
    }
}

}  // namespace zmpctl
