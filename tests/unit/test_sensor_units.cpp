// The sensor model in physical units (host/sensor_model.hpp, docs/model.md "Sensing") against
// closed forms, driven the way the runner drives it (apply() at each tick, sample() S − r physics
// steps into a tick): a delay of d physics steps shows the signal of exactly d steps earlier, on
// each channel on its own; delay_ticks n is the same as n·T in seconds; the encoder quantum at the
// joint is 2π/(counts·N); the difference velocity of a ramp is its slope exactly; the filters reach
// 1 − e^{−1} at t = 1/(2π f_c); bias and drift are exact; refusals name their key; no allocation.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>
#include <utility>
#include <vector>

#include "test_support.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/host/sensor_model.hpp"

using namespace zmpctl;

namespace {
constexpr std::size_t kS = 4;                        // physics steps per tick
constexpr double kH = 2.5e-4;                        // physics step
constexpr double kT = static_cast<double>(kS) * kH;  // control period 1 ms
const SensorTiming kTiming{kT, kH, kS};

/// Three plain joints (no actuator), two cells.
std::vector<Joint> plain_joints(std::size_t n = 3) { return std::vector<Joint>(n); }

/// The "true" signals at physics step n: distinct per channel, never repeating.
double theta_at(std::size_t n, std::size_t j) {
  return 0.1 * std::sin(0.013 * static_cast<double>(n)) + 0.01 * static_cast<double>(j);
}
double rate_at(std::size_t n, std::size_t j) {
  return std::cos(0.017 * static_cast<double>(n)) + static_cast<double>(j);
}
double force_at(std::size_t n, std::size_t k) {
  return 100.0 + 10.0 * std::sin(0.011 * static_cast<double>(n)) + static_cast<double>(k);
}

SensorFrame frame_at_step(std::size_t n) {
  SensorFrame f;
  f.t_s = static_cast<double>(n) * kH;
  f.sequence = n;
  for (std::size_t j = 0; j < 3; ++j) {
    f.theta_rad[j] = theta_at(n, j);
    f.theta_dot_radps[j] = rate_at(n, j);
  }
  for (std::size_t k = 0; k < 2; ++k) f.cell_force_n[k] = force_at(n, k);
  f.status = kSensorSimulated;
  return f;
}

/// Run @p m over @p ticks ticks as the runner does, the true frames from @p truth; @p seen gets
/// each tick's frame after apply().
void drive(SensorModel& m, std::size_t ticks, const std::function<SensorFrame(std::size_t)>& truth,
           const std::function<void(std::size_t, const SensorFrame&)>& seen) {
  for (std::size_t k = 0; k < ticks; ++k) {
    SensorFrame f = truth(k * kS);
    m.apply(f);
    seen(k, f);
    for (std::size_t i = 0; i < kS; ++i) {
      const std::size_t done = i + 1;
      if (done == m.encoder_sample_after() || done == m.cell_sample_after())
        m.sample(truth(k * kS + done), done == m.encoder_sample_after(), done == m.cell_sample_after());
    }
  }
}
}  // namespace

TEST_CASE("sensor delays in physics steps: each channel sees the signal of exactly d steps earlier") {
  for (std::size_t d_enc : {0u, 1u, 3u, 4u, 5u, 9u, 12u}) {
    for (std::size_t d_cell : {0u, 2u, 7u}) {
      CAPTURE(d_enc);
      CAPTURE(d_cell);
      SensorSpec spec;
      spec.encoder_delay_s = static_cast<double>(d_enc) * kH;
      spec.cell_delay_s = static_cast<double>(d_cell) * kH;
      const auto joints = plain_joints();
      SensorModel m(spec, joints, 2, kTiming, "s.json");
      CHECK(m.encoder_delay_steps() == d_enc);
      CHECK(m.cell_delay_steps() == d_cell);
      CHECK(m.encoder_sample_after() == (d_enc % kS == 0 ? 0 : kS - d_enc % kS));
      drive(m, 40, frame_at_step, [&](std::size_t k, const SensorFrame& f) {
        const std::size_t n = k * kS;
        // Before the run's first measurement is d steps old, the first one is repeated.
        const std::size_t ne = n >= d_enc ? n - d_enc : 0, nc = n >= d_cell ? n - d_cell : 0;
        for (std::size_t j = 0; j < 3; ++j) {
          CHECK(f.theta_rad[j] == theta_at(ne, j));
          CHECK(f.theta_dot_radps[j] == rate_at(ne, j));  // the engine's rate, delayed with the angle
        }
        for (std::size_t c = 0; c < 2; ++c) CHECK(f.cell_force_n[c] == force_at(nc, c));
        CHECK(f.t_s == static_cast<double>(n) * kH);  // time and sequence stay the current frame's
        CHECK(f.sequence == n);
      });
    }
  }
}

