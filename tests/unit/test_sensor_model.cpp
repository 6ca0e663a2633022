// The simulated backends' sensor model (host/sensor_model.hpp) against independent numbers: the
// sample standard deviation of the noise within its statistical tolerance, quantisation to exact
// multiples of the quantum, a delay of k ticks shifting a step by exactly k ticks, the same
// seed giving the same frames, and the default (off) leaving every frame as it was.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "zmpctl/host/sensor_model.hpp"

using namespace zmpctl;

namespace {
SensorFrame frame_at(double t, double theta, double force) {
  SensorFrame f;
  f.t_s = t;
  f.sequence = static_cast<std::uint64_t>(std::llround(t * 1e4));
  for (std::size_t j = 0; j < 4; ++j) {
    f.theta_rad[j] = theta + 0.1 * static_cast<double>(j);
    f.theta_dot_radps[j] = -theta;
  }
  for (std::size_t k = 0; k < 4; ++k) f.cell_force_n[k] = force + static_cast<double>(k);
  f.status = kSensorSimulated;
  return f;
}

struct Moments {
  double mean = 0.0, sd = 0.0;
};
Moments moments(const std::vector<double>& x) {
  Moments m;
  for (double v : x) m.mean += v;
  m.mean /= static_cast<double>(x.size());
  for (double v : x) m.sd += (v - m.mean) * (v - m.mean);
  m.sd = std::sqrt(m.sd / static_cast<double>(x.size() - 1));
  return m;
}
}  // namespace

TEST_CASE("encoder and load-cell noise: sample mean and standard deviation within their statistical tolerance") {
  SensorSpec spec;
  spec.encoder_noise_rad = 0.002;
  spec.cell_noise_n = 0.3;
  spec.seed = 12345;
  SensorModel m(spec, 4, 4);
  constexpr std::size_t n = 40000;
  std::vector<std::vector<double>> theta(4), cell(4);
  for (std::size_t i = 0; i < n; ++i) {
    SensorFrame f = frame_at(static_cast<double>(i) * 1e-4, 0.5, 10.0);
    m.apply(f);
    for (std::size_t j = 0; j < 4; ++j) theta[j].push_back(f.theta_rad[j] - (0.5 + 0.1 * static_cast<double>(j)));
    for (std::size_t k = 0; k < 4; ++k) cell[k].push_back(f.cell_force_n[k] - (10.0 + static_cast<double>(k)));
    CHECK_FALSE(f.theta_dot_radps[0] != -0.5);  // rates pass through (noise on the angle only)
  }
  // Gaussian: the sample mean has sd sigma/sqrt(n), the sample sd sigma/sqrt(2n); 5 of them.
  auto check = [&](const std::vector<double>& x, double sigma) {
    const Moments mo = moments(x);
    CHECK(std::abs(mo.mean) < 5.0 * sigma / std::sqrt(static_cast<double>(n)));
    CHECK(std::abs(mo.sd - sigma) < 5.0 * sigma / std::sqrt(2.0 * static_cast<double>(n)));
  };
  for (std::size_t j = 0; j < 4; ++j) check(theta[j], spec.encoder_noise_rad);
  for (std::size_t k = 0; k < 4; ++k) check(cell[k], spec.cell_noise_n);
  // Channels are independent draws: the sample correlation of two joints' noise is ~0.
  double c = 0.0;
  for (std::size_t i = 0; i < n; ++i) c += theta[0][i] * theta[1][i];
  CHECK(std::abs(c / static_cast<double>(n) / (spec.encoder_noise_rad * spec.encoder_noise_rad)) <
        5.0 / std::sqrt(static_cast<double>(n)));
}

