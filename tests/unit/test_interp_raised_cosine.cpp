// Interpolator "raised_cosine" through the real loader: midpoint, the docs/model.md §4 support-hip
// profile θ0 + 0.9·½(1 − cos(2π t'/10)), the seek after the profile (then_rate), analytic rate,
// no allocation.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "interp_test_helpers.hpp"
#include "plugin_schema_check.hpp"

using zmpctl::test::fd_rate;
using zmpctl::test::make_interpolator;

namespace {
constexpr double kPi = std::numbers::pi;
const nlohmann::json kHipSegments = {{{"delta", 0.9}, {"duration_s", 5.0}}, {{"delta", -0.9}, {"duration_s", 5.0}}};
}  // namespace

TEST_CASE("raised_cosine: descriptor and schema") {
  zmpctl::test::check_plugin_descriptor("raised_cosine", "interpolator");
}

TEST_CASE("raised_cosine: the midpoint is half way, ends have zero rate") {
  auto in = make_interpolator("raised_cosine", {{"segments", {{{"to", 0.05}, {"duration_s", 4.0}}}}});
  in->start(2.0, -0.01);
  CHECK(in->sample(4.0).value == doctest::Approx(0.02).epsilon(1e-12));  // (−0.01 + 0.05)/2
  CHECK(in->sample(4.0).rate == doctest::Approx(0.06 * kPi / 8.0));      // Δ·π/(2T)
  CHECK(in->sample(2.0).value == doctest::Approx(-0.01));
  CHECK(in->sample(6.0).value == doctest::Approx(0.05));
  CHECK(std::abs(in->sample(2.0 + 1e-9).rate) < 1e-8);
  CHECK(std::abs(in->sample(6.0 - 1e-9).rate) < 1e-8);
}

TEST_CASE("raised_cosine: reproduces the docs/model.md support-hip profile") {
  auto in = make_interpolator("raised_cosine", {{"segments", kHipSegments}});
  const double t_ss = 4.144,
               th0 = 1.910633;  // SS entry time (docs/model.md §4.3) and a start angle (D1's settled θ_RH, §3.3)
  in->start(t_ss, th0);
  for (double tp : {0.0, 0.4, 1.3, 2.5, 3.9, 5.0, 6.1, 6.7, 8.25, 9.0, 9.99, 10.0}) {
    INFO("t' = " << tp);
    const double expect = th0 + 0.9 * 0.5 * (1.0 - std::cos(2.0 * kPi * tp / 10.0));
    const double expect_rate = 0.9 * 0.5 * (2.0 * kPi / 10.0) * std::sin(2.0 * kPi * tp / 10.0);
    CHECK(in->sample(t_ss + tp).value == doctest::Approx(expect).epsilon(1e-12));
    CHECK(in->sample(t_ss + tp).rate == doctest::Approx(expect_rate).epsilon(1e-9));
  }
  CHECK(in->sample(t_ss + 12.0).value == doctest::Approx(th0));
  CHECK(in->sample(t_ss + 12.0).rate == 0.0);
  CHECK_FALSE(in->finished(t_ss + 9.999));
  CHECK(in->finished(t_ss + 10.0));
}

TEST_CASE("raised_cosine: then_rate seek keeps flexing at 0.1 rad/s blended in with 0.5 s") {
  // docs/model.md §4 REC "seek": after t' = 10 s keep flexing the support hip at 0.1 rad/s, the
  // reference velocity blended in with a 0.5 s time constant, until a guard (touchdown) fires.
  auto in = make_interpolator("raised_cosine", {{"segments", kHipSegments}, {"then_rate", -0.1}, {"then_tau_s", 0.5}});
  const double th0 = 1.2;
  in->start(0.0, th0);
  CHECK(in->sample(10.0).value == doctest::Approx(th0));
  CHECK(std::abs(in->sample(10.0).rate) < 1e-12);  // the seek starts from rest: rate continuous
  // Independent reference: integrate ṙ = (r_target − r)/τ, ẏ = r by RK4 from rest at t = 10 s.
  double y = th0, r = 0.0, t = 10.0;
  const double dt = 1e-4, r_target = -0.1, tau = 0.5;
  auto rdot = [&](double rr) { return (r_target - rr) / tau; };
  for (double check_at : {10.25, 10.5, 11.0, 12.0, 15.0}) {
    while (t < check_at - 0.5 * dt) {
      const double k1r = rdot(r), k1y = r;
      const double k2r = rdot(r + 0.5 * dt * k1r), k2y = r + 0.5 * dt * k1r;
      const double k3r = rdot(r + 0.5 * dt * k2r), k3y = r + 0.5 * dt * k2r;
      const double k4r = rdot(r + dt * k3r), k4y = r + dt * k3r;
      y += dt / 6.0 * (k1y + 2 * k2y + 2 * k3y + k4y);
      r += dt / 6.0 * (k1r + 2 * k2r + 2 * k3r + k4r);
      t += dt;
    }
    INFO("t = " << check_at);
    CHECK(in->sample(check_at).value == doctest::Approx(y).epsilon(1e-9));
    CHECK(in->sample(check_at).rate == doctest::Approx(r).epsilon(1e-9));
  }
  CHECK(in->sample(20.0).rate == doctest::Approx(-0.1).epsilon(1e-6));  // fully blended in
  // Closed form after the blend: y = y_e + r·(Δt − τ(1 − e^{−Δt/τ})).
  CHECK(in->sample(20.0).value == doctest::Approx(th0 - 0.1 * (10.0 - 0.5 * (1.0 - std::exp(-20.0)))).epsilon(1e-12));
  CHECK(in->finished(10.0));  // finished refers to the segments; the seek runs on
  CHECK(fd_rate(*in, 10.7) == doctest::Approx(in->sample(10.7).rate).epsilon(1e-6));
}

TEST_CASE("raised_cosine: analytic rate matches the finite difference; no allocation") {
  auto in = make_interpolator(
      "raised_cosine",
      {{"segments", {{{"to", 0.05}, {"duration_s", 5.0}}, {{"hold_s", 1.0}}, {{"to", -0.05}, {"duration_s", 5.0}}}}});
  in->start(0.5, 0.0);
  for (double t : {0.6, 1.0, 3.3, 5.4, 6.0, 7.2, 9.9, 11.4}) {
    INFO("t = " << t);
    CHECK(in->sample(t).rate == doctest::Approx(fd_rate(*in, t)).epsilon(1e-6));
  }
  double sum = 0.0;
  zmpctl::test::AllocationCounter alloc;
  for (int i = 0; i < 20000; ++i) sum += in->sample(1e-3 * i).value;
  CHECK(alloc.count() == 0);
  CHECK(std::isfinite(sum));
}