TEST_CASE("delay_ticks n is the same as encoder_delay_s = cell_delay_s = n control periods") {
  SensorSpec ticks;
  ticks.delay_ticks = 3;
  ticks.encoder_noise_rad = 0.001;
  ticks.cell_noise_n = 0.2;
  SensorSpec seconds = ticks;
  seconds.delay_ticks = 0;
  seconds.encoder_delay_s = 3 * kT;
  seconds.cell_delay_s = 3 * kT;
  const auto joints = plain_joints();
  SensorModel a(ticks, joints, 2, kTiming, "s.json"), b(seconds, joints, 2, kTiming, "s.json");
  CHECK(a.encoder_delay_steps() == 12);
  CHECK(b.encoder_delay_steps() == 12);
  std::vector<SensorFrame> fa, fb;
  drive(a, 50, frame_at_step, [&](std::size_t, const SensorFrame& f) { fa.push_back(f); });
  drive(b, 50, frame_at_step, [&](std::size_t, const SensorFrame& f) { fb.push_back(f); });
  REQUIRE(fa.size() == fb.size());
  for (std::size_t i = 0; i < fa.size(); ++i) CHECK(std::memcmp(&fa[i], &fb[i], sizeof(SensorFrame)) == 0);
}

TEST_CASE("a delay that is not a whole number of physics steps is refused with the nearest valid values") {
  const auto joints = plain_joints();
  SensorSpec spec;
  spec.encoder_delay_s = 0.0003;  // 1.2 steps of 0.25 ms
  try {
    SensorModel m(spec, joints, 2, kTiming, "s.json");
    FAIL("expected a ConfigError");
  } catch (const ConfigError& e) {
    REQUIRE(e.issues().size() == 1);
    const ConfigIssue& i = e.issues()[0];
    CHECK(i.file == "s.json");
    CHECK(i.pointer == "/sensors/encoder_delay_s");
    CHECK(i.message.find("0.00025 s") != std::string::npos);  // names the physics step
    CHECK(i.hint == "the nearest valid values are 0.00025 s and 0.0005 s");
  }
  spec.encoder_delay_s = -1.0;
  spec.cell_delay_s = 0.00101;
  CHECK_THROWS_AS(SensorModel(spec, joints, 2, kTiming, "s.json"), ConfigError);
  // Both forms of a delay at once.
  spec.cell_delay_s = 0.001;
  spec.delay_ticks = 2;
  try {
    SensorModel m(spec, joints, 2, kTiming, "s.json");
    FAIL("expected a ConfigError");
  } catch (const ConfigError& e) {
    CHECK(e.issues().at(0).pointer == "/sensors/delay_ticks");
  }
  // A delay in seconds needs a physics step.
  spec.delay_ticks = 0;
  CHECK_THROWS_AS(SensorModel(spec, joints, 2, SensorTiming{kT, 0.0, 1}, "s.json"), ConfigError);
}

TEST_CASE("the encoder quantum at the joint is 2 pi / (counts * N), zero reads zero") {
  std::vector<Joint> joints = plain_joints();
  joints[1].has_actuator = true;
  joints[1].actuator.gear_ratio = 100.0;
  joints[2].has_actuator = true;
  joints[2].actuator.gear_ratio = 50.0;
  joints[2].actuator.encoder_counts_per_rev = 1000.0;
  SensorSpec spec;
  spec.encoder_counts_per_rev = 4096.0;
  SensorModel m(spec, joints, 2, kTiming, "s.json");
  const double two_pi = 6.283185307179586;
  CHECK(m.encoder_quantum_rad(0) == doctest::Approx(two_pi / 4096.0).epsilon(1e-15));
  CHECK(m.encoder_quantum_rad(1) == doctest::Approx(two_pi / 409600.0).epsilon(1e-15));
  CHECK(m.encoder_quantum_rad(2) == doctest::Approx(two_pi / 204800.0).epsilon(1e-15));  // the scenario's counts win
  SensorFrame f{};
  f.theta_rad = {0.0, 0.0123456, -0.0123456};
  m.apply(f);
  CHECK(f.theta_rad[0] == 0.0);
  // 0.0123456 rad at 409600 counts/turn: 804.81 counts → 805.
  CHECK(f.theta_rad[1] == doctest::Approx(805.0 * two_pi / 409600.0).epsilon(1e-14));
  CHECK(f.theta_rad[2] == doctest::Approx(-402.0 * two_pi / 204800.0).epsilon(1e-14));  // −402.4 → −402

  // Without the scenario's counts the robot's own encoder applies (2π/(1000·50)); otherwise the
  // scenario's quantum; a robot backend (robot_encoders false) leaves its angles alone.
  SensorSpec none;
  none.encoder_quantum_rad = 0.001;
  SensorModel r(none, joints, 2, kTiming, "s.json");
  CHECK(r.encoder_quantum_rad(2) == doctest::Approx(two_pi / 50000.0).epsilon(1e-15));
  CHECK(r.encoder_quantum_rad(0) == 0.001);
  SensorModel bare(SensorSpec{}, joints, 2, kTiming, "s.json");
  CHECK(bare.active());  // the robot's encoders alone make the model active
  SensorModel real(SensorSpec{}, joints, 2, kTiming, "s.json", false);
  CHECK_FALSE(real.active());
}

