#pragma once
/// @file Loop pacing (docs/architecture.md): real-time backends run on the steady clock with absolute
/// deadlines one control period apart (sleeping to each, skipping and counting the slots that
/// passed while the loop was late), under SCHED_FIFO when permitted; simulators run as fast as
/// they can, and their "deadline" is one period of wall time per tick. Every tick's timing goes
/// into LoopStats and, every log_every ticks, a row of loop.csv. No allocation on the tick.
#include <cstdint>
#include <filesystem>

#include "zmpctl/host/loop_stats.hpp"
#include "zmpctl/host/realtime_clock.hpp"
#include "zmpctl/host/recorder.hpp"

namespace zmpctl {

class LoopPacer {
 public:
  /// @p paced: sleep to absolute deadlines (real-time backends). @p log_rows: capacity of
  /// loop.csv, one row every @p log_every ticks.
  LoopPacer(double control_period_s, bool paced, std::size_t log_every, std::size_t log_rows);

  /// Before the first tick: real-time scheduling when paced, the first deadline one period
  /// from now.
  void start();
  /// After the loop: normal scheduling again.
  void stop() noexcept;
  /// The command of tick @p tick (counted from 0) was written at @p written_ns; sleeps to the
  /// next deadline when paced and records the tick's timing (at simulated time @p t_s).
  void end_tick(std::uint64_t tick, double t_s, std::int64_t written_ns) noexcept;

  bool paced() const noexcept { return paced_; }
  const LoopStats& stats() const noexcept { return stats_; }
  const RealtimeSetup& realtime() const noexcept { return realtime_; }
  const Recorder& log() const noexcept { return log_; }
  /// loop.csv (recorder.hpp): allocate its rows before the first tick, stream it while the
  /// run goes on, close it after the loop.
  void allocate() { log_.allocate(); }
  void stream_to(const std::filesystem::path& path) { log_.stream_to(path); }
  void close() { log_.close(); }

 private:
  bool paced_ = false;
  double control_period_s_ = 0.0;
  std::size_t log_every_ = 1;
  std::int64_t period_ns_ = 0;
  LoopStats stats_;
  Recorder log_;  // loop.csv
  RealtimeSetup realtime_{};
  std::int64_t wake_ns_ = 0;  // this tick's wake-up (paced) or start (not paced)
  std::int64_t prev_wake_ns_ = 0;
  std::int64_t deadline_ns_ = 0;  // the next absolute deadline (paced)
};

}  // namespace zmpctl
