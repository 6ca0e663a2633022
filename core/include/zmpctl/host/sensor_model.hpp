#pragma once
/// @file The sensor model of the simulated backends, in physical units (docs/model.md, "Sensing"):
/// encoders (noise, resolution at the motor, per-channel delay, the velocity the robot would have)
/// and load cells (anti-alias filter, bias, drift, noise, per-channel delay), applied by the runner
/// to what a simulated backend reads, before the estimator sees it (one place for ODE, Simbody and
/// MuJoCo alike; the engines stay exact). The robot backend refuses it: its sensors are real. The
/// names and the random stream follow the robot emulator's (`zmpctl emulate
/// --encoder-counts-per-rev, --cell-noise-n, --seed`): every draw is a pure function of
/// (seed, sample, channel), so a run is reproducible from its seed.
///
/// A delay of d physics steps h is a whole ticks of the control period T = S·h plus r steps
/// (d = a·S + r). With r = 0 the measurement of a ticks ago is seen; with r > 0 the runner reads
/// the backend once more after S − r of the S physics steps of each tick (sample()), and the
/// sample of a + 1 ticks before that is seen: exactly d steps old.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "zmpctl/model.hpp"
#include "zmpctl/sensors.hpp"

namespace zmpctl {

/// Where the joint rates the estimator sees come from.
enum class VelocitySource {
  engine,      ///< the engine's rate (exact), delayed with the angle
  difference,  ///< backward difference of the measured (noisy, quantised, delayed) angle at T
};

/// Scenario block "sensors" (all defaults off: the frames pass through untouched).
struct SensorSpec {
  double encoder_noise_rad = 0.0;       ///< σ of Gaussian noise on each θ
  double encoder_quantum_rad = 0.0;     ///< θ rounded to a multiple of this, 0: none
  double encoder_counts_per_rev = 0.0;  ///< counts per motor turn: quantum 2π/(counts·N_j), 0: not given
  double cell_noise_n = 0.0;            ///< σ of Gaussian noise on each load cell's force
  double cell_bias_n = 0.0;             ///< constant offset of every cell, or the half-width of a draw
  bool cell_bias_drawn = false;         ///< true: each cell's bias drawn once from U(−cell_bias_n, +cell_bias_n)
  double cell_drift_n_per_s = 0.0;      ///< offset growing with the time since the run's start
  double cell_filter_hz = 0.0;          ///< first-order anti-alias low-pass corner, 0: none
  std::uint64_t delay_ticks = 0;        ///< both channels see the measurement of this many ticks ago
  double encoder_delay_s = -1.0;        ///< the encoders' delay (a multiple of the physics step), < 0: not given
  double cell_delay_s = -1.0;           ///< the load cells' delay, < 0: not given
  VelocitySource velocity = VelocitySource::engine;
  double velocity_filter_hz = 0.0;  ///< first-order low-pass of the difference velocity, 0: none
  std::uint64_t seed = 1;
  bool active() const noexcept {
    return encoder_noise_rad > 0.0 || encoder_quantum_rad > 0.0 || encoder_counts_per_rev > 0.0 || cell_noise_n > 0.0 ||
           cell_bias_n != 0.0 || cell_drift_n_per_s != 0.0 || cell_filter_hz > 0.0 || delay_ticks > 0 ||
           encoder_delay_s > 0.0 || cell_delay_s > 0.0 || velocity != VelocitySource::engine;
  }
};

/// The clocks the sensor model samples on.
struct SensorTiming {
  double control_period_s = 0.0;  ///< T: one sample per channel per tick
  double physics_step_s = 0.0;    ///< h, 0: no physics step (delays in seconds need one)
  std::size_t substeps = 1;       ///< S = T / h
};

class SensorModel {
 public:
  SensorModel() = default;
  /// The tick-based model of @p spec (noise, resolution with gear ratio 1, delay_ticks, bias) on
  /// @p joints and @p cells channels, without timing: a spec that needs a clock (delays in
  /// seconds, cell filter, drift, difference velocity) is a ConfigError.
  SensorModel(const SensorSpec& spec, std::size_t joints, std::size_t cells);
  /// The full model for @p robot's channels at @p timing. @p robot_encoders: apply the resolution
  /// of the robot's own encoders (Actuator::encoder_counts_per_rev) where the spec gives none
  /// (true for a simulator). Throws ConfigError naming @p file and /sensors/<key> (a delay that is
  /// not a whole number of physics steps, with the nearest valid values). Allocates the delay lines.
  SensorModel(const SensorSpec& spec, const RobotModel& robot, const SensorTiming& timing, const std::string& file,
              bool robot_encoders = true);
  /// The same from @p joints (their actuators' gear ratios and encoders) and @p cells load cells.
  SensorModel(const SensorSpec& spec, std::span<const Joint> joints, std::size_t cells, const SensorTiming& timing,
              const std::string& file, bool robot_encoders = true);

