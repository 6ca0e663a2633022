// Conformance 10: a reset with joint rates (InitialState::theta_dot_radps, what `zmpctl replay`
// uses to restart a prediction from a recorded state). The 5-link robot floats 0.5 m above the
// ground without gravity, in a generic posture, with every joint moving and the base foot at
// rest. The backend must report the rates it was given, and after one physics step h every link
// must be where planar forward kinematics puts it at θ + θ'·h with the base foot where it was:
// a wrong link velocity (a base foot given the joints' motion, a sign) moves a link by v·h,
// ~1e-5 m here, while the second-order terms the engines add are ~1e-8 m.
#include <cmath>

#include "conformance_support.hpp"
#include "zmpctl/kinematics.hpp"

namespace zc = zmpctl::conformance;
using namespace zmpctl;

TEST_CASE("conformance: a reset with joint rates starts every link moving as the kinematics says, base at rest") {
  const RobotModel model = RobotModel::from_file(test::source_path("configs/robots/biped5_xf07.json").string());
  const std::size_t n = model.joints().size();
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"ground_truth"})) continue;
    for (const char* base : {"right_foot", "left_foot"}) {
      CAPTURE(base);
      Environment env = zc::environment(ContactMode::unilateral);
      env.gravity_mps2 = 0.0;
      zc::Rig rig(name, model, env);
      InitialState init;
      init.base_link = model.link_index(base);
      init.base_pose.position = {0.0, 0.5};
      const std::array<double, 4> theta0 = {0.10, M_PI / 2 + 0.05, M_PI / 2 - 0.20, -0.15};
      const std::array<double, 4> rate0 = {0.30, -0.50, 0.40, -0.20};
      for (std::size_t k = 0; k < 4; ++k) {
        init.theta_rad[k] = theta0[k];
        init.theta_dot_radps[k] = rate0[k];
      }
      rig.reset(init);
      for (std::size_t k = 0; k < n; ++k) CHECK(std::fabs(rig.frame.theta_dot_radps[k] - rate0[k]) < 1e-9);

      rig.command.tau_nm.fill(0.0);
      REQUIRE(zc::str(rig.backend->write(rig.command, rig.contacts)) == "ok");
      REQUIRE(zc::str(rig.backend->advance(rig.h)) == "ok");
      REQUIRE(zc::str(rig.backend->read(rig.frame)) == "ok");
      LinkPoses got{}, expected{};
      REQUIRE(rig.backend->ground_truth(got));
      std::array<double, kMaxJoints> theta1{};
      for (std::size_t k = 0; k < n; ++k) theta1[k] = theta0[k] + rate0[k] * rig.h;
      forward_kinematics(model, init.base_link, init.base_pose, std::span<const double>(theta1.data(), n), expected);
      double worst = 0.0, moved = 0.0;
      for (std::size_t i = 0; i < model.links().size(); ++i) {
        const Vec2 c_got = got[i].apply(model.links()[i].com_m);
        const Vec2 c_exp = expected[i].apply(model.links()[i].com_m);
        worst = std::max(worst, std::hypot(c_got.x - c_exp.x, c_got.y - c_exp.y));
        worst = std::max(worst, std::fabs(got[i].angle_rad - expected[i].angle_rad) * 0.1);  // 0.1 m lever
        LinkPoses start{};
        forward_kinematics(model, init.base_link, init.base_pose, std::span<const double>(init.theta_rad.data(), n),
                           start);
        const Vec2 c0 = start[i].apply(model.links()[i].com_m);
        moved = std::max(moved, std::hypot(c_exp.x - c0.x, c_exp.y - c0.y));
      }
      MESSAGE(name << ", " << std::string(base) << " at rest: largest link move in one step " << moved
                   << " m, off the kinematics by " << worst << " m");
      CHECK(moved > 5e-6);  // the check below can see a missing velocity
      CHECK(worst < 2e-7);  // second-order terms only
      for (std::size_t k = 0; k < n; ++k) CHECK(std::fabs(rig.frame.theta_dot_radps[k] - rate0[k]) < 1e-3);
    }
  }
}