TEST_CASE("difference velocity: a ramp's slope exactly, 0 at the first tick, and its filter 63 % at 1/(2 pi f)") {
  const double T = 0x1p-10;  // a binary control period, so that the ramp's samples are exact
  const SensorTiming timing{T, T / 4, 4};
  const auto joints = plain_joints(1);
  SensorSpec spec;
  spec.velocity = VelocitySource::difference;
  SensorModel m(spec, joints, 0, timing, "s.json");
  for (int k = 0; k < 50; ++k) {
    SensorFrame f{};
    f.theta_rad[0] = 0.25 + k * 0x1p-12;  // slope 2^-12 / 2^-10 = 0.25 rad/s
    f.theta_dot_radps[0] = 99.0;          // the engine's rate is not used
    m.apply(f);
    CHECK(f.theta_dot_radps[0] == (k == 0 ? 0.0 : 0.25));
  }
  // Filtered: a ramp from tick 1 on is a velocity step 0 → b, y_k = b(1 − e^{−2π f k T}).
  const SensorTiming ms{1e-3, 2.5e-4, 4};
  spec.velocity_filter_hz = 1.0 / (2.0 * std::numbers::pi * 0.02);  // time constant 20 ms
  SensorModel lp(spec, joints, 0, ms, "s.json");
  for (int k = 0; k <= 60; ++k) {
    SensorFrame f{};
    f.theta_rad[0] = 0.5 * k * 1e-3;  // 0.5 rad/s from tick 0: v_1 = 0.5
    lp.apply(f);
    const double expect = k == 0 ? 0.0 : 0.5 * (1.0 - std::exp(-k * 1e-3 / 0.02));
    CHECK(std::abs(f.theta_dot_radps[0] - expect) < 1e-12);
    if (k == 20) CHECK(std::abs(f.theta_dot_radps[0] - 0.5 * 0.6321205588285577) < 1e-12);
  }
  // The difference of a delayed, quantised angle: one count per tick at most, in counts / T.
  SensorSpec q;
  q.velocity = VelocitySource::difference;
  q.encoder_quantum_rad = 0.001;
  q.encoder_delay_s = 0.003;
  SensorModel qm(q, joints, 0, ms, "s.json");
  for (int k = 0; k < 40; ++k) {
    SensorFrame f{};
    f.theta_rad[0] = 0.00037 * k;
    qm.apply(f);
    const double seen = 0.001 * std::round(0.00037 * std::max(0, k - 3) / 0.001);
    const double before = 0.001 * std::round(0.00037 * std::max(0, k - 4) / 0.001);
    CHECK(std::abs(f.theta_rad[0] - seen) < 1e-15);
    if (k > 0) CHECK(std::abs(f.theta_dot_radps[0] - (seen - before) / 1e-3) < 1e-9);
  }
}