TEST_CASE("encoder quantisation: exact multiples of the quantum, within half a count, steps of one count") {
  SensorSpec spec;
  spec.encoder_quantum_rad = 2.0 * std::numbers::pi / 4096.0;  // a 4096-count encoder
  SensorModel m(spec, 4, 4);
  const double q = spec.encoder_quantum_rad;
  double last = NAN;
  int steps = 0;
  for (int i = 0; i <= 5000; ++i) {
    const double theta = -0.3 + 0.6 * i / 5000.0;
    SensorFrame f = frame_at(i * 1e-4, theta, 5.0);
    m.apply(f);
    const double counts = f.theta_rad[0] / q;
    CHECK(std::abs(counts - std::round(counts)) < 1e-9);  // k q for an integer k, to rounding
    CHECK(std::abs(f.theta_rad[0] - theta) <= 0.5 * q * (1.0 + 1e-12));
    if (!std::isnan(last) && f.theta_rad[0] != last) {
      CHECK(std::round((f.theta_rad[0] - last) / q) == 1.0);
      ++steps;
    }
    last = f.theta_rad[0];
    CHECK(f.cell_force_n[0] == 5.0);  // cells untouched without cell noise
  }
  // 0.6 rad of travel: floor(0.6 / q) or one more counts crossed.
  CHECK(steps >= static_cast<int>(std::floor(0.6 / q)));
  CHECK(steps <= static_cast<int>(std::floor(0.6 / q)) + 1);
}

TEST_CASE("a delay of k ticks shifts a recorded step by exactly k ticks; time and status are the current frame's") {
  for (std::uint64_t k : {1u, 7u, 250u}) {
    CAPTURE(k);
    SensorSpec spec;
    spec.delay_ticks = k;
    SensorModel m(spec, 4, 4);
    const int step_at = 300;
    int seen_at = -1;
    for (int i = 0; i < 1000; ++i) {
      const double t = i * 1e-4;
      SensorFrame f = frame_at(t, i >= step_at ? 1.0 : 0.0, i >= step_at ? 20.0 : 0.0);
      m.apply(f);
      CHECK(f.t_s == t);
      CHECK(f.status == kSensorSimulated);
      if (seen_at < 0 && f.theta_rad[0] == 1.0) {
        seen_at = i;
        CHECK(f.cell_force_n[0] == 20.0);
        CHECK(f.theta_dot_radps[0] == -1.0);
      }
    }
    CHECK(seen_at == step_at + static_cast<int>(k));
  }
  // Before k ticks have passed, the first measurement is repeated; reset() starts again.
  SensorSpec spec;
  spec.delay_ticks = 3;
  SensorModel m(spec, 4, 4);
  for (int pass = 0; pass < 2; ++pass) {
    m.reset();
    for (int i = 0; i < 6; ++i) {
      SensorFrame f = frame_at(i * 1e-4, 0.01 * (i + 1), 0.0);
      m.apply(f);
      CHECK(f.theta_rad[0] == doctest::Approx(i < 3 ? 0.01 : 0.01 * (i - 2)).epsilon(1e-15));
    }
  }
}

TEST_CASE("the noise is a function of the seed: the same seed the same frames, another seed others") {
  auto run = [](std::uint64_t seed) {
    SensorSpec spec;
    spec.encoder_noise_rad = 0.01;
    spec.cell_noise_n = 1.0;
    spec.seed = seed;
    SensorModel m(spec, 4, 4);
    std::vector<double> out;
    for (int i = 0; i < 100; ++i) {
      SensorFrame f = frame_at(i * 1e-4, 0.0, 0.0);
      m.apply(f);
      out.push_back(f.theta_rad[2]);
      out.push_back(f.cell_force_n[3]);
    }
    return out;
  };
  CHECK(run(7) == run(7));
  CHECK(run(7) != run(8));
}

TEST_CASE("the default sensor model is off and leaves every frame byte for byte as it was") {
  const SensorSpec spec;
  CHECK_FALSE(spec.active());
  SensorModel m(spec, 4, 4);
  for (int i = 0; i < 10; ++i) {
    const SensorFrame in = frame_at(i * 1e-4, 0.1 * i, 3.0 * i);
    SensorFrame f = in;
    m.apply(f);
    CHECK(std::memcmp(&f, &in, sizeof f) == 0);
  }
}
