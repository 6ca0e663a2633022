#pragma once
/// @file Real-time runs: entering real-time scheduling (SCHED_FIFO, locked memory) when the
/// process is permitted, falling back to normal scheduling with the reason when it is not.
/// The clock itself is the SDK's zmpctl/clock.hpp.
#include <string>

#include "zmpctl/clock.hpp"

namespace zmpctl {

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
