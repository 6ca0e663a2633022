#pragma once
/// @file The steady clock of real-time runs: CLOCK_MONOTONIC in nanoseconds, absolute
/// sleeps (clock_nanosleep TIMER_ABSTIME, so deadlines never drift), and entering real-time
/// scheduling (SCHED_FIFO, locked memory) when the process is permitted, falling back to
/// normal scheduling with the reason when it is not.
#include <cstdint>
#include <string>

namespace zmpctl {

/// Nanoseconds on CLOCK_MONOTONIC. No allocation, no throw.
std::int64_t monotonic_ns() noexcept;
/// Sleep until the absolute CLOCK_MONOTONIC time @p deadline_ns (returns at once if past;
/// resumes after signals). No allocation, no throw.
void sleep_until_ns(std::int64_t deadline_ns) noexcept;

struct RealtimeSetup {
  bool sched_fifo = false;  ///< SCHED_FIFO at @ref priority was granted
  int priority = 0;
  bool memory_locked = false;  ///< mlockall(MCL_CURRENT | MCL_FUTURE) succeeded
  std::string note;            ///< why something was not granted ("" if all was)
};

/// Try SCHED_FIFO at @p priority for the calling thread and lock the process memory.
/// Never fails: what was not permitted is reported in the result.
RealtimeSetup enter_realtime(int priority);
/// Back to SCHED_OTHER and unlocked memory (after a run).
void leave_realtime(const RealtimeSetup& setup) noexcept;

}  // namespace zmpctl