  bool active() const noexcept { return active_; }
  /// Forget the past (a new run): the next frame fills the delay lines and starts the filters.
  void reset() noexcept;
  /// At each tick: replace the measured values of @p frame (θ, θ', cell forces) by what the
  /// modelled sensors report now. Time, sequence and status stay those of the current frame.
  void apply(SensorFrame& frame) noexcept;
  /// Physics steps into each tick after which the runner must read a sample for the encoders /
  /// the load cells (S − r), 0: none needed.
  std::size_t encoder_sample_after() const noexcept { return enc_.read_after; }
  std::size_t cell_sample_after() const noexcept { return cell_.read_after; }
  /// The runner's read between ticks, for the encoders and/or the load cells.
  void sample(const SensorFrame& frame, bool encoders, bool cells) noexcept;

  /// The quantum applied to joint @p j's angle (rad), 0: exact.
  double encoder_quantum_rad(std::size_t j) const noexcept { return j < kMaxJoints ? quantum_[j] : 0.0; }
  /// The delay of the encoders / load cells in physics steps (delay_ticks·S for a tick delay).
  std::uint64_t encoder_delay_steps() const noexcept { return enc_.steps; }
  std::uint64_t cell_delay_steps() const noexcept { return cell_.steps; }
  /// Load cell @p k's constant bias (N).
  double cell_bias_n(std::size_t k) const noexcept { return k < kMaxCells ? bias_[k] : 0.0; }

  /// The stream behind the noise: a standard normal draw for (seed, tick, channel).
  static double gaussian(std::uint64_t seed, std::uint64_t tick, std::uint64_t channel) noexcept;

 private:
  /// One channel's delay: a ring of a + 1 processed samples, the oldest seen at each tick.
  struct Delay {
    std::uint64_t steps = 0;      // d
    std::uint64_t ticks = 0;      // a
    std::uint64_t remainder = 0;  // r
    std::size_t read_after = 0;   // S − r, 0 when r = 0
    std::uint64_t pushed = 0;     // samples pushed since reset
  };
  struct EncoderSample {
    std::array<double, kMaxJoints> theta_rad{}, theta_dot_radps{};
  };
  void build(const SensorSpec& spec, std::size_t joints, std::size_t cells, const SensorTiming& timing,
             const std::string& file);
  void push_encoders(const SensorFrame& frame, std::uint64_t index) noexcept;
  void push_cells(const SensorFrame& frame, std::uint64_t index) noexcept;

  SensorSpec spec_;
  SensorTiming timing_;
  bool active_ = false;
  std::size_t joints_ = 0, cells_ = 0;
  std::array<double, kMaxJoints> quantum_{};
  std::array<double, kMaxCells> bias_{};
  double cell_alpha_ = 0.0, velocity_alpha_ = 0.0;  // 1 − e^{−2π f_c T}
  Delay enc_, cell_;
  std::vector<EncoderSample> enc_line_;                   // a_e + 1 slots, sized once
  std::vector<std::array<double, kMaxCells>> cell_line_;  // a_c + 1 slots
  std::uint64_t ticks_ = 0;
  std::array<double, kMaxCells> cell_lp_{};  // the anti-alias filter's state
  std::array<double, kMaxJoints> last_theta_{}, velocity_lp_{};
};

}  // namespace zmpctl
