// The host's actuator signal chain (host/actuator_chain.hpp, model.hpp Actuator items 1–5) against
// closed forms: the first-order lag's exact exponential (63.2 % at t = lag_s), a transport delay
// of d steps shifting the input by exactly d steps, the D/A quantum 2·peak/2^bits by hand, the I²t
// limit cutting in at t* = −T ln(1 − (τ_c/τ)²), the speed–torque line's values, the efficiency,
// an ideal joint passing bit-identically, and step() allocating nothing.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "test_support.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/host/actuator_chain.hpp"

using namespace zmpctl;

namespace {
using Torques = std::array<double, kMaxJoints>;
constexpr double kH = 1e-3;  // physics step of every test here

/// A chain with joint 0 driven by @p a and joint 1 an ideal source (two joints in all).
ActuatorChain one_drive(const Actuator& a, double h = kH) {
  const std::array<Actuator, 2> acts{a, Actuator{}};
  const std::array<bool, 2> has{true, false};
  return ActuatorChain(acts, has, h, "robot.json");
}

/// Joint 0's output for a constant command @p tau at rate @p w (one step).
double once(ActuatorChain& c, double tau, double w = 0.0) {
  Torques cmd{}, rate{}, out{};
  cmd[0] = tau;
  rate[0] = w;
  c.step(cmd, rate, out);
  return out[0];
}
}  // namespace

TEST_CASE("actuator chain: a torque step through the lag follows 1 - exp(-t/lag) at every step, 63.2 % at t = lag") {
  Actuator a;
  a.lag_s = 0.01;  // 10 physics steps
  ActuatorChain c = one_drive(a);
  for (int n = 1; n <= 60; ++n) {
    const double y = once(c, 1.0);
    // The torque delivered during step n−1 is the lag's state at its end, t = n·h.
    CHECK(std::abs(y - (1.0 - std::exp(-n * kH / a.lag_s))) < 1e-12);
    if (n == 10) CHECK(std::abs(y - 0.6321205588285577) < 1e-12);  // 1 − e^{−1}
  }
  // The peak clamp acts on the lag's output, the lag itself stays linear: a command of twice the
  // peak reaches the peak at t = lag·ln 2 and is held there.
  a.peak_torque_nm = 5.0;
  ActuatorChain p = one_drive(a);
  for (int n = 1; n <= 30; ++n) {
    const double y = once(p, 10.0);
    const double free = 10.0 * (1.0 - std::exp(-n * kH / a.lag_s));
    if (n * kH < a.lag_s * std::log(2.0) - 1e-9) CHECK(std::abs(y - free) < 1e-12);
    else CHECK(y == 5.0);
  }
}

TEST_CASE("actuator chain: a delay of d physics steps shifts the input by exactly d steps, per joint") {
  Actuator slow, fast;
  slow.delay_s = 0.003;  // 3 steps
  fast.delay_s = 0.0;
  const std::array<Actuator, 2> acts{slow, fast};
  const std::array<bool, 2> has{true, true};
  ActuatorChain c(acts, has, kH, "robot.json");
  CHECK(c.delay_steps(0) == 3);
  CHECK(c.delay_steps(1) == 0);
  std::array<double, 40> in{};
  for (std::size_t k = 0; k < in.size(); ++k) in[k] = std::sin(0.7 * static_cast<double>(k)) * 3.0 + 0.1;
  for (int pass = 0; pass < 2; ++pass) {  // reset() gives the same run again
    for (std::size_t k = 0; k < in.size(); ++k) {
      Torques cmd{}, rate{}, out{};
      cmd[0] = in[k];
      cmd[1] = in[k];
      c.step(cmd, rate, out);
      CHECK(out[0] == (k >= 3 ? in[k - 3] : 0.0));  // zero torque before the first command arrives
      CHECK(out[1] == in[k]);
    }
    c.reset();
  }
}

TEST_CASE("actuator chain: a delay that is not a whole number of physics steps is a ConfigError naming its key") {
  Actuator a;
  a.delay_s = 0.0025;
  try {
    (void)one_drive(a);
    FAIL("expected a ConfigError");
  } catch (const ConfigError& e) {
    REQUIRE(e.issues().size() == 1);
    const ConfigIssue& i = e.issues()[0];
    CHECK(i.file == "robot.json");
    CHECK(i.pointer == "/joints/0/actuator/delay_s");
    CHECK(i.found == "0.0025");
    CHECK(i.hint == "use 0.002 or 0.003");
  }
  a.delay_s = 0.0;
  a.dac_bits = 12;  // no finite peak: no D/A range
  CHECK_THROWS_AS((void)one_drive(a), ConfigError);
}

TEST_CASE("actuator chain: the D/A quantum at 12 bits is 2*peak/4096, rounding to nearest and symmetric") {
  Actuator a;
  a.dac_bits = 12;
  a.peak_torque_nm = 10.0;
  ActuatorChain c = one_drive(a);
  CHECK(c.dac_quantum_nm(0) == 0.0048828125);  // 20 / 4096, exact in binary
  CHECK(once(c, 1.0) == 1.0009765625);         // 204.8 quanta → 205
  CHECK(once(c, -1.0) == -1.0009765625);
  CHECK(once(c, 0.00244140625) == 0.0048828125);  // half a quantum rounds away from zero, both ways
  CHECK(once(c, -0.00244140625) == -0.0048828125);
  CHECK(once(c, 0.002) == 0.0);
  CHECK(once(c, 3.0) == 2.998046875);  // 614.4 quanta → 614
}

