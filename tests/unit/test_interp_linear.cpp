// Interpolator "linear" through the real loader: endpoints, continuity, the POS ankle profile
// of paper Sec. V-B / docs/model.md §4, then_rate, analytic rate, no allocation, schema.
#include <doctest/doctest.h>

#include <cmath>

#include "interp_test_helpers.hpp"
#include "plugin_schema_check.hpp"

using zmpctl::test::fd_rate;
using zmpctl::test::make_interpolator;

TEST_CASE("linear: descriptor and schema") { zmpctl::test::check_plugin_descriptor("linear", "interpolator"); }

TEST_CASE("linear: endpoints and continuity of to / hold / delta segments") {
  auto in = make_interpolator(
      "linear",
      {{"segments", {{{"to", 1.0}, {"duration_s", 2.0}}, {{"hold_s", 1.0}}, {{"delta", -0.5}, {"duration_s", 1.0}}}}});
  const double t0 = 3.0, y0 = 0.2;
  in->start(t0, y0);
  CHECK(in->sample(t0 - 1.0).value == doctest::Approx(y0));
  CHECK(in->sample(t0).value == doctest::Approx(y0));
  CHECK(in->sample(t0 + 1.0).value == doctest::Approx(0.6));  // halfway from 0.2 to 1
  CHECK(in->sample(t0 + 1.0).rate == doctest::Approx(0.4));   // 0.8 / 2 s
  CHECK(in->sample(t0 + 2.0).value == doctest::Approx(1.0));
  CHECK(in->sample(t0 + 2.5).value == doctest::Approx(1.0));
  CHECK(in->sample(t0 + 2.5).rate == 0.0);
  CHECK(in->sample(t0 + 3.5).value == doctest::Approx(0.75));
  CHECK(in->sample(t0 + 3.5).rate == doctest::Approx(-0.5));
  CHECK(in->sample(t0 + 4.0).value == doctest::Approx(0.5));
  CHECK(in->sample(t0 + 100.0).value == doctest::Approx(0.5));
  CHECK(in->sample(t0 + 100.0).rate == 0.0);
  for (double tb : {t0, t0 + 2.0, t0 + 3.0, t0 + 4.0}) {
    INFO("boundary t = " << tb);
    CHECK(std::abs(in->sample(tb + 1e-9).value - in->sample(tb - 1e-9).value) < 1e-8);
  }
  CHECK_FALSE(in->finished(t0 + 3.999));
  CHECK(in->finished(t0 + 4.0));
  // Re-anchoring moves the whole profile ("to" stays absolute, "delta" relative).
  in->start(10.0, -1.0);
  CHECK(in->sample(11.0).value == doctest::Approx(0.0));
  CHECK(in->sample(14.0).value == doctest::Approx(0.5));
}

TEST_CASE("linear: POS ankle profile, -0.2 rad in 3 s, hold 2 s, +0.2 rad in 3 s") {
  // docs/model.md §4 "POS": θ_SA(t_SS) − 0.2·a(t'), a ramps 0→1 in 3 s, holds 2 s, returns in 3 s.
  auto in = make_interpolator(
      "linear", {{"segments",
                  {{{"delta", -0.2}, {"duration_s", 3.0}}, {{"hold_s", 2.0}}, {{"delta", 0.2}, {"duration_s", 3.0}}}}});
  const double t0 = 4.144,
               th0 = 0.3398;  // lift-off time (docs/model.md §4.3) and a start angle (D1's settled θ_RA, §3.3)
  in->start(t0, th0);
  auto a = [](double tp) {  // the ramp a(t') written out by hand
    if (tp <= 0) return 0.0;
    if (tp < 3) return tp / 3.0;
    if (tp < 5) return 1.0;
    if (tp < 8) return 1.0 - (tp - 5.0) / 3.0;
    return 0.0;
  };
  for (double tp : {0.0, 0.7, 1.5, 2.99, 3.0, 4.0, 5.0, 6.5, 7.9, 8.0, 12.0}) {
    INFO("t' = " << tp);
    CHECK(in->sample(t0 + tp).value == doctest::Approx(th0 - 0.2 * a(tp)).epsilon(1e-12));
  }
  CHECK(in->sample(t0 + 1.0).rate == doctest::Approx(-0.2 / 3.0));
  CHECK(in->sample(t0 + 4.0).rate == 0.0);
  CHECK(in->sample(t0 + 6.0).rate == doctest::Approx(0.2 / 3.0));
  CHECK_FALSE(in->finished(t0 + 7.9));
  CHECK(in->finished(t0 + 8.0));
}

TEST_CASE("linear: then_rate without blending continues at the rate after the last segment") {
  auto in = make_interpolator("linear", {{"segments", {{{"delta", 1.0}, {"duration_s", 1.0}}}}, {"then_rate", 0.25}});
  in->start(0.0, 0.0);
  CHECK(in->sample(1.0).value == doctest::Approx(1.0));
  CHECK(in->sample(3.0).value == doctest::Approx(1.5));
  CHECK(in->sample(3.0).rate == doctest::Approx(0.25));
  CHECK(in->finished(1.0));
}

TEST_CASE("linear: analytic rate matches the finite difference; sample() allocates nothing") {
  auto in = make_interpolator(
      "linear", {{"segments", {{{"to", 0.05}, {"duration_s", 5.0}}, {{"delta", -0.02}, {"duration_s", 0.5}}}},
                 {"then_rate", 0.01},
                 {"then_tau_s", 0.3}});
  in->start(1.0, 0.01);
  for (double t : {1.3, 2.0, 4.9, 5.8, 6.2, 7.0, 9.0}) {
    INFO("t = " << t);
    CHECK(in->sample(t).rate == doctest::Approx(fd_rate(*in, t)).epsilon(1e-6));
  }
  double sum = 0.0;
  zmpctl::test::AllocationCounter alloc;
  for (int i = 0; i < 10000; ++i) sum += in->sample(1e-3 * i).value + (in->finished(1e-3 * i) ? 1.0 : 0.0);
  CHECK(alloc.count() == 0);
  CHECK(std::isfinite(sum));
}

TEST_CASE("linear: the loader rejects a segment without a duration (schema)") {
  CHECK_THROWS_AS(make_interpolator("linear", {{"segments", {{{"to", 1.0}}}}}), zmpctl::ConfigError);
  CHECK_THROWS_AS(make_interpolator("linear", {{"segments", {{{"delta", 1.0}, {"duration_s", 0.0}}}}}),
                  zmpctl::ConfigError);
  CHECK_THROWS_AS(make_interpolator("linear", {{"segmnts", nlohmann::json::array()}}), zmpctl::ConfigError);
}
