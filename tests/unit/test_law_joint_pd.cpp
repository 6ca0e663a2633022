// Laws "joint_pd" (PD with reference-velocity feed-forward and optional static gravity
// compensation, docs/model.md §4.1) and "joint_position" (the experiment's position PD, Sec. V-B),
// through the real loader, against formulas and static torques computed here by hand: on the
// 5-link model biped5_xf07 and on a 2-link model built inline; no allocation in update().
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "plugin_schema_check.hpp"
#include "test_support.hpp"
#include "zmpctl/command.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/law.hpp"
#include "zmpctl/model.hpp"
#include "zmpctl/setup.hpp"
#include "zmpctl/state.hpp"

namespace {

constexpr double kG = 9.81;

zmpctl::PluginPtr<zmpctl::ControlLaw> make(const char* plugin, const nlohmann::json& params) {
  return zmpctl::test::registry().create<zmpctl::ControlLaw>(plugin, params, "test", "/law");
}

zmpctl::RobotModel biped(const char* name = "biped5_xf07") {
  std::ifstream in(zmpctl::test::source_path(std::string("configs/robots/") + name + ".json"));
  return zmpctl::RobotModel::from_json(nlohmann::json::parse(in), std::string(name) + ".json");
}

// A fixed "base" and an "arm" on one hinge at A = (0.1, 0.5); the arm's CoM is d = 0.25 from the
// hinge, horizontal (+x) in the reference pose. θ = s·q + c with s = −1, c = 0.3, so the sign
// mapping of the generalised torque is exercised.
constexpr double kArmMass = 0.8, kArmD = 0.25, kBaseMass = 2.0;
constexpr double kAx = 0.1, kAy = 0.5, kSign = -1.0, kOffset = 0.3;
const zmpctl::Vec2 kBaseComRel{-0.3, 0.1};  // base CoM − A in the reference pose

zmpctl::RobotModel two_link() {
  const auto doc = nlohmann::json::parse(R"({
    "name": "two_link_test",
    "links": [
      {"name": "base", "mass_kg": 2.0, "inertia_kgm2": 0.01, "com_m": [-0.2, 0.6]},
      {"name": "arm", "mass_kg": 0.8, "inertia_kgm2": 0.004, "com_m": [0.35, 0.5]}
    ],
    "joints": [
      {"name": "hinge", "parent": "base", "child": "arm", "anchor_m": [0.1, 0.5],
       "angle_sign": -1, "angle_offset_rad": 0.3}
    ],
    "load_cells": [],
    "feet": []
  })");
  return zmpctl::RobotModel::from_json(doc, "two_link_test.json");
}

zmpctl::Vec2 rot(zmpctl::Vec2 v, double a) {
  return {std::cos(a) * v.x - std::sin(a) * v.y, std::sin(a) * v.x + std::cos(a) * v.y};
}
double cross_z(zmpctl::Vec2 a, zmpctl::Vec2 b) { return a.x * b.y - a.y * b.x; }

double tau_of(zmpctl::ControlLaw& law, const zmpctl::State& s, zmpctl::RefSample ref, std::size_t j) {
  zmpctl::JointTorques out;
  const std::array<zmpctl::RefSample, 1> refs{ref};
  REQUIRE(law.update(s, refs, out) == zmpctl::Status::ok);
  CHECK(out.driven[j]);
  for (std::size_t k = 0; k < zmpctl::kMaxJoints; ++k)
    if (k != j) {
      CHECK_FALSE(out.driven[k]);
      CHECK(out.tau_nm[k] == 0.0);
    }
  return out.tau_nm[j];
}

}  // namespace

TEST_CASE("joint_pd: descriptor and schema") {
  const auto& info = zmpctl::test::check_plugin_descriptor("joint_pd", "law");
  const auto& p = info.params_schema["properties"];
  CHECK(p["kp"]["default"] == 500);
  CHECK(p["kd"]["default"] == 100);
  CHECK(p["feedforward"]["default"] == true);
  CHECK(p["gravity_compensation"]["properties"]["enabled"]["default"] == false);
  CHECK(p["gravity_compensation"]["properties"]["base_link"]["default"] == "");
}

TEST_CASE("joint_position: descriptor and schema") {
  const auto& info = zmpctl::test::check_plugin_descriptor("joint_position", "law");
  const auto& p = info.params_schema["properties"];
  CHECK(p["kp"]["default"] == 500);
  CHECK(p["kd"]["default"] == 30);
  CHECK(p.size() == 2);
}

