// Conformance 5b: Coulomb friction on a slope (docs/model.md §0: tilted gravity g(−sin α, −cos α),
// downhill is −x). With μ > tan α the foot holds; with μ < tan α the robot slides downhill with
// a = g (sin α − μ cos α) (a rigid body on two sliding contacts, friction μ N opposing the slip).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "conformance_support.hpp"

namespace zc = zmpctl::conformance;
using namespace zmpctl;

namespace {

/// What the rig saw of the foot while standing, leaning at θ = α (balanced, docs/model.md §1.4)
/// with the ankle PD.
struct Slide {
  std::array<double, 4> x{};  ///< foot x (link 0 frame origin, on the sole) at the times asked for
  double mean_load_n = 0.0;   ///< total cell force, averaged over the steps from the first to the last time
  double max_lift_m = -1.0;   ///< highest the foot's origin rose above the ground over those steps
};

Slide slide(zc::Rig& rig, double alpha, const std::array<double, 4>& at) {
  rig.reset(zc::initial(alpha));
  Slide s;
  double load = 0.0;
  long steps = 0;
  for (std::size_t k = 0; k < at.size(); ++k) {
    while (rig.frame.t_s < at[k] - 0.5 * rig.h) {
      rig.step_ok(zc::ankle_pd(rig.frame, alpha));
      if (k == 0) continue;
      load += rig.total_cell_force();
      ++steps;
      LinkPoses poses{};
      REQUIRE(rig.backend->ground_truth(poses));
      s.max_lift_m = std::max(s.max_lift_m, poses[0].position.y);
    }
    LinkPoses poses{};
    REQUIRE(rig.backend->ground_truth(poses));
    s.x[k] = poses[0].position.x;
  }
  s.mean_load_n = load / static_cast<double>(std::max(1L, steps));
  return s;
}

/// The single-link robot with a foot of inertia 5e-3 kg m² instead of 1.7e-4 (the sliding half).
/// The rig's ankle PD acts once per physics step h = 0.1 ms with explicit torques; on a foot that
/// leaves the ground it is a sampled loop on the relative rotation of foot and body, rate
/// K_d / I_foot, stable only while h K_d / I_foot < 2, i.e. I_foot > 1.5e-3 kg m² (docs/notes.md,
/// the same bound that gives the 5-link robots' feet 2e-3). ODE's and Simbody's sliding contacts
/// keep the foot down; MuJoCo's convex contact model lifts a sliding body at a normal speed μ|v_t|
/// (its documentation, "Physical realism and soft contacts"), so there the sliding foot hops by
/// tens of µm and the light foot's loop diverged within 1.5 ms. The closed form does not depend on
/// the foot's inertia.
RobotModel heavy_foot_model() {
  const auto path = zmpctl::test::source_path("configs/robots/single_link_l010.json");
  std::ifstream in(path);
  nlohmann::json doc = nlohmann::json::parse(in);
  REQUIRE(doc["links"][0]["name"] == "foot");
  doc["links"][0]["inertia_kgm2"] = 5e-3;
  return RobotModel::from_json(doc, path.string());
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
      const auto x = slide(rig, alpha, {0.1, 0.5, 1.0, 1.5}).x;
      MESSAGE(name << ": mu = 1 on alpha = 0.2: foot x moved " << x[3] - x[0] << " m from 0.1 to 1.5 s");
      // Holds: without friction it would slide ½ g sin α t² = 1.9 m in 1.4 s. A stick spring
      // (compliant friction) stretches by M g sin α / (2 k_t) ≈ 2.5 µm at 1e6 N/m; 0.1 mm allows
      // that and the settling of the lean, and nothing like creep.
      CHECK(std::fabs(x[3] - x[0]) < 1e-4);
    }
    {
      Environment env;
      env.slope_rad = alpha;
      env.friction = 0.1;  // < tan α
      zc::Rig rig(name, heavy_foot_model(), env);
      const double dt = 0.1;
      const Slide s = slide(rig, alpha, {0.1, 0.2, 0.3, 0.4});
      const auto& x = s.x;
      // Second difference of equally spaced samples: exact for constant acceleration and free of
      // the start transient (sticking until the friction spring saturates, < 1 ms).
      const double a = (x[3] - 2.0 * x[2] + x[1]) / (dt * dt);
      const double expected = -9.81 * (std::sin(alpha) - 0.1 * std::cos(alpha));
      double mass = 0.0;
      for (const auto& l : rig.model.links()) mass += l.mass_kg;
      const double weight_normal = mass * 9.81 * std::cos(alpha);
      MESSAGE(name << ": mu = 0.1 on alpha = 0.2: foot acceleration " << a << " m/s^2, closed form " << expected
                   << "; mean load " << s.mean_load_n << " N (M g cos alpha " << weight_normal
                   << "), foot rose at most " << s.max_lift_m << " m");
      // 3 %: the closed form is exact for Coulomb sliding; the rest is the ankle PD adjusting the
      // lean in the sliding frame (a body rotation of a few mrad). Sticking (a = 0) or sliding
      // without friction (a = −1.95 m/s²) fail by far.
      CHECK(a == doctest::Approx(expected).epsilon(0.03));
      CHECK(x[3] < x[0]);  // downhill is −x
      // The cells carry the weight's normal component on average (momentum balance normal to the
      // slope, whatever the contact chatters), and the foot stays on the ground: MuJoCo's hops are
      // tens of µm; 0.1 mm is far below a flight.
      CHECK(s.mean_load_n == doctest::Approx(weight_normal).epsilon(0.02));
      CHECK(s.max_lift_m < 1e-4);
    }
  }
}
