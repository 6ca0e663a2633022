#pragma once
/// @file How Backend::advance(dt) splits dt into equal physics steps. No allocation, no throw.
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace zmpctl {

/// dt split into n equal steps no longer than the physics step h (normally dt == h and n == 1:
/// the runner calls once per physics step). n = ceil(dt / h), with 1e-9 of slack so that a dt
/// that is h up to rounding is one step; each step is dt / n, exactly dt when n == 1.
struct LockstepSplit {
  std::uint64_t n = 1;
  double step_s = 0.0;
};

inline LockstepSplit lockstep_split(double dt_s, double physics_step_s) noexcept {
  const double ratio = dt_s / physics_step_s;
  const auto n = static_cast<std::uint64_t>(std::max(1.0, std::ceil(ratio - 1e-9)));
  return {n, n == 1 ? dt_s : dt_s / static_cast<double>(n)};
}

}  // namespace zmpctl
