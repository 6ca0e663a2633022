// Robot descriptions and kinematics against docs/model.md: the sign conventions of §2.2, the
// closure (29) and the sway angle (20) = (25), at the settled postures of tests D1 and D3.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>

#include "test_support.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/kinematics.hpp"
#include "zmpctl/model.hpp"

using namespace zmpctl;

namespace {
RobotModel robot(const std::string& name) {
  return RobotModel::from_file(test::source_path("configs/robots/" + name + ".json").string());
}
std::array<double, kMaxJoints> thetas(double ra, double rh, double lh, double la) { return {ra, rh, lh, la}; }
}  // namespace

TEST_CASE("the single-link robot: M = 2.5 kg, I about the ankle = 4/3 M L^2 (docs/model.md 1.5)") {
  const RobotModel m = robot("single_link_l010");
  LinkPoses poses;
  const std::array<double, kMaxJoints> th{};
  forward_kinematics(m, m.link_index("foot"), Pose2{}, th, poses);
  const SubtreeInertia s = subtree_inertia(m, 0, true, poses, Vec2{0.0, 0.0});
  CHECK(s.mass_kg == doctest::Approx(2.5));
  CHECK(s.inertia_about_point_kgm2 == doctest::Approx(4.0 / 3.0 * 2.5 * 0.04));
  CHECK(s.com_m.y == doctest::Approx(0.2));
  // θ positive leans the body toward +x (the toe, docs/model.md 1.1): CoM at (L sin θ, L cos θ).
  std::array<double, kMaxJoints> lean{0.3};
  forward_kinematics(m, m.link_index("foot"), Pose2{}, lean, poses);
  const Vec2 com = poses[m.link_index("body")].apply(m.links()[m.link_index("body")].com_m);
  CHECK(com.x == doctest::Approx(0.2 * std::sin(0.3)));
  CHECK(com.y == doctest::Approx(0.2 * std::cos(0.3)));
}

TEST_CASE(
    "5-link x_f = 0.07: D1's settled posture closes the loop and gives phi = asin(1/3) (docs/model.md 2.2, 2.3, 3.3)") {
  const RobotModel m = robot("biped5_xf07");
  const auto th = thetas(0.339837, 1.910633, 1.230959, -0.339837);
  CHECK(-th[0] + th[1] + th[2] - th[3] == doctest::Approx(M_PI).epsilon(1e-6));  // closure (29)
  LinkPoses poses;
  forward_kinematics(m, m.link_index("right_foot"), Pose2{}, th, poses);
  const Pose2& lf = poses[m.link_index("left_foot")];
  // Walking the tree from the right foot lands the left foot flat at its place.
  CHECK(std::abs(lf.angle_rad) < 1e-5);  // docs/model.md gives the angles to 6 decimals
  CHECK(std::abs(lf.position.x) < 1e-5);
  const Vec2 left_ankle = lf.apply(m.joints()[m.joint_index("left_ankle")].anchor_m);
  CHECK(left_ankle.x == doctest::Approx(0.07).epsilon(1e-5));
  CHECK(std::abs(left_ankle.y) < 1e-5);
  // θ_RA > 0: right hip moved toward +x (inward); body stays level for the parallelogram.
  const Vec2 rh = poses[m.link_index("right_leg")].apply(m.joints()[m.joint_index("right_hip")].anchor_m);
  CHECK(rh.x == doctest::Approx(-0.07 + 0.2 * std::sin(0.339837)));
  CHECK(std::abs(poses[m.link_index("body")].angle_rad) < 1e-5);
  // Sway angle (20) from the CoG equals (25); 2ρ = 0.15 m with massless feet, slightly less here.
  const Vec2 g = center_of_mass(m, poses);
  CHECK(std::atan2(g.x, g.y) == doctest::Approx((th[0] - th[3]) / 2).epsilon(1e-5));
  CHECK(std::hypot(g.x, g.y) == doctest::Approx(0.15 * 5.0 / 5.04).epsilon(1e-4));  // feet of 0.02 kg at y = 0
}

TEST_CASE("5-link x_f = 0.10: D3's settled posture closes the trapezoid (docs/model.md 2.4, 3.3)") {
  const RobotModel m = robot("biped5_xf10");
  // The reference pose is the upright trapezoid: θ = (0.150568, 1.721365, 1.721365, 0.150568).
  LinkPoses poses;
  forward_kinematics(m, m.link_index("right_foot"), Pose2{}, thetas(0.150568, 1.721365, 1.721365, 0.150568), poses);
  for (std::size_t l = 0; l < m.links().size(); ++l) CHECK(std::abs(poses[l].angle_rad) < 5e-6);  // 6-decimal inputs
  const auto th = thetas(0.509513, 2.239383, 1.231840, -0.179883);
  forward_kinematics(m, m.link_index("right_foot"), Pose2{}, th, poses);
  const Pose2& lf = poses[m.link_index("left_foot")];
  CHECK(std::abs(lf.angle_rad) < 2e-5);
  const Vec2 left_ankle = lf.apply(m.joints()[m.joint_index("left_ankle")].anchor_m);
  CHECK(left_ankle.x == doctest::Approx(0.10).epsilon(2e-4));
  CHECK(std::abs(left_ankle.y) < 5e-6);
  const Vec2 g = center_of_mass(m, poses);
  CHECK(std::atan2(g.x, g.y) == doctest::Approx(0.344698).epsilon(1e-4));  // φ(∞) of D3
}

TEST_CASE("robot description errors name the file, pointer and fix") {
  nlohmann::json d = nlohmann::json::parse(std::ifstream(test::source_path("configs/robots/single_link_l010.json")));
  d["joints"][0]["child"] = "bdy";
  d["links"][0]["mass_kg"] = 0.0;
  try {
    (void)RobotModel::from_json(d, "robot.json");
    FAIL("expected ConfigError");
  } catch (const ConfigError& e) {
    bool mass = false;
    for (const auto& i : e.issues()) mass = mass || (i.pointer == "/links/0/mass_kg" && i.message == "out of range");
    CHECK(mass);
  }
  d["links"][0]["mass_kg"] = 0.05;
  try {
    (void)RobotModel::from_json(d, "robot.json");
    FAIL("expected ConfigError");
  } catch (const ConfigError& e) {
    REQUIRE(!e.issues().empty());
    CHECK(e.issues()[0].pointer == "/joints/0/child");
    CHECK(e.issues()[0].hint == "did you mean \"body\"?");
  }
}
