// Conformance 4b: the sign of every joint's angle and torque on the 5-link robot against
// docs/model.md §2.2 (biped5_xf07). With gravity off and the robot at rest, θ'' = M(θ)⁻¹ τ, and the
// diagonal of M⁻¹ is positive, so a positive generalised torque τ_j alone must make θ_j grow,
// whatever the other links do. The engine's link rotations must follow docs/model.md's hinge table
// (q = child − parent angle, θ = s·q + c), and the angles the backend reports must equal the
// geometric definitions of §2.2 evaluated on the ground-truth link poses.
#include <cmath>

#include "conformance_support.hpp"

namespace zc = zmpctl::conformance;
using namespace zmpctl;

namespace {

// docs/model.md §2.2 hinge table, for the parent→child direction of biped5_xf07.json.
struct TableRow {
  const char* joint;
  const char* parent;
  const char* child;
  double s;  // θ = s·q + c
};
constexpr TableRow kTable[] = {
    {"right_ankle", "right_foot", "right_leg", -1.0},  // RA foot→leg: θ = −q
    {"right_hip", "right_leg", "body", +1.0},          // RH leg→body: θ = π/2 + q
    {"left_hip", "body", "left_leg", +1.0},            // LH body→leg: θ = π/2 + q
    {"left_ankle", "left_leg", "left_foot", -1.0},     // LA leg→foot: θ = −q
};

// θ of docs/model.md §2.2 from absolute CCW link angles (feet not necessarily flat).
std::array<double, 4> paper_angles(const RobotModel& m, const LinkPoses& p) {
  const double a_fr = p[m.link_index("right_foot")].angle_rad, a_r = p[m.link_index("right_leg")].angle_rad;
  const double a_b = p[m.link_index("body")].angle_rad;
  const double a_l = p[m.link_index("left_leg")].angle_rad, a_fl = p[m.link_index("left_foot")].angle_rad;
  return {a_fr - a_r, M_PI / 2 + a_b - a_r, M_PI / 2 - a_b + a_l, a_l - a_fl};
}

}  // namespace

TEST_CASE("conformance: 5-link joint angles and torques have the signs of docs/model.md 2.2") {
  const RobotModel model = RobotModel::from_file(test::source_path("configs/robots/biped5_xf07.json").string());
  for (const TableRow& row : kTable) {
    const std::size_t j = model.joint_index(row.joint);
    REQUIRE(j != RobotModel::npos);
    REQUIRE(model.links()[model.joints()[j].parent].name == row.parent);
    REQUIRE(model.links()[model.joints()[j].child].name == row.child);
  }
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"welded", "ground_truth"})) continue;
    for (const char* base : {"right_foot", "left_foot"}) {
      for (const TableRow& row : kTable) {
        CAPTURE(base);
        CAPTURE(row.joint);
        Environment env = zc::environment(ContactMode::welded);
        env.gravity_mps2 = 0.0;  // the torque alone
        zc::Rig rig(name, model, env);
        // One foot welded 0.5 m above the ground (the other is released and touches nothing),
        // in a generic posture so that the geometric check is not trivial.
        InitialState init;
        init.base_link = model.link_index(base);
        init.base_pose.position = {0.0, 0.5};
        const std::array<double, 4> theta0 = {0.10, M_PI / 2 + 0.05, M_PI / 2 - 0.20, -0.15};
        for (std::size_t k = 0; k < 4; ++k) init.theta_rad[k] = theta0[k];
        rig.reset(init);
        for (std::size_t f = 0; f < model.feet().size(); ++f)
          rig.contacts.weld[f] = model.feet()[f].link == init.base_link;

        const std::size_t j = model.joint_index(row.joint);
        const std::size_t parent = model.link_index(row.parent), child = model.link_index(row.child);
        LinkPoses start{};
        REQUIRE(rig.backend->ground_truth(start));
        const Vec2 hip_r0 = start[model.link_index("right_leg")].apply({-0.07, 0.2});
        const Vec2 hip_l0 = start[model.link_index("left_leg")].apply({0.07, 0.2});
        const double tau = 0.05;  // N m, 20 ms: the posture changes by < 0.05 rad
        rig.command.tau_nm.fill(0.0);
        while (rig.frame.t_s < 0.02 - 0.5 * rig.h) {
          rig.command.tau_nm[j] = tau;
          Status s = rig.backend->write(rig.command, rig.contacts);
          if (s == Status::ok) s = rig.backend->advance(rig.h);
          if (s == Status::ok) s = rig.backend->read(rig.frame);
          REQUIRE(zc::str(s) == "ok");
        }
        LinkPoses end{};
        REQUIRE(rig.backend->ground_truth(end));
        const double d_theta = rig.frame.theta_rad[j] - theta0[j];
        const double d_rel =
            (end[child].angle_rad - end[parent].angle_rad) - (start[child].angle_rad - start[parent].angle_rad);
        MESSAGE(name << ": " << std::string(base) << " welded, tau_" << std::string(row.joint) << " = +" << tau
                     << " N m: d theta = " << d_theta << " rad, theta' = " << rig.frame.theta_dot_radps[j]
                     << " rad/s, d(child - parent) = " << d_rel);
        CHECK(d_theta > 0.0);  // θ'' = (M⁻¹)_jj τ_j > 0
        CHECK(rig.frame.theta_dot_radps[j] > 0.0);
        CHECK(d_rel * row.s > 0.0);  // the hinge table's s: q = (θ − c)/s
        // The angles the backend reports are §2.2's geometric definitions (pure geometry: 1e-9).
        const auto geo = paper_angles(model, end);
        for (std::size_t k = 0; k < 4; ++k) CHECK(std::fabs(rig.frame.theta_rad[k] - geo[k]) < 1e-9);
        // §2.2 in words: θ_RA > 0 moves the right hip toward +x, θ_LA > 0 the left hip toward −x
        // (each about its own welded ankle).
        if (std::string(row.joint) == "right_ankle" && std::string(base) == "right_foot")
          CHECK(end[model.link_index("right_leg")].apply({-0.07, 0.2}).x > hip_r0.x);
        if (std::string(row.joint) == "left_ankle" && std::string(base) == "left_foot")
          CHECK(end[model.link_index("left_leg")].apply({0.07, 0.2}).x < hip_l0.x);
      }
    }
  }
}
