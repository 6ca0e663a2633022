#include "zmpctl/host/sensor_model.hpp"

#include "zmpctl/error.hpp"
#include "zmpctl/host/counter_random.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace zmpctl {

namespace {
/// Draws reserved per tick: two per channel (Box-Muller), joints then cells.
constexpr std::uint64_t kDrawsPerTick = 256;
/// The index of the per-cell bias draws: never a tick (2^64 − 1 ticks are never reached).
constexpr std::uint64_t kBiasIndex = ~std::uint64_t{0};

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}
}  // namespace

double SensorModel::gaussian(std::uint64_t seed, std::uint64_t tick, std::uint64_t channel) noexcept {
  // Box-Muller on the channel's own pair of draws.
  return counter_random::gaussian(seed, tick, 2 * channel, kDrawsPerTick);
}

SensorModel::SensorModel(const SensorSpec& spec, std::size_t joints, std::size_t cells) {
  spec_ = spec;
  quantum_.fill(spec.encoder_quantum_rad);
  if (spec.encoder_counts_per_rev > 0.0)
    quantum_.fill(2.0 * std::numbers::pi / spec.encoder_counts_per_rev);  // no gear known: N = 1
  build(spec, joints, cells, SensorTiming{}, "<sensors>");
}

SensorModel::SensorModel(const SensorSpec& spec, const RobotModel& robot, const SensorTiming& timing,
                         const std::string& file, bool robot_encoders)
    : SensorModel(spec, std::span<const Joint>(robot.joints()), robot.load_cells().size(), timing, file,
                  robot_encoders) {}

SensorModel::SensorModel(const SensorSpec& spec, std::span<const Joint> joints, std::size_t cells,
                         const SensorTiming& timing, const std::string& file, bool robot_encoders) {
  spec_ = spec;
  for (std::size_t j = 0; j < std::min(joints.size(), kMaxJoints); ++j) {
    const Joint& jt = joints[j];
    const double gear = jt.has_actuator ? jt.actuator.gear_ratio : 1.0;
    // The encoder counts motor turns: one count is 2π/(counts·N) of the joint. The scenario's
    // counts, else the robot's own encoders (a robot as built), else the scenario's quantum.
    if (spec.encoder_counts_per_rev > 0.0) quantum_[j] = 2.0 * std::numbers::pi / (spec.encoder_counts_per_rev * gear);
    else if (robot_encoders && jt.has_actuator && jt.actuator.encoder_counts_per_rev > 0.0)
      quantum_[j] = jt.actuator.encoder_quantum_rad();
    else quantum_[j] = spec.encoder_quantum_rad;
  }
  build(spec, joints.size(), cells, timing, file);
}

