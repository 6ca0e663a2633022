// Conformance 5: slope as tilted gravity g·(−sin α, −cos α) (docs/model.md §0, §1.4).
//
// Sign: in the slope frame an upright body has gravity pulling toward −x (downhill), so with
// zero torque it falls toward −x and θ decreases: eq. (1) with F_x = −M g sin α gives
// I θ''(0) = −M g L sin α. It balances at θ_f = α (leaning uphill, toward +x).
#include "conformance_support.hpp"

namespace zc = zmpctl::conformance;
using namespace zmpctl;

namespace {
constexpr double kMass = 2.5, kL = 0.2;
constexpr double kInertiaAnkle = 0.033333333333333333 + kMass * kL * kL;
}  // namespace

TEST_CASE("conformance: on a slope an upright body with zero torque falls downhill (welded)") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"welded", "slope"})) continue;
    Environment env = zc::environment(ContactMode::welded);
    env.slope_rad = 0.2;
    zc::Rig rig(name, zc::single_link_model(), env);
    rig.reset(zc::initial(0.0));
    while (rig.frame.t_s < 0.01 - 0.5 * rig.h) rig.step_ok(0.0);
    const double accel = rig.frame.theta_dot_radps[0] / rig.frame.t_s;
    const double expected = -kMass * env.gravity_mps2 * kL * std::sin(env.slope_rad) / kInertiaAnkle;
    MESSAGE(name << ": slope 0.2: theta'' = " << accel << " rad/s^2, closed form " << expected);
    CHECK(rig.frame.theta_rad[0] < 0.0);
    // 1 %: θ'' changes by (ω t)²/6 ≈ 6e-4 (ω = sqrt(A L / I) = 6.1 1/s) over the 10 ms window.
    CHECK(accel == doctest::Approx(expected).epsilon(0.01));
  }
}

TEST_CASE("conformance: on a slope the body balances at theta_f = alpha with zero torque (welded)") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"welded", "slope"})) continue;
    Environment env = zc::environment(ContactMode::welded);
    env.slope_rad = 0.2;
    zc::Rig rig(name, zc::single_link_model(), env);
    rig.reset(zc::initial(env.slope_rad));
    while (rig.frame.t_s < 0.2) rig.step_ok(0.0);
    const double drift = rig.frame.theta_rad[0] - env.slope_rad;
    MESSAGE(name << ": started at theta = alpha, after 0.2 s theta - alpha = " << drift);
    // The printed sign of (51) would put the equilibrium at 0.192378 (docs/model.md §1.4): starting
    // 7.6 mrad from it the body would have moved by ~ 7.6e-3 (cosh(1.2) − 1) = 6 mrad.
    CHECK(std::fabs(drift) < 1e-5);
    // The CoM is over the ankle along the true vertical: F_H = F_T.
    CHECK(std::fabs(rig.cell("heel") - rig.cell("toe")) < 1e-3 * rig.model.total_mass_kg() * env.gravity_mps2);
  }
}

TEST_CASE("conformance: standing on a slope the normal load is M g cos(alpha) (unilateral)") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"unilateral", "slope"})) continue;
    Environment env;
    env.slope_rad = 0.2;
    env.friction = 1.0;  // tan α = 0.2 < μ: no slip
    zc::Rig rig(name, zc::single_link_model(), env);
    rig.reset(zc::initial(env.slope_rad));
    while (rig.frame.t_s < 2.0) rig.step_ok(zc::ankle_pd(rig.frame, env.slope_rad));
    double load = 0.0, toe = 0.0, heel = 0.0;
    long n = 0;
    while (rig.frame.t_s < 2.5) {
      rig.step_ok(zc::ankle_pd(rig.frame, env.slope_rad));
      load += rig.total_cell_force();
      toe += rig.cell("toe");
      heel += rig.cell("heel");
      ++n;
    }
    load /= static_cast<double>(n);
    toe /= static_cast<double>(n);
    heel /= static_cast<double>(n);
    const double expected = rig.model.total_mass_kg() * env.gravity_mps2 * std::cos(env.slope_rad);
    const double rel = std::fabs(load - expected) / expected;
    MESSAGE(name << ": slope 0.2, leaning alpha: normal load " << load << " N, M g cos(alpha) = " << expected
                 << " N, relative error " << rel << "; toe " << toe << ", heel " << heel);
    // 0.5 %, as for standing on flat ground; M g (no cos) would be off by 2 %.
    CHECK(rel < 5e-3);
    // Leaning by α puts the CoM over the ankle: equal loads (to 1 % of the load).
    CHECK(std::fabs(toe - heel) < 0.01 * expected);
  }
}