TEST_CASE("joint_pd: PD torque with and without feed-forward (biped5_xf07)") {
  const auto model = biped();
  const zmpctl::Environment env;
  const std::size_t j = model.joint_index("left_hip");
  const std::array<std::size_t, 1> joints{j};
  zmpctl::State s;
  s.theta_rad[j] = 1.45;
  s.theta_dot_radps[j] = -0.2;
  const zmpctl::RefSample ref{1.5, 0.18};
  zmpctl::JointTorques previous;

  auto ff = make("joint_pd", nlohmann::json::object());  // kp 500, kd 100, feed-forward
  ff->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, joints);
  REQUIRE(ff->reference_names().size() == 1);
  CHECK(ff->reference_names()[0] == "angle");
  ff->start(s, previous);
  const double t_ff = tau_of(*ff, s, ref, j);
  CHECK(t_ff == doctest::Approx(500.0 * (1.5 - 1.45) + 100.0 * (0.18 + 0.2)).epsilon(1e-14));

  auto fb = make("joint_pd", {{"feedforward", false}, {"kp", 100.0}, {"kd", 500.0}});  // printed pair
  fb->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, joints);
  fb->start(s, previous);
  const double t_fb = tau_of(*fb, s, ref, j);
  CHECK(t_fb == doctest::Approx(100.0 * (1.5 - 1.45) - 500.0 * -0.2).epsilon(1e-14));
  MESSAGE("joint_pd: feed-forward tau = " << t_ff << " N m (expected 63), without = " << t_fb << " (expected 105)");

  // Zero error and matching rates give zero torque with feed-forward.
  s.theta_rad[j] = 1.5;
  s.theta_dot_radps[j] = 0.18;
  CHECK(tau_of(*ff, s, ref, j) == 0.0);

  // Out of lifecycle order, and wrong joint counts.
  auto fresh = make("joint_pd", nlohmann::json::object());
  zmpctl::JointTorques out;
  const std::array<zmpctl::RefSample, 1> refs{ref};
  CHECK(fresh->update(s, refs, out) == zmpctl::Status::not_configured);
  const zmpctl::SetupContext ctx{model, env, 1e-3, "scenario.json", "/phases/ss/laws/1"};
  const std::array<std::size_t, 2> two{0, 1};
  for (const char* plugin : {"joint_pd", "joint_position"}) {
    auto law = make(plugin, nlohmann::json::object());
    try {
      law->configure(ctx, two);
      FAIL("expected a ConfigError");
    } catch (const zmpctl::ConfigError& e) {
      CHECK(e.issues()[0].file == "scenario.json");
      CHECK(e.issues()[0].pointer == "/phases/ss/laws/1/joints");
      CHECK(e.issues()[0].found == "2 joint(s)");
    }
  }
  CHECK_THROWS_AS(make("joint_pd", {{"feedforward", 1}}), zmpctl::ConfigError);
  CHECK_THROWS_AS(make("joint_pd", {{"gravity_compensation", {{"enable", true}}}}), zmpctl::ConfigError);
}

TEST_CASE("joint_position: tau = Kp (theta_ref - theta) - Kd theta', the reference rate ignored") {
  const auto model = biped();
  const zmpctl::Environment env;
  const std::size_t j = model.joint_index("left_ankle");
  const std::array<std::size_t, 1> joints{j};
  auto law = make("joint_position", nlohmann::json::object());
  law->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, joints);
  CHECK(law->reference_names()[0] == "angle");
  zmpctl::State s;
  s.theta_rad[j] = -0.12;
  s.theta_dot_radps[j] = 0.4;
  law->start(s, zmpctl::JointTorques{});
  const double t = tau_of(*law, s, {-0.2, -0.067}, j);
  CHECK(t == doctest::Approx(500.0 * (-0.2 + 0.12) - 30.0 * 0.4).epsilon(1e-14));
  auto custom = make("joint_position", {{"kp", 50.0}, {"kd", 2.0}});
  custom->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, joints);
  custom->start(s, zmpctl::JointTorques{});
  CHECK(tau_of(*custom, s, {0.1, 5.0}, j) == doctest::Approx(50.0 * 0.22 - 2.0 * 0.4).epsilon(1e-14));
  MESSAGE("joint_position: tau = " << t << " N m (expected -52)");
}