void SensorModel::build(const SensorSpec& spec, std::size_t joints, std::size_t cells, const SensorTiming& timing,
                        const std::string& file) {
  timing_ = timing;
  joints_ = std::min(joints, kMaxJoints);
  cells_ = std::min(cells, kMaxCells);
  const double T = timing.control_period_s, h = timing.physics_step_s;
  const std::size_t S = std::max<std::size_t>(timing.substeps, 1);
  IssueList issues;
  auto issue = [&](const std::string& key, std::string message, std::string expected, std::string found,
                   std::string hint) {
    issues.add({file, "/sensors/" + key, std::move(message), std::move(expected), std::move(found), std::move(hint)});
  };

  const bool given_e = spec.encoder_delay_s >= 0.0, given_c = spec.cell_delay_s >= 0.0;
  if (spec.delay_ticks > 0 && (given_e || given_c))
    issue("delay_ticks", "delay_ticks and a delay in seconds (encoder_delay_s, cell_delay_s) are both given",
          "either delay_ticks or encoder_delay_s / cell_delay_s", std::to_string(spec.delay_ticks) + " ticks",
          "delay_ticks n is encoder_delay_s = cell_delay_s = n * run.control_period_s; keep one of them");
  // A delay in seconds as d physics steps = a ticks + r steps (d = a·S + r).
  auto resolve = [&](const char* key, double delay_s, bool given, Delay& out) {
    if (spec.delay_ticks > 0) {
      out.ticks = spec.delay_ticks;
      out.steps = spec.delay_ticks * S;
      return;
    }
    if (!given || delay_s == 0.0) return;
    if (!(h > 0.0)) {
      issue(key, "a delay in seconds needs a backend with a physics step", "a simulated backend (ode, simbody, mujoco)",
            number_text(delay_s) + " s", "remove the key, or use delay_ticks");
      return;
    }
    const double steps = delay_s / h, whole = std::round(steps);
    if (std::abs(steps - whole) > 1e-6 * std::max(1.0, steps)) {
      const double below = std::floor(steps) * h, above = std::ceil(steps) * h;
      issue(key,
            "the delay is not a whole number of physics steps (the backend's physics step is " + number_text(h) + " s)",
            "a multiple of " + number_text(h) + " s", number_text(delay_s) + " s",
            "the nearest valid values are " + number_text(below) + " s and " + number_text(above) + " s");
      return;
    }
    out.steps = static_cast<std::uint64_t>(whole);
    out.ticks = out.steps / S;
    out.remainder = out.steps % S;
    out.read_after = out.remainder > 0 ? S - static_cast<std::size_t>(out.remainder) : 0;
  };
  enc_ = Delay{};
  cell_ = Delay{};
  resolve("encoder_delay_s", spec.encoder_delay_s, given_e, enc_);
  resolve("cell_delay_s", spec.cell_delay_s, given_c, cell_);

  // The features on a clock need the control period.
  if (!(T > 0.0)) {
    const std::string why = "needs the control period (a SensorModel built without timing)";
    if (spec.cell_drift_n_per_s != 0.0) issue("cell_drift_n_per_s", why, "", "", "");
    if (spec.cell_filter_hz > 0.0) issue("cell_filter_hz", why, "", "", "");
    if (spec.velocity != VelocitySource::engine) issue("velocity", why, "", "", "");
  }
  if (spec.velocity_filter_hz > 0.0 && spec.velocity != VelocitySource::difference)
    issue("velocity_filter_hz", "a velocity filter filters the difference velocity", "\"velocity\": \"difference\"",
          "velocity \"engine\"", "add \"velocity\": \"difference\", or remove velocity_filter_hz");
  issues.throw_if_any();

  // Exact discretisation at the sampling period T of the first-order low-pass y' = 2π f_c (u − y).
  cell_alpha_ = spec.cell_filter_hz > 0.0 ? -std::expm1(-2.0 * std::numbers::pi * spec.cell_filter_hz * T) : 0.0;
  velocity_alpha_ =
      spec.velocity_filter_hz > 0.0 ? -std::expm1(-2.0 * std::numbers::pi * spec.velocity_filter_hz * T) : 0.0;
  for (std::size_t k = 0; k < kMaxCells; ++k)
    bias_[k] = spec.cell_bias_drawn
                   ? spec.cell_bias_n * (2.0 * counter_random::uniform(spec.seed, kBiasIndex, k, kDrawsPerTick) - 1.0)
                   : spec.cell_bias_n;
  active_ = spec.active();
  for (std::size_t j = 0; j < joints_; ++j) active_ = active_ || quantum_[j] > 0.0;
  if (active_) {
    enc_line_.assign(static_cast<std::size_t>(enc_.ticks) + 1, EncoderSample{});
    cell_line_.assign(static_cast<std::size_t>(cell_.ticks) + 1, std::array<double, kMaxCells>{});
  }
  reset();
}

void SensorModel::reset() noexcept {
  ticks_ = 0;
  enc_.pushed = 0;
  cell_.pushed = 0;
  cell_lp_.fill(0.0);
  last_theta_.fill(0.0);
  velocity_lp_.fill(0.0);
}

void SensorModel::push_encoders(const SensorFrame& frame, std::uint64_t index) noexcept {
  const std::size_t n = enc_line_.size();
  EncoderSample& slot = enc_line_[static_cast<std::size_t>(enc_.pushed % n)];
  slot.theta_rad = frame.theta_rad;
  slot.theta_dot_radps = frame.theta_dot_radps;
  for (std::size_t j = 0; j < joints_; ++j) {
    double theta = frame.theta_rad[j];
    if (spec_.encoder_noise_rad > 0.0) theta += spec_.encoder_noise_rad * gaussian(spec_.seed, index, j);
    // Round to the nearest count, counted from θ = 0 (zero reads zero).
    const double q = quantum_[j];
    if (q > 0.0) theta = std::round(theta / q) * q;
    slot.theta_rad[j] = theta;
  }
  if (enc_.pushed++ == 0)
    for (auto& s : enc_line_) s = slot;  // before the first sample is delay old: the first sample
}

