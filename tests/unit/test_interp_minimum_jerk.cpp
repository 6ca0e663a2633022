// Interpolator "minimum_jerk" through the real loader: endpoints, zero velocity and
// acceleration at segment ends (numerically), the closed form, analytic rate, no allocation.
#include <doctest/doctest.h>

#include <cmath>

#include "interp_test_helpers.hpp"
#include "plugin_schema_check.hpp"

using zmpctl::test::fd_accel;
using zmpctl::test::fd_rate;
using zmpctl::test::make_interpolator;

TEST_CASE("minimum_jerk: descriptor and schema") {
  zmpctl::test::check_plugin_descriptor("minimum_jerk", "interpolator");
}

TEST_CASE("minimum_jerk: endpoints, closed form and zero velocity/acceleration at the ends") {
  auto in = make_interpolator(
      "minimum_jerk", {{"segments", {{{"to", 0.5}, {"duration_s", 2.0}}, {{"delta", -1.5}, {"duration_s", 3.0}}}}});
  const double t0 = 1.0, y0 = -0.1;
  in->start(t0, y0);
  CHECK(in->sample(t0).value == doctest::Approx(y0));
  CHECK(in->sample(t0 + 2.0).value == doctest::Approx(0.5));
  CHECK(in->sample(t0 + 5.0).value == doctest::Approx(-1.0));
  CHECK(in->sample(t0 + 9.0).value == doctest::Approx(-1.0));
  // Closed form y0 + Δ(10s³ − 15s⁴ + 6s⁵) written out independently.
  for (double s : {0.1, 0.25, 0.5, 0.8}) {
    const double expect = y0 + 0.6 * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5));
    CHECK(in->sample(t0 + 2.0 * s).value == doctest::Approx(expect).epsilon(1e-12));
  }
  // Velocity and acceleration vanish at every segment end (numerically, from both sides).
  const double h = 1e-5;
  for (double tb : {t0, t0 + 2.0, t0 + 5.0}) {
    INFO("boundary t = " << tb);
    for (double side : {-1.0, 1.0}) {
      const double t = tb + side * 2.0 * h;
      CHECK(std::abs(fd_rate(*in, t, h)) < 1e-6);
      CHECK(std::abs(in->sample(t).rate) < 1e-6);
      CHECK(std::abs(fd_accel(*in, t, h)) < 1e-3);
    }
  }
  // The peak rate of a minimum-jerk move is 1.875·Δ/T at the midpoint.
  CHECK(in->sample(t0 + 1.0).rate == doctest::Approx(1.875 * 0.6 / 2.0));
}

TEST_CASE("minimum_jerk: analytic rate matches the finite difference; no allocation") {
  auto in = make_interpolator(
      "minimum_jerk",
      {{"segments", {{{"delta", 0.9}, {"duration_s", 5.0}}, {{"hold_s", 1.0}}, {{"delta", -0.9}, {"duration_s", 5.0}}}},
       {"then_rate", -0.1},
       {"then_tau_s", 0.5}});
  in->start(0.0, 1.57);
  for (double t : {0.3, 1.7, 2.5, 4.1, 5.5, 6.9, 8.0, 10.6, 11.5, 14.0}) {
    INFO("t = " << t);
    CHECK(in->sample(t).rate == doctest::Approx(fd_rate(*in, t)).epsilon(1e-6));
  }
  double sum = 0.0;
  zmpctl::test::AllocationCounter alloc;
  for (int i = 0; i < 20000; ++i) sum += in->sample(1e-3 * i).rate;
  CHECK(alloc.count() == 0);
  CHECK(std::isfinite(sum));
}
