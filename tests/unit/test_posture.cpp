// The balanced initial posture (docs/model.md §3.3: at rest with P = 0, φ0 = α for any geometry).
#include <doctest/doctest.h>

#include <cmath>

#include "test_support.hpp"
#include "zmpctl/kinematics.hpp"
#include "zmpctl/host/posture.hpp"

using namespace zmpctl;

namespace {
RobotModel robot(const std::string& name) {
  return RobotModel::from_file(test::source_path("configs/robots/" + name + ".json").string());
}
}  // namespace

TEST_CASE("balanced posture of the 5-link model: phi = slope by eq. (25), feet flat, static CoP 0") {
  for (const char* name : {"biped5_xf07", "biped5_xf10"})
    for (double alpha : {0.0, 0.1, 0.2, -0.2}) {
      CAPTURE(name);
      CAPTURE(alpha);
      const RobotModel m = robot(name);
      Environment env;
      env.slope_rad = alpha;
      std::array<double, kMaxJoints> guess{0.0, 1.5708, 1.5708, 0.0};
      const PostureResult p = balanced_posture(m, env, m.link_index("right_foot"), guess);
      REQUIRE(p.converged);
      const auto& th = p.theta_rad;
      CHECK((th[0] - th[3]) / 2 == doctest::Approx(alpha).epsilon(1e-9).scale(1.0));  // φ0 = α, docs/model.md 2.5
      CHECK(-th[0] + th[1] + th[2] - th[3] == doctest::Approx(M_PI));                 // closure (29)
      // Static CoP in closed form: P = x_G − y_G tan α (docs/model.md 2.5).
      LinkPoses poses;
      forward_kinematics(m, m.link_index("right_foot"), Pose2{}, std::span<const double>(th.data(), 4), poses);
      const Vec2 g = center_of_mass(m, poses);
      CHECK(std::abs(g.x - g.y * std::tan(alpha)) < 1e-10);
      CHECK(std::abs(poses[m.link_index("left_foot")].angle_rad) < 1e-10);
    }
}

TEST_CASE("balanced posture of the single link is theta = slope (theta_f = alpha, docs/model.md 1.4)") {
  const RobotModel m = robot("single_link_l010");
  Environment env;
  env.slope_rad = 0.2;
  const PostureResult p = balanced_posture(m, env, m.link_index("foot"), {});
  REQUIRE(p.converged);
  CHECK(p.theta_rad[0] == doctest::Approx(0.2));
  // With a constant external force: θ_f from eq. (3), sin θ_f = −F_x/A (F_y = 0, α = 0); the
  // small foot mass sits at the ankle and does not move the CoP.
  env.slope_rad = 0.0;
  env.external_force_n = {-2.0, 0.0};
  const PostureResult q = balanced_posture(m, env, m.link_index("foot"), {});
  REQUIRE(q.converged);
  const double A = std::hypot(2.5 * 9.81, 2.0);
  CHECK(q.theta_rad[0] == doctest::Approx(std::asin(2.0 / A)));
}
