#pragma once
/// @file The steady clock: CLOCK_MONOTONIC in nanoseconds and absolute sleeps
/// (clock_nanosleep TIMER_ABSTIME, so deadlines never drift). For the runner's real-time pacing
/// and for backends that talk to hardware.
#include <cstdint>

namespace zmpctl {

/// Nanoseconds on CLOCK_MONOTONIC. No allocation, no throw.
std::int64_t monotonic_ns() noexcept;
/// Sleep until the absolute CLOCK_MONOTONIC time @p deadline_ns (returns at once if past;
/// resumes after signals). No allocation, no throw.
void sleep_until_ns(std::int64_t deadline_ns) noexcept;

}  // namespace zmpctl
