#include "zmpctl/host/sensor_model.hpp"

#include "zmpctl/host/counter_random.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace zmpctl {

namespace {
/// Draws reserved per tick: two per channel (Box-Muller), joints then cells.
constexpr std::uint64_t kDrawsPerTick = 256;
}  // namespace

double SensorModel::gaussian(std::uint64_t seed, std::uint64_t tick, std::uint64_t channel) noexcept {
  // Box-Muller on the channel's own pair of draws.
  return counter_random::gaussian(seed, tick, 2 * channel, kDrawsPerTick);
}

SensorModel::SensorModel(const SensorSpec& spec, std::size_t joints, std::size_t cells)
    : spec_(spec),
      joints_(std::min(joints, kMaxJoints)),
      cells_(std::min(cells, kMaxCells)),
      line_(static_cast<std::size_t>(spec.delay_ticks) + 1) {}

void SensorModel::apply(SensorFrame& frame) noexcept {
  if (!active() || line_.empty()) return;
  const std::uint64_t tick = ticks_++;
  const std::size_t n = line_.size();
  SensorFrame& slot = line_[static_cast<std::size_t>(tick % n)];
  slot = frame;
  for (std::size_t j = 0; j < joints_; ++j) {
    double theta = frame.theta_rad[j];
    if (spec_.encoder_noise_rad > 0.0) theta += spec_.encoder_noise_rad * gaussian(spec_.seed, tick, j);
    if (spec_.encoder_quantum_rad > 0.0)
      theta = std::round(theta / spec_.encoder_quantum_rad) * spec_.encoder_quantum_rad;
    slot.theta_rad[j] = theta;
  }
  if (spec_.cell_noise_n > 0.0)
    for (std::size_t k = 0; k < cells_; ++k)
      slot.cell_force_n[k] = frame.cell_force_n[k] + spec_.cell_noise_n * gaussian(spec_.seed, tick, kMaxJoints + k);
  if (tick == 0)
    for (auto& f : line_) f = slot;  // before the first delay_ticks ticks: the first measurement
  // The measurement of delay_ticks ago (the slot after this one in the ring).
  const SensorFrame& seen = line_[static_cast<std::size_t>((tick + 1) % n)];
  frame.theta_rad = seen.theta_rad;
  frame.theta_dot_radps = seen.theta_dot_radps;
  frame.cell_force_n = seen.cell_force_n;
}

}  // namespace zmpctl
