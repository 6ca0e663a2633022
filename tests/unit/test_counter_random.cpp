// Counter-based random draws (zmpctl/host/counter_random.hpp): the mixing function against the
// published SplitMix64 sequence, the uniform draws' range and moments, the Box-Muller normal's
// moments, and independence from the order of the draws.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "zmpctl/host/counter_random.hpp"

namespace cr = zmpctl::counter_random;

TEST_CASE("counter_random::mix is SplitMix64's output function: its published sequence from state 0") {
  // SplitMix64 (Steele, Lea, Flood 2014; the reference generator of xoshiro's authors) from state
  // 0 outputs mix(k * golden) for k = 1, 2, 3: mix adds the golden gamma before mixing.
  constexpr std::uint64_t golden = 0x9E3779B97F4A7C15ull;
  CHECK(cr::mix(0) == 0xE220A8397B1DCDAFull);
  CHECK(cr::mix(golden) == 0x6E789E6AA1B965F4ull);
  CHECK(cr::mix(2 * golden) == 0x06C45D188009454Full);
}

TEST_CASE("counter_random::uniform: in [0, 1), mean 1/2 and variance 1/12, a pure function of (seed, index, draw)") {
  constexpr int n = 200000;
  double sum = 0.0, sum2 = 0.0, lo = 1.0, hi = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = cr::uniform(7, static_cast<std::uint64_t>(i), 3, 64);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  CHECK(lo >= 0.0);
  CHECK(hi < 1.0);
  // Standard errors: sqrt(1/12/n) = 6.5e-4 for the mean, sqrt((1/80 - 1/144)/n) = 1.7e-4 for the variance; 5 of each.
  CHECK(std::abs(mean - 0.5) < 5 * 6.5e-4);
  CHECK(std::abs(var - 1.0 / 12.0) < 5 * 1.7e-4);
  // Drawing in another order gives the same numbers; another stride another stream.
  CHECK(cr::uniform(7, 123, 3, 64) == cr::uniform(7, 123, 3, 64));
  CHECK(cr::uniform(7, 123, 3, 64) == cr::uniform(7, 0, 123 * 64 + 3, 64));
  CHECK(cr::uniform(7, 123, 3, 64) != cr::uniform(7, 123, 3, 256));
  CHECK(cr::uniform(7, 123, 3, 64) != cr::uniform(8, 123, 3, 64));
}

TEST_CASE("counter_random::gaussian: mean 0, variance 1, fourth moment 3 (the normal's)") {
  constexpr int n = 200000;
  double m1 = 0.0, m2 = 0.0, m4 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = cr::gaussian(11, static_cast<std::uint64_t>(i), 0, 256);
    REQUIRE(std::isfinite(x));
    m1 += x;
    m2 += x * x;
    m4 += x * x * x * x;
  }
  m1 /= n;
  m2 /= n;
  m4 /= n;
  // Standard errors: 1/sqrt(n) = 2.2e-3 (mean), sqrt(2/n) = 3.2e-3 (variance), sqrt(96/n) = 2.2e-2 (m4).
  CHECK(std::abs(m1) < 5 * 2.2e-3);
  CHECK(std::abs(m2 - 1.0) < 5 * 3.2e-3);
  CHECK(std::abs(m4 - 3.0) < 5 * 2.2e-2);
}