TEST_CASE("actuator chain: the I2t limit cuts in at t* = -T ln(1 - (tau_c/tau)^2) from a cold start") {
  Actuator a;
  a.continuous_torque_nm = 2.0;
  a.thermal_time_constant_s = 0.5;
  ActuatorChain c = one_drive(a);
  const double tau = 3.0;
  const double t_star = -a.thermal_time_constant_s * std::log(1.0 - (2.0 / 3.0) * (2.0 / 3.0));  // 0.29389 s
  // The limit is decided on the state at the start of a step, x(k·h) = τ²(1 − e^{−k·h/T}).
  const int first_limited = static_cast<int>(std::ceil(t_star / kH));
  CHECK(first_limited == 294);
  for (int k = 0; k < 600; ++k) {
    const double y = once(c, tau);
    if (k < first_limited) {
      CHECK(y == tau);
      CHECK(std::abs(c.thermal_state_nm2(0) - tau * tau * (1.0 - std::exp(-(k + 1) * kH / 0.5))) < 1e-12);
    } else {
      CHECK(y == 2.0);  // the state then decays toward τ_c² from above: the limit holds
    }
  }
  // A command at the continuous limit never trips it (x → τ_c² from below).
  ActuatorChain d = one_drive(a);
  for (int k = 0; k < 3000; ++k) CHECK(once(d, 2.0) == 2.0);
}

TEST_CASE("actuator chain: the speed-torque line caps the torque only when driving") {
  Actuator a;
  a.peak_torque_nm = 10.0;
  a.no_load_speed_radps = 20.0;
  ActuatorChain c = one_drive(a);
  CHECK(once(c, 8.0, 5.0) == 7.5);      // 10·(1 − 5/20)
  CHECK(once(c, 8.0, 12.0) == 4.0);     // 10·(1 − 12/20)
  CHECK(once(c, -8.0, -10.0) == -5.0);  // driving backwards: 10·(1 − 10/20)
  CHECK(once(c, 8.0, -5.0) == 8.0);     // braking (τ·ω < 0): only the peak
  CHECK(once(c, 12.0, -5.0) == 10.0);
  CHECK(once(c, 8.0, 25.0) == 0.0);  // beyond the no-load speed the motor cannot drive
  CHECK(once(c, 8.0, 0.0) == 8.0);
}

TEST_CASE("actuator chain: the joint receives efficiency times the motor torque") {
  Actuator a;
  a.efficiency = 0.75;
  ActuatorChain c = one_drive(a);
  CHECK(once(c, 5.0) == 3.75);
  CHECK(once(c, -2.0) == -1.5);
}

TEST_CASE("actuator chain: a joint without an actuator passes its torque bit-identically") {
  Actuator a;
  a.lag_s = 0.02;
  a.dac_bits = 8;
  a.peak_torque_nm = 3.0;
  ActuatorChain c = one_drive(a);
  CHECK(c.active());
  const std::array<double, 5> odd{-0.0, 5e-324, 1.2345678901234567e300, -3.0000000000000004, 0.1};
  for (double v : odd) {
    Torques cmd{}, rate{}, out{};
    cmd.fill(v);
    c.step(cmd, rate, out);
    for (std::size_t j = 1; j < kMaxJoints; ++j) CHECK(std::memcmp(&out[j], &cmd[j], sizeof(double)) == 0);
  }
  // A robot without any actuator block: inactive, a pure copy.
  const RobotModel m = RobotModel::from_file(test::source_path("configs/robots/single_link_l002.json").string());
  ActuatorChain none(m, kH);
  CHECK_FALSE(none.active());
  Torques cmd{}, rate{}, out{};
  cmd.fill(-1.0 / 3.0);
  none.step(cmd, rate, out);
  CHECK(std::memcmp(out.data(), cmd.data(), sizeof(out)) == 0);
}

TEST_CASE("actuator chain: step() is noexcept and allocates nothing") {
  Actuator a;
  a.delay_s = 0.005;
  a.lag_s = 0.002;
  a.dac_bits = 14;
  a.peak_torque_nm = 20.0;
  a.continuous_torque_nm = 5.0;
  a.thermal_time_constant_s = 0.1;
  a.no_load_speed_radps = 10.0;
  a.efficiency = 0.9;
  ActuatorChain c = one_drive(a);
  Torques cmd{}, rate{}, out{};
  static_assert(noexcept(c.step(cmd, rate, out)));
  static_assert(noexcept(c.reset()));
  test::AllocationCounter count;
  for (int k = 0; k < 5000; ++k) {
    cmd[0] = 15.0 * std::sin(0.01 * k);
    rate[0] = 8.0 * std::cos(0.01 * k);
    c.step(cmd, rate, out);
  }
  c.reset();
  CHECK(count.count() == 0);
  CHECK(std::isfinite(out[0]));
}