TEST_CASE("joint_pd: gravity compensation on a 2-link model holds the far link (both sides)") {
  const auto model = two_link();
  const std::array<std::size_t, 1> joints{0};
  for (double alpha : {0.0, 0.2}) {
    zmpctl::Environment env;
    env.slope_rad = alpha;
    const zmpctl::Vec2 gv = env.gravity_vector();
    REQUIRE(gv.x == doctest::Approx(-kG * std::sin(alpha)));
    REQUIRE(gv.y == doctest::Approx(-kG * std::cos(alpha)));
    auto arm_side = make(
        "joint_pd", {{"kp", 0.0}, {"kd", 0.0}, {"gravity_compensation", {{"enabled", true}, {"base_link", "base"}}}});
    auto base_side = make(
        "joint_pd", {{"kp", 0.0}, {"kd", 0.0}, {"gravity_compensation", {{"enabled", true}, {"base_link", "arm"}}}});
    arm_side->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, joints);
    base_side->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, joints);
    for (double q : {0.0, 0.4, -1.1, 2.5}) {
      INFO("alpha = " << alpha << ", q = " << q);
      zmpctl::State s;
      s.theta_rad[0] = kSign * q + kOffset;
      arm_side->start(s, zmpctl::JointTorques{});
      base_side->start(s, zmpctl::JointTorques{});
      const zmpctl::RefSample ref{s.theta_rad[0], 0.0};

      // Base fixed at its reference pose: the arm's CoM is at d·(cos q, sin q) from the hinge.
      // Gravity moment on the arm, M = d·m·(cos q g_y − sin q g_x) = −m g d cos(q + α); the hinge
      // must give the arm u = −M, and τ = u/s.
      const double tau_arm = tau_of(*arm_side, s, ref, 0);
      const double m_arm = kArmD * kArmMass * (std::cos(q) * gv.y - std::sin(q) * gv.x);
      CHECK(m_arm == doctest::Approx(-kArmMass * kG * kArmD * std::cos(q + alpha)).epsilon(1e-12));
      CHECK(tau_arm == doctest::Approx(kArmMass * kG * kArmD * std::cos(q + alpha) / kSign).epsilon(1e-12));
      // Static check: the net moment on the arm (hinge u = s·τ plus gravity) is zero, so a
      // horizontal arm (q = 0, α = 0) does not accelerate.
      CHECK(std::abs(kSign * tau_arm + m_arm) < 1e-12);

      // Arm fixed at its reference pose: the base is rotated by −q about the hinge. The base gets
      // −u from the hinge, so it is held when −u = −M_base.
      const double tau_base = tau_of(*base_side, s, ref, 0);
      const double m_base = cross_z(rot(kBaseComRel, -q), kBaseMass * gv);
      CHECK(std::abs(-kSign * tau_base + m_base) < 1e-12);
      if (q == 0.0 && alpha == 0.0)
        MESSAGE("horizontal arm: tau_gc = " << tau_arm << " N m, m g d = " << kArmMass * kG * kArmD
                                            << "; base side tau_gc = " << tau_base << " N m");
    }
  }
}

TEST_CASE("joint_pd: gravity compensation with the external force, and the PD on top") {
  const auto model = two_link();
  const std::array<std::size_t, 1> joints{0};
  zmpctl::Environment env;
  env.external_force_n = {1.5, -2.0};
  env.external_force_link = "arm";
  auto arm_side = make(
      "joint_pd", {{"kp", 40.0}, {"kd", 3.0}, {"gravity_compensation", {{"enabled", true}, {"base_link", "base"}}}});
  auto base_side =
      make("joint_pd", {{"kp", 0.0}, {"kd", 0.0}, {"gravity_compensation", {{"enabled", true}, {"base_link", "arm"}}}});
  arm_side->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, joints);
  base_side->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, joints);
  const double q = 0.7;
  zmpctl::State s;
  s.theta_rad[0] = kSign * q + kOffset;
  s.theta_dot_radps[0] = 0.5;
  arm_side->start(s, zmpctl::JointTorques{});
  base_side->start(s, zmpctl::JointTorques{});
  const zmpctl::RefSample ref{s.theta_rad[0] + 0.01, -0.2};
  const zmpctl::Vec2 r{kArmD * std::cos(q), kArmD * std::sin(q)};
  const double m_arm = cross_z(r, kArmMass * env.gravity_vector()) + cross_z(r, env.external_force_n);
  const double pd = 40.0 * 0.01 + 3.0 * (-0.2 - 0.5);
  CHECK(tau_of(*arm_side, s, ref, 0) == doctest::Approx(pd - m_arm / kSign).epsilon(1e-12));
  // The force acts on the arm, i.e. on the base_link side for base_side: not compensated there.
  const double m_base = cross_z(rot(kBaseComRel, -q), kBaseMass * env.gravity_vector());
  CHECK(tau_of(*base_side, s, ref, 0) == doctest::Approx(m_base / kSign).epsilon(1e-12));
}