TEST_CASE("load cells: the anti-alias filter reaches 63 % at 1/(2 pi f_c); bias and drift exact") {
  const auto joints = plain_joints(1);
  SensorSpec spec;
  spec.cell_filter_hz = 1.0 / (2.0 * std::numbers::pi * 0.02);  // 20 ms
  SensorModel m(spec, joints, 2, kTiming, "s.json");
  for (int k = 0; k <= 60; ++k) {
    SensorFrame f{};
    f.cell_force_n[0] = k == 0 ? 0.0 : 200.0;  // the first sample starts the filter: a step at tick 1
    f.cell_force_n[1] = 50.0;                  // constant from the start: no transient
    m.apply(f);
    CHECK(std::abs(f.cell_force_n[0] - 200.0 * (1.0 - std::exp(-k * kT / 0.02))) < 1e-10);
    if (k == 20) CHECK(std::abs(f.cell_force_n[0] - 200.0 * 0.6321205588285577) < 1e-10);
    CHECK(f.cell_force_n[1] == 50.0);
  }
  // Bias and drift: f + b + ḃ·t, t the measurement's time; with a delay of 3 physics steps
  // (a sample between ticks) the drift is that of 3 steps earlier.
  SensorSpec bd;
  bd.cell_bias_n = 1.5;
  bd.cell_drift_n_per_s = 0.25;
  bd.cell_delay_s = 3 * kH;
  SensorModel b(bd, joints, 2, kTiming, "s.json");
  CHECK(b.cell_sample_after() == 1);
  drive(
      b, 100,
      [](std::size_t) {
        SensorFrame f{};
        f.cell_force_n[0] = 10.0;
        f.cell_force_n[1] = 20.0;
        return f;
      },
      [&](std::size_t k, const SensorFrame& f) {
        const double t = k == 0 ? 0.0 : static_cast<double>(k) * kT - 3 * kH;
        CHECK(std::abs(f.cell_force_n[0] - (10.0 + 1.5 + 0.25 * t)) < 1e-12);
        CHECK(std::abs(f.cell_force_n[1] - (20.0 + 1.5 + 0.25 * t)) < 1e-12);
      });
}

TEST_CASE("a drawn cell bias: once per cell within +-b, a function of the seed") {
  const auto joints = plain_joints(1);
  SensorSpec spec;
  spec.cell_bias_n = 2.0;
  spec.cell_bias_drawn = true;
  spec.seed = 11;
  SensorModel m(spec, joints, 4, kTiming, "s.json");
  std::array<double, 4> bias{};
  for (std::size_t k = 0; k < 4; ++k) {
    bias[k] = m.cell_bias_n(k);
    CHECK(std::abs(bias[k]) <= 2.0);
  }
  CHECK(bias[0] != bias[1]);
  CHECK(bias[2] != bias[3]);
  for (int tick = 0; tick < 5; ++tick) {
    SensorFrame f{};
    f.cell_force_n = {1.0, 2.0, 3.0, 4.0};
    m.apply(f);
    for (std::size_t k = 0; k < 4; ++k) CHECK(f.cell_force_n[k] == static_cast<double>(k + 1) + bias[k]);
  }
  SensorModel same(spec, joints, 4, kTiming, "s.json");
  CHECK(same.cell_bias_n(3) == bias[3]);
  spec.seed = 12;
  SensorModel other(spec, joints, 4, kTiming, "s.json");
  CHECK(other.cell_bias_n(3) != bias[3]);
}

TEST_CASE("the sensor model in physical units allocates nothing per tick") {
  const auto joints = plain_joints();
  SensorSpec spec;
  spec.encoder_noise_rad = 1e-4;
  spec.encoder_counts_per_rev = 8192;
  spec.encoder_delay_s = 5 * kH;
  spec.cell_delay_s = 2 * kH;
  spec.cell_noise_n = 0.1;
  spec.cell_bias_n = 0.5;
  spec.cell_bias_drawn = true;
  spec.cell_drift_n_per_s = 0.01;
  spec.cell_filter_hz = 30.0;
  spec.velocity = VelocitySource::difference;
  spec.velocity_filter_hz = 40.0;
  SensorModel m(spec, joints, 2, kTiming, "s.json");
  static_assert(noexcept(m.apply(std::declval<SensorFrame&>())));
  static_assert(noexcept(m.sample(std::declval<const SensorFrame&>(), true, true)));
  std::array<SensorFrame, 3000> truth{};
  for (std::size_t n = 0; n < truth.size(); ++n) truth[n] = frame_at_step(n);
  test::AllocationCounter count;
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < truth.size() / kS; ++k) {
    SensorFrame f = truth[k * kS];
    m.apply(f);
    sum += f.theta_dot_radps[0] + f.cell_force_n[1];
    for (std::size_t i = 1; i <= kS; ++i)
      if (i == m.encoder_sample_after() || i == m.cell_sample_after())
        m.sample(truth[k * kS + i], i == m.encoder_sample_after(), i == m.cell_sample_after());
  }
  m.reset();
  CHECK(count.count() == 0);
  CHECK(std::isfinite(sum));
}
