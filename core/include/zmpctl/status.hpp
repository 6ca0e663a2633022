#pragma once
/// @file Status codes of the per-tick path (which never throws) and a fault counter
/// that reports a repeated fault once instead of every tick.
#include <array>
#include <cstdint>

namespace zmpctl {

enum class [[nodiscard]] Status : std::uint8_t{ok = 0,
                                               not_finite,  ///< a NaN or infinity reached a signal
                                               runaway,     ///< a signal left its plausible range (simulation blow-up)
                                               engine_error,    ///< the physics engine reported an error
                                               sensor_fault,    ///< a sensor is missing or implausible
                                               no_contact,      ///< no load on any cell: CoP undefined this tick
                                               limit_clamped,   ///< a command was clamped to its limit (informational)
                                               timeout,         ///< a deadline or watchdog expired
                                               not_configured,  ///< called out of lifecycle order
                                               kCount};

/// Short stable name of a status, for reports (static storage, no allocation).
const char* to_string(Status s) noexcept;

/// Counts faults per status without allocating; the runner reports the totals once.
class FaultCounter {
 public:
  void count(Status s) noexcept { ++counts_[static_cast<std::size_t>(s)]; }
  std::uint64_t get(Status s) const noexcept { return counts_[static_cast<std::size_t>(s)]; }
  std::uint64_t total_faults() const noexcept {
    std::uint64_t n = 0;
    for (std::size_t i = 1; i < counts_.size(); ++i) n += counts_[i];
    return n - get(Status::limit_clamped);
  }

 private:
  std::array<std::uint64_t, static_cast<std::size_t>(Status::kCount)> counts_{};
};

}  // namespace zmpctl
