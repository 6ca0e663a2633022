// Conformance 5b: Coulomb friction on a slope (MODEL.md §0: tilted gravity g(−sin α, −cos α),
// downhill is −x). With μ > tan α the foot holds; with μ < tan α the robot slides downhill with
// a = g (sin α − μ cos α) (a rigid body on two sliding contacts, friction μ N opposing the slip).
#include <cmath>

#include "conformance_support.hpp"

namespace zc = zmpctl::conformance;
using namespace zmpctl;

namespace {

// Foot x (link 0 frame origin, on the sole) after standing, leaning at θ = α (balanced, MODEL.md
// §1.4) with the ankle PD, at the times in @p at.
std::array<double, 4> foot_x(zc::Rig& rig, double alpha, const std::array<double, 4>& at) {
  rig.reset(zc::initial(alpha));
  std::array<double, 4> x{};
  for (std::size_t k = 0; k < at.size(); ++k) {
    while (rig.frame.t_s < at[k] - 0.5 * rig.h) rig.step_ok(zc::ankle_pd(rig.frame, alpha));
    LinkPoses poses{};
    REQUIRE(rig.backend->ground_truth(poses));
    x[k] = poses[0].position.x;
  }
  return x;
}

}  // namespace

TEST_CASE("conformance: friction holds a foot on a slope when mu > tan(alpha), slips with the closed form otherwise") {
  const double alpha = 0.2;  // tan α = 0.2027
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"unilateral", "slope", "ground_truth"})) continue;
    {
      Environment env;
      env.slope_rad = alpha;
      env.friction = 1.0;
      zc::Rig rig(name, zc::single_link_model(), env);
      const auto x = foot_x(rig, alpha, {0.1, 0.5, 1.0, 1.5});
      MESSAGE(name << ": mu = 1 on alpha = 0.2: foot x moved " << x[3] - x[0] << " m from 0.1 to 1.5 s");
      // Holds: without friction it would slide ½ g sin α t² = 1.9 m in 1.4 s. A stick spring
      // (compliant friction) stretches by M g sin α / (2 k_t) ≈ 2.5 µm at 1e6 N/m; 0.1 mm allows
      // that and the settling of the lean, and nothing like creep.
      CHECK(std::fabs(x[3] - x[0]) < 1e-4);
    }
    if (name == "mujoco") {
      // Known defect (issue 12 stays open on it): on MuJoCo the sliding case diverges within
      // 1.5 ms (runaway, |v| > 1e3 m/s) whatever the integrator, cone, impratio, solver
      // iterations, contact time constant or physics step. Said here, not passed silently.
      MESSAGE("mujoco: skipped: sliding (mu < tan alpha) diverges at 1.5 ms, a known defect of the backend");
      continue;
    }
    {
      Environment env;
      env.slope_rad = alpha;
      env.friction = 0.1;  // < tan α
      zc::Rig rig(name, zc::single_link_model(), env);
      const double dt = 0.1;
      const auto x = foot_x(rig, alpha, {0.1, 0.2, 0.3, 0.4});
      // Second difference of equally spaced samples: exact for constant acceleration and free of
      // the start transient (sticking until the friction spring saturates, < 1 ms).
      const double a = (x[3] - 2.0 * x[2] + x[1]) / (dt * dt);
      const double expected = -9.81 * (std::sin(alpha) - 0.1 * std::cos(alpha));
      MESSAGE(name << ": mu = 0.1 on alpha = 0.2: foot acceleration " << a << " m/s^2, closed form " << expected);
      // 3 %: the closed form is exact for Coulomb sliding; the rest is the ankle PD adjusting the
      // lean in the sliding frame (a body rotation of a few mrad). Sticking (a = 0) or sliding
      // without friction (a = −1.95 m/s²) fail by far.
      CHECK(a == doctest::Approx(expected).epsilon(0.03));
      CHECK(x[3] < x[0]);  // downhill is −x
    }
  }
}
