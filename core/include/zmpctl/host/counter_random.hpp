#pragma once
// Counter-based random draws: every number is a pure function of (seed, index, draw), with
// splitmix64 as the mixing function, so a stream does not depend on the order or the timing in
// which draws are made (the robot emulator's per-frame faults and noise, the simulated sensors'
// per-tick noise). `stride` is the number of draws reserved per index.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace zmpctl::counter_random {

/// The splitmix64 finaliser.
constexpr std::uint64_t mix(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Uniform on [0, 1), 53 bits: draw `draw` (< stride) of index `index`.
inline double uniform(std::uint64_t seed, std::uint64_t index, std::uint64_t draw, std::uint64_t stride) noexcept {
  return static_cast<double>(mix(seed ^ mix(index * stride + draw)) >> 11) * 0x1.0p-53;
}

/// Standard normal by Box-Muller on the draws `draw` and `draw + 1` of index `index`.
inline double gaussian(std::uint64_t seed, std::uint64_t index, std::uint64_t draw, std::uint64_t stride) noexcept {
  const double u1 = std::max(uniform(seed, index, draw, stride), 1e-300);
  const double u2 = uniform(seed, index, draw + 1, stride);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace zmpctl::counter_random
