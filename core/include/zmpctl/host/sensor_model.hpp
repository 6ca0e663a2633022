#pragma once
/// @file The sensor model of the simulated backends: encoder noise and quantisation, load-cell
/// noise and a measurement delay, applied by the runner to every frame a simulated backend reads,
/// before the estimator sees it (one place for ODE, Simbody and MuJoCo alike; the engines stay
/// exact). The robot backend refuses it: its sensors are real. The names and the random stream
/// follow the robot emulator's (`zmpctl emulate --encoder-counts-per-rev, --cell-noise-n, --seed`):
/// every draw is a pure function of (seed, tick, channel), so a run is reproducible from its seed.
#include <cstdint>
#include <vector>

#include "zmpctl/sensors.hpp"

namespace zmpctl {

/// Scenario block "sensors" (all defaults off: the frames pass through untouched).
struct SensorSpec {
  double encoder_noise_rad = 0.0;    ///< σ of Gaussian noise on each θ
  double encoder_quantum_rad = 0.0;  ///< θ rounded to a multiple of this (2π / counts per rev), 0: none
  double cell_noise_n = 0.0;         ///< σ of Gaussian noise on each load cell's force
  std::uint64_t delay_ticks = 0;     ///< the estimator sees the measurement of this many ticks ago
  std::uint64_t seed = 1;
  bool active() const noexcept {
    return encoder_noise_rad > 0.0 || encoder_quantum_rad > 0.0 || cell_noise_n > 0.0 || delay_ticks > 0;
  }
};

class SensorModel {
 public:
  SensorModel() = default;
  /// Allocates the delay line (delay_ticks + 1 frames); @p joints, @p cells: the channels in use.
  SensorModel(const SensorSpec& spec, std::size_t joints, std::size_t cells);

  bool active() const noexcept { return spec_.active(); }
  /// Forget the past (a new run): the next frame fills the delay line.
  void reset() noexcept { ticks_ = 0; }
  /// Replace the measured values of @p frame (θ, θ', cell forces) by what the modelled sensors
  /// report: noise and quantisation at the time of measurement, then the delay. Time, sequence
  /// and status stay those of the current frame. No allocation, no throw.
  void apply(SensorFrame& frame) noexcept;

  /// The stream behind the noise: a standard normal draw for (seed, tick, channel).
  static double gaussian(std::uint64_t seed, std::uint64_t tick, std::uint64_t channel) noexcept;

 private:
  SensorSpec spec_;
  std::size_t joints_ = 0, cells_ = 0;
  std::vector<SensorFrame> line_;  // ring buffer of measured frames
  std::uint64_t ticks_ = 0;
};

}  // namespace zmpctl