void SensorModel::push_cells(const SensorFrame& frame, std::uint64_t index) noexcept {
  const std::size_t n = cell_line_.size();
  const bool first = cell_.pushed == 0;
  auto& slot = cell_line_[static_cast<std::size_t>(cell_.pushed % n)];
  slot = frame.cell_force_n;
  // The sample's time since the run's start: samples come once per tick, r steps before the
  // tick when read between ticks (the first sample: the first tick's frame, t = 0).
  double t_s = static_cast<double>(index) * timing_.control_period_s;
  if (cell_.remainder > 0 && index > 0) t_s -= static_cast<double>(cell_.remainder) * timing_.physics_step_s;
  for (std::size_t k = 0; k < cells_; ++k) {
    double f = frame.cell_force_n[k];
    // Anti-alias filter: y_i = y_{i−1} + (1 − e^{−2π f_c T})(u_i − y_{i−1}), started at the first
    // sample (a cell powered before the run, in steady state).
    if (cell_alpha_ > 0.0) {
      cell_lp_[k] = first ? f : cell_lp_[k] + cell_alpha_ * (f - cell_lp_[k]);
      f = cell_lp_[k];
    }
    if (bias_[k] != 0.0) f += bias_[k];
    if (spec_.cell_drift_n_per_s != 0.0) f += spec_.cell_drift_n_per_s * t_s;
    if (spec_.cell_noise_n > 0.0) f += spec_.cell_noise_n * gaussian(spec_.seed, index, kMaxJoints + k);
    slot[k] = f;
  }
  if (cell_.pushed++ == 0)
    for (auto& s : cell_line_) s = slot;
}

void SensorModel::apply(SensorFrame& frame) noexcept {
  if (!active_ || enc_line_.empty() || cell_line_.empty()) return;
  const std::uint64_t tick = ticks_++;
  // A channel read between ticks (r > 0) takes the first tick's frame as its past.
  if (enc_.remainder == 0 || tick == 0) push_encoders(frame, tick);
  if (cell_.remainder == 0 || tick == 0) push_cells(frame, tick);
  // The oldest slot of each ring: the sample of a ticks (+ r steps) ago.
  const EncoderSample& enc = enc_line_[static_cast<std::size_t>(enc_.pushed % enc_line_.size())];
  frame.theta_rad = enc.theta_rad;
  frame.cell_force_n = cell_line_[static_cast<std::size_t>(cell_.pushed % cell_line_.size())];
  if (spec_.velocity == VelocitySource::engine) {
    frame.theta_dot_radps = enc.theta_dot_radps;
    return;
  }
  // The velocity the robot would have: (θ_k − θ_{k−1}) / T of the angle it measures, 0 at the
  // first tick; optionally low-passed like the cells, y_k = y_{k−1} + (1 − e^{−2π f_v T})(v_k − y_{k−1}).
  for (std::size_t j = 0; j < joints_; ++j) {
    const double v = tick == 0 ? 0.0 : (enc.theta_rad[j] - last_theta_[j]) / timing_.control_period_s;
    last_theta_[j] = enc.theta_rad[j];
    if (velocity_alpha_ > 0.0) {
      velocity_lp_[j] += velocity_alpha_ * (v - velocity_lp_[j]);
      frame.theta_dot_radps[j] = velocity_lp_[j];
    } else {
      frame.theta_dot_radps[j] = v;
    }
  }
}

void SensorModel::sample(const SensorFrame& frame, bool encoders, bool cells) noexcept {
  if (!active_ || enc_line_.empty() || cell_line_.empty()) return;
  // The sample between tick k−1 and tick k carries the index k (ticks_ after tick k−1's apply).
  if (encoders && enc_.remainder > 0) push_encoders(frame, ticks_);
  if (cells && cell_.remainder > 0) push_cells(frame, ticks_);
}

}  // namespace zmpctl
