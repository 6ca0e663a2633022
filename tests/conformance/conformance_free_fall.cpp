// Conformance 2: free fall before touchdown, and a constant external force on the body.
#include <algorithm>

#include "conformance_support.hpp"

namespace zc = zmpctl::conformance;
using namespace zmpctl;

namespace {

Vec2 system_com(const RobotModel& model, const LinkPoses& poses) {
  Vec2 sum;
  double m = 0.0;
  for (std::size_t i = 0; i < model.links().size(); ++i) {
    sum = sum + model.links()[i].mass_kg * poses[i].apply(model.links()[i].com_m);
    m += model.links()[i].mass_kg;
  }
  return (1.0 / m) * sum;
}

}  // namespace

TEST_CASE("conformance: a robot dropped in unilateral mode falls with g until touchdown") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"unilateral", "ground_truth"})) continue;
    Environment env;  // unilateral, α = 0, g = 9.81
    zc::Rig rig(name, zc::single_link_model(), env);
    const double y0 = 0.05, g = env.gravity_mps2;
    rig.reset(zc::initial(0.0, {0.0, y0}));
    // Touchdown of the sole at t = sqrt(2 y0 / g) = 0.101 s; stop at 0.09 s.
    const double t_end = 0.09;
    double worst_ratio = 0.0;  // max of error / allowed
    bool all_unloaded = true, upright = true;
    while (rig.frame.t_s < t_end - 0.5 * rig.h) {
      rig.step_ok(0.0);
      LinkPoses poses{};
      REQUIRE(rig.backend->ground_truth(poses));
      const double t = rig.frame.t_s;
      const double expected = y0 - 0.5 * g * t * t;
      const double err = std::fabs(poses[0].position.y - expected);
      // A first-order integrator (ODE's semi-implicit Euler) is off by g t h / 2 on a constant
      // acceleration; allow g t h (any engine that integrates g correctly meets it, a wrong
      // or missing gravity fails by centimetres).
      const double allowed = g * t * rig.h + 1e-9;
      worst_ratio = std::max(worst_ratio, err / allowed);
      all_unloaded = all_unloaded && rig.total_cell_force() == 0.0;
      upright = upright && std::fabs(rig.frame.theta_rad[0]) < 1e-9;
    }
    MESSAGE(name << ": free fall, worst foot-height error / (g t h) = " << worst_ratio);
    CHECK(worst_ratio <= 1.0);
    CHECK(all_unloaded);  // nothing touches the ground in flight
    CHECK(upright);       // uniform gravity exerts no torque about the ankle in free fall

    // Then it lands and, with the ankle held, carries its weight. The landing bounces the foot
    // off the ground for a moment, and a free foot (I = 1.7e-4 kg m²) makes the paper's
    // K_d = 30 unstable under a zero-order hold (K_d h / I = 18 > 2): hold the ankle with a
    // soft PD instead (K_p = 50 > A L = 4.9, K_d h / I = 0.6).
    for (int i = 0; i < static_cast<int>(1.0 / rig.h); ++i)
      rig.step_ok(-50.0 * rig.frame.theta_rad[0] - 1.0 * rig.frame.theta_dot_radps[0]);
    CHECK(rig.total_cell_force() == doctest::Approx(rig.model.total_mass_kg() * g).epsilon(0.01));
  }
}

TEST_CASE("conformance: a constant external force accelerates the centre of mass by F / M") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"external_force", "ground_truth"})) continue;
    Environment env;
    env.external_force_n = {3.0, 5.0};
    env.external_force_link = "body";
    zc::Rig rig(name, zc::single_link_model(), env);
    const double y0 = 0.05, g = env.gravity_mps2, mass = rig.model.total_mass_kg();
    rig.reset(zc::initial(0.0, {0.0, y0}));
    LinkPoses poses{};
    REQUIRE(rig.backend->ground_truth(poses));
    const Vec2 c0 = system_com(rig.model, poses);
    const double t_end = 0.08;  // still in flight: the CoM drops less than 35 mm
    while (rig.frame.t_s < t_end - 0.5 * rig.h) rig.step_ok(0.0);
    REQUIRE(rig.backend->ground_truth(poses));
    const Vec2 c = system_com(rig.model, poses);
    const double t = rig.frame.t_s;
    // Momentum balance of the whole robot: M c'' = F + M g, whatever the hinge does.
    const Vec2 a = {env.external_force_n.x / mass, env.external_force_n.y / mass - g};
    // Same first-order bound as for the free fall: |a| t h.
    const double allowed = std::hypot(a.x, a.y) * t * rig.h + 1e-9;
    MESSAGE(name << ": CoM displacement (" << c.x - c0.x << ", " << c.y - c0.y << ") m, closed form ("
                 << 0.5 * a.x * t * t << ", " << 0.5 * a.y * t * t << ")");
    CHECK(std::fabs((c.x - c0.x) - 0.5 * a.x * t * t) <= allowed);
    CHECK(std::fabs((c.y - c0.y) - 0.5 * a.y * t * t) <= allowed);
    CHECK(c.x - c0.x > 1e-3);  // the force acts along +x (toward T), not −x
  }
}