TEST_CASE("joint_pd: gravity compensation on biped5_xf07 vs hand statics") {
  const auto model = biped();
  zmpctl::Environment env;
  env.slope_rad = 0.2;
  env.external_force_n = {-2.0, 0.5};  // on the body (default link)
  const zmpctl::Vec2 gv = env.gravity_vector();
  {
    // Swing-hip case: left hip, body held at its reference pose. The far side is the left leg
    // (1.25 kg at 0.1 m below the hip) and the left foot (0.02 kg at 0.2 m); θ_LH = π/2 + q
    // (body→leg), so they sit at rotate((0, −ℓ), q) from the hip.
    const std::size_t j = model.joint_index("left_hip");
    const std::array<std::size_t, 1> joints{j};
    auto law = make("joint_pd",
                    {{"kp", 0.0}, {"kd", 0.0}, {"gravity_compensation", {{"enabled", true}, {"base_link", "body"}}}});
    law->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, joints);
    for (double q : {0.0, 0.3, -0.45}) {
      zmpctl::State s;
      s.theta_rad[j] = std::numbers::pi / 2 + q;
      s.theta_rad[model.joint_index("left_ankle")] = 0.17;  // the foot's CoM is at the ankle
      law->start(s, zmpctl::JointTorques{});
      const double moment = cross_z(rot({0.0, -0.1}, q), 1.25 * gv) + cross_z(rot({0.0, -0.2}, q), 0.02 * gv);
      const double expected = -moment;  // child side held, s = +1
      const double tau = tau_of(*law, s, {s.theta_rad[j], 0.0}, j);
      CHECK(tau == doctest::Approx(expected).epsilon(1e-10));
      if (q == 0.3)
        MESSAGE("left hip, body held, q = 0.3, alpha = 0.2: tau_gc = " << tau << " N m (hand " << expected << ")");
    }
  }
  {
    // Support-hip case: right hip, right foot held. Far side: body (2.5 kg, with the external
    // force), left leg, left foot. In the reference pose rotated by q about the right hip
    // (right hip leg→body: θ_RH = π/2 + q; right ankle θ = 0).
    const std::size_t j = model.joint_index("right_hip");
    const std::array<std::size_t, 1> joints{j};
    auto law =
        make("joint_pd",
             {{"kp", 0.0}, {"kd", 0.0}, {"gravity_compensation", {{"enabled", true}, {"base_link", "right_foot"}}}});
    law->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, joints);
    const double q = 0.25;
    zmpctl::State s;
    s.theta_rad[j] = std::numbers::pi / 2 + q;
    s.theta_rad[model.joint_index("left_hip")] = std::numbers::pi / 2;
    law->start(s, zmpctl::JointTorques{});
    const zmpctl::Vec2 hip{-0.07, 0.2};
    auto rel = [&](zmpctl::Vec2 p) { return rot({p.x - hip.x, p.y - hip.y}, q); };
    const double moment = cross_z(rel({0.0, 0.2}), 2.5 * gv) + cross_z(rel({0.07, 0.1}), 1.25 * gv) +
                          cross_z(rel({0.07, 0.0}), 0.02 * gv) + cross_z(rel({0.0, 0.2}), env.external_force_n);
    const double tau = tau_of(*law, s, {s.theta_rad[j], 0.0}, j);
    CHECK(tau == doctest::Approx(-moment).epsilon(1e-10));
    MESSAGE("right hip, right foot held, q = 0.25: tau_gc = " << tau << " N m (hand " << -moment << ")");
  }
  // Refusals: no base link, unknown base link with a suggestion.
  const std::array<std::size_t, 1> joints{model.joint_index("left_hip")};
  const zmpctl::SetupContext ctx{model, env, 1e-3, "scenario.json", "/phases/ss/laws/2"};
  auto empty = make("joint_pd", {{"gravity_compensation", {{"enabled", true}}}});
  try {
    empty->configure(ctx, joints);
    FAIL("expected a ConfigError");
  } catch (const zmpctl::ConfigError& e) {
    CHECK(e.issues()[0].pointer == "/phases/ss/laws/2/params/gravity_compensation/base_link");
    CHECK(e.issues()[0].expected.find("body") != std::string::npos);
  }
  auto typo = make("joint_pd", {{"gravity_compensation", {{"enabled", true}, {"base_link", "bdy"}}}});
  try {
    typo->configure(ctx, joints);
    FAIL("expected a ConfigError");
  } catch (const zmpctl::ConfigError& e) {
    CHECK(e.issues()[0].file == "scenario.json");
    CHECK(e.issues()[0].hint == "did you mean \"body\"?");
    MESSAGE(std::string(e.what()));
  }
  // Disabled compensation ignores base_link.
  auto off = make("joint_pd", {{"gravity_compensation", {{"enabled", false}, {"base_link", "bdy"}}}});
  CHECK_NOTHROW(off->configure(ctx, joints));
}

