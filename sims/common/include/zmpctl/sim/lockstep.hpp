#pragma once
// What every simulated backend's advance(dt) shares: checking the call, splitting dt into equal
// physics steps, and keeping a fault's message in a fixed buffer. No allocation, no throw.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "zmpctl/status.hpp"

namespace zmpctl {

/// The plausible range of a simulated body's state; beyond it the simulation has blown up and the
/// backend latches Status::runaway with kRunawayMessage (after "<engine>: ").
inline constexpr double kMaxSpeed_mps = 1e3;
inline constexpr double kMaxAngularSpeed_radps = 1e5;
inline constexpr double kMaxDistance_m = 1e4;
#define ZMPCTL_RUNAWAY_MESSAGE "the state left its plausible range (|v| > 1e3 m/s, |w| > 1e5 rad/s or |x| > 1e4 m)"

/// The status advance(dt) returns before stepping: not_configured when the backend is not ready or
/// dt is negative or not finite, a latched fault again, ok to go on. @p dt_s == 0 is then a no-op.
inline Status lockstep_precheck(bool ready, Status fault, double dt_s) noexcept {
  if (!ready) return Status::not_configured;
  if (fault != Status::ok) return fault;
  if (!(dt_s >= 0.0) || !std::isfinite(dt_s)) return Status::not_configured;
  return Status::ok;
}

/// dt split into n equal steps no longer than the physics step h (normally dt == h and n == 1: the
/// runner calls once per physics step). n = ceil(dt / h), with 1e-9 of slack so that a dt that is
/// h up to rounding is one step; each step is dt / n, exactly dt when n == 1.
struct LockstepSplit {
  std::uint64_t n = 1;
  double step_s = 0.0;
};
inline LockstepSplit lockstep_split(double dt_s, double physics_step_s) noexcept {
  const double ratio = dt_s / physics_step_s;
  const auto n = static_cast<std::uint64_t>(std::max(1.0, std::ceil(ratio - 1e-9)));
  return {n, n == 1 ? dt_s : dt_s / static_cast<double>(n)};
}

/// Copy @p message into @p buffer, cut to fit and always terminated (a backend's fault_message()).
template <std::size_t N>
inline void set_fault_message(std::array<char, N>& buffer, const char* message) noexcept {
  static_assert(N > 0);
  const std::size_t n = message ? std::min(std::strlen(message), N - 1) : 0;
  if (n) std::memcpy(buffer.data(), message, n);
  buffer[n] = '\0';
}

}  // namespace zmpctl
