// Conformance 4: the sign and size of an ankle torque (docs/model.md §1.1, eqs (1), (10)–(11)) in
// welded mode.
#include "conformance_support.hpp"

namespace zc = zmpctl::conformance;
using namespace zmpctl;

namespace {
constexpr double kInertiaAnkle = 0.033333333333333333 + 2.5 * 0.2 * 0.2;  // I_c + M L² (single_link_l010)
constexpr double kHalfFoot = 0.10;                                        // ℓ
}  // namespace

TEST_CASE("conformance: a positive ankle torque accelerates θ positively by tau / I") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"welded", "ground_truth"})) continue;
    Environment env = zc::environment(ContactMode::welded);
    env.gravity_mps2 = 0.0;  // torque alone
    zc::Rig rig(name, zc::single_link_model(), env);
    rig.reset(zc::initial(0.0));
    const double tau = 1.0;
    const double t_end = 0.01;
    while (rig.frame.t_s < t_end - 0.5 * rig.h) rig.step_ok(tau);
    const double t = rig.frame.t_s;
    const double accel = rig.frame.theta_dot_radps[0] / t;
    MESSAGE(name << ": tau = 1 N m: theta' = " << rig.frame.theta_dot_radps[0] << " rad/s after " << t
                 << " s, theta'' = " << accel << ", tau / I = " << tau / kInertiaAnkle);
    CHECK(rig.frame.theta_rad[0] > 0.0);  // leans toward T (+x), docs/model.md §1.1
    // 1 %: with the foot welded and no gravity, I θ'' = τ exactly (eq. (1)); the centripetal
    // terms are O(θ'^2) ~ 1e-3 of that here.
    CHECK(accel == doctest::Approx(tau / kInertiaAnkle).epsilon(0.01));
    // And the link really turns clockwise (toward +x): its CoM moved to +x.
    LinkPoses poses{};
    REQUIRE(rig.backend->ground_truth(poses));
    CHECK(poses[1].apply(rig.model.links()[1].com_m).x > 0.0);
    CHECK(poses[1].angle_rad < 0.0);
  }
}

TEST_CASE("conformance: welded, the ankle torque shows as F_H - F_T = tau / l (eqs (10)-(11))") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"welded"})) continue;
    for (const double g : {0.0, 9.81}) {
      CAPTURE(g);
      Environment env = zc::environment(ContactMode::welded);
      env.gravity_mps2 = g;
      zc::Rig rig(name, zc::single_link_model(), env);
      rig.reset(zc::initial(0.0));
      const double tau = 1.0;
      double diff = 0.0, sum = 0.0;
      long n = 0;
      while (rig.frame.t_s < 0.01 - 0.5 * rig.h) {
        rig.step_ok(tau);
        diff += rig.cell("heel") - rig.cell("toe");
        sum += rig.cell("heel") + rig.cell("toe");
        ++n;
      }
      diff /= static_cast<double>(n);
      sum /= static_cast<double>(n);
      MESSAGE(name << ": g = " << g << ": F_H - F_T = " << diff << " N (tau / l = " << tau / kHalfFoot
                   << "), F_H + F_T = " << sum << " N");
      // 1 %: the foot is static and its CoM is at the ankle, so the moment balance (10)–(11)
      // is exact at every instant; the tolerance only covers the weld's constraint softness.
      CHECK(diff == doctest::Approx(tau / kHalfFoot).epsilon(0.01));
      // The vertical load is the weight (plus M·y_G'' ≈ 0 in 10 ms from upright).
      CHECK(sum == doctest::Approx(rig.model.total_mass_kg() * g).epsilon(0.01).scale(1.0));
    }
  }
}