TEST_CASE("joint_pd and joint_position: update() allocates nothing") {
  const auto model = biped();
  zmpctl::Environment env;
  env.slope_rad = 0.1;
  const std::size_t j = model.joint_index("right_hip");
  const std::array<std::size_t, 1> joints{j};
  std::vector<zmpctl::PluginPtr<zmpctl::ControlLaw>> laws;
  laws.push_back(make("joint_pd", nlohmann::json::object()));
  laws.push_back(make("joint_pd", {{"gravity_compensation", {{"enabled", true}, {"base_link", "right_foot"}}}}));
  laws.push_back(make("joint_position", nlohmann::json::object()));
  zmpctl::State s;
  for (auto& law : laws) {
    law->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, joints);
    law->start(s, zmpctl::JointTorques{});
  }
  std::array<zmpctl::RefSample, 1> ref{};
  zmpctl::JointTorques out;
  double sum = 0.0;
  zmpctl::test::AllocationCounter alloc;
  for (int k = 0; k < 10000; ++k) {
    s.theta_rad[j] = 1.5 + 0.3 * std::sin(1e-3 * k);
    ref[0] = {1.6, 0.01};
    for (auto& law : laws) {
      (void)law->update(s, ref, out);
      sum += out.tau_nm[j];
    }
  }
  CHECK(alloc.count() == 0);
  CHECK(std::isfinite(sum));
}

TEST_CASE("joint_pd bumpless: continuous at entry, the rate part Kd theta'(t0) fades, the rest is held") {
  const auto model = biped();
  const zmpctl::Environment env;
  const std::size_t j = model.joint_index("right_hip");
  const std::array<std::size_t, 1> joints{j};
  auto law = make("joint_pd", {{"bumpless", true}, {"bumpless_rate_tau_s", 0.05}});  // kp 500, kd 100
  law->configure(zmpctl::SetupContext{model, env, 1e-4, "test", "/law"}, joints);
  zmpctl::State s;
  s.t_s = 16.0;
  s.theta_rad[j] = 2.04;
  s.theta_dot_radps[j] = 0.094;  // the seek rate at a touchdown
  zmpctl::JointTorques previous;
  previous.tau_nm[j] = 0.58;  // what the swing hip applied: the leg's gravity load
  law->start(s, previous);
  const zmpctl::RefSample hold{2.04, 0.0};
  // First tick: the torque continues.
  CHECK(tau_of(*law, s, hold, j) == doctest::Approx(0.58).epsilon(1e-12));
  // PD at entry = 500*0 + 100*(0 - 0.094) = -9.4: rate part 9.4 fades, static bias 0.58 stays.
  s.t_s = 16.05;
  s.theta_rad[j] = 2.041;
  s.theta_dot_radps[j] = 0.0;
  const double expected = 500.0 * (2.04 - 2.041) + 0.58 + 9.4 * std::exp(-1.0);
  CHECK(tau_of(*law, s, hold, j) == doctest::Approx(expected).epsilon(1e-9));
  s.t_s = 18.0;  // long after: only the static bias remains
  CHECK(tau_of(*law, s, hold, j) == doctest::Approx(500.0 * (2.04 - 2.041) + 0.58).epsilon(1e-9));
  // bumpless_rate_tau_s = 0: the damping brakes from the second tick on.
  auto at_once = make("joint_pd", {{"bumpless", true}, {"bumpless_rate_tau_s", 0.0}});
  at_once->configure(zmpctl::SetupContext{model, env, 1e-4, "test", "/law"}, joints);
  s.t_s = 16.0;
  s.theta_rad[j] = 2.04;
  s.theta_dot_radps[j] = 0.094;
  at_once->start(s, previous);
  CHECK(tau_of(*at_once, s, hold, j) == doctest::Approx(0.58).epsilon(1e-12));
  s.t_s = 16.0001;
  CHECK(tau_of(*at_once, s, hold, j) == doctest::Approx(0.58 - 9.4).epsilon(1e-9));
}
