// The Simbody backend's own realisation of the drive mechanics (sims/simbody/README.md "Drives"):
// the creep of its regularised stiction against the closed form of the regularisation, the
// refusal of a rotor without inertia on a compliant transmission, and the geared rotor's reaction
// on the parent (angular momentum of a free robot). The engine-neutral closed forms are the
// conformance cases (tests/conformance/conformance_actuators.cpp).
#include <doctest/doctest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support.hpp"
#include "zmpctl/backend.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/model.hpp"

using namespace zmpctl;

namespace {

constexpr double kG = 9.81;
// Heavy bob: a 0.6 m uniform rod of 5 kg hanging from a welded foot (as the conformance cases).
constexpr double kMass = 5.0, kDist = 0.3, kInertiaCom = 5.0 * 0.36 / 12.0;

RobotModel pendulum(nlohmann::json actuator) {
  return test::actuated_pendulum(kMass, kDist, kInertiaCom, std::move(actuator), "test_simbody_drives.cpp");
}

struct Run {
  PluginPtr<Backend> backend;
  RobotModel model;
  SensorFrame frame{};
  ActuatorCommand command{};
  ContactRequest contacts{};

  Run(const nlohmann::json& params, RobotModel m, const Environment& env)
      : backend(test::registry().create<Backend>("simbody", params, "test", "/backends/simbody")), model(std::move(m)) {
    REQUIRE(backend);
    backend->load(model, env);
    backend->activate();
    command.mode = ActuatorMode::torque;
    contacts.weld.fill(env.contact == ContactMode::welded);
  }
  void reset(double theta0) {
    InitialState init;
    init.theta_rad[0] = theta0;
    init.base_link = 0;
    init.base_pose.position = {0.0, 1.0};  // lifted: nothing touches the ground
    backend->reset(init);
    REQUIRE(backend->read(frame) == Status::ok);
  }
  void step(double tau) {
    command.tau_nm[0] = tau;
    REQUIRE(backend->write(command, contacts) == Status::ok);
    REQUIRE(backend->advance(backend->physics_step_s()) == Status::ok);
    REQUIRE(backend->read(frame) == Status::ok);
  }
};

Environment welded() {
  Environment env;
  env.contact = ContactMode::welded;
  env.gravity_mps2 = kG;
  return env;
}

}  // namespace

TEST_CASE("simbody drives: a load below stiction creeps at joint_friction_speed * load / stiction") {
  // Steady creep: no acceleration, so the regularised friction equals the load, and on its linear
  // ramp τ_s·ω/ω_ε = τ_load gives ω = ω_ε·τ_load/τ_s (simbody_drives.hpp).
  const double tau_c = 0.4, tau_s = 0.5, theta0 = 0.02;
  const double load = kMass * kG * kDist * std::sin(theta0);  // 0.294 N m < τ_s
  for (const double speed : {1e-3, 2e-4}) {
    CAPTURE(speed);
    Run run({{"joint_friction_speed_radps", speed}}, pendulum({{"coulomb_nm", tau_c}, {"stiction_nm", tau_s}}),
            welded());
    run.reset(theta0);
    // Settle (the time constant of the ramp is I/(τ_s/ω_ε) ≤ 1.2 ms), then measure over 0.5 s.
    for (int i = 0; i < 1000; ++i) run.step(0.0);
    const double t0 = run.frame.t_s, th0 = run.frame.theta_rad[0];
    for (int i = 0; i < 5000; ++i) run.step(0.0);
    const double rate = (run.frame.theta_rad[0] - th0) / (run.frame.t_s - t0);
    const double expected = -speed * load / tau_s;  // θ falls toward 0 (gravity restores)
    MESSAGE("creep " << rate << " rad/s, closed form " << expected << " rad/s");
    CHECK(rate == doctest::Approx(expected).epsilon(0.02));
    CHECK(std::fabs(rate) < 1e-3);  // the conformance bound (1 mrad/s)
  }
}

TEST_CASE("simbody drives: a compliant transmission without rotor inertia is refused at load") {
  auto backend = test::registry().create<Backend>("simbody", nlohmann::json::object(), "test", "/backends/simbody");
  const RobotModel model = pendulum({{"gear_ratio", 100.0}, {"stiffness_nm_per_rad", 100.0}});
  try {
    backend->load(model, welded());
    FAIL("load accepted a massless rotor on a compliant transmission");
  } catch (const ConfigError& e) {
    REQUIRE(e.issues().size() == 1);
    CHECK(e.issues()[0].pointer == "/joints/0/actuator/rotor_inertia_kgm2");
    CHECK(e.issues()[0].message.find("compliant transmission") != std::string::npos);
  }
}

TEST_CASE("simbody drives: a free robot driven through a compliant drive keeps zero angular momentum") {
  // No gravity, unilateral contact, the robot lifted: nothing external acts, so the angular
  // momentum about the system's CoM stays 0 while the drive turns the rotor against the foot and
  // the transmission turns the bob:
  //   H = Σ_links [I_i ω_i + m_i (c_i − c) × ċ_i] + J_r (ω_foot + N q̇_r) = 0,
  // with q̇_r the rotor's rate in joint units from the encoder (θ̇ = angle_sign·q̇). The rotor term
  // is about 3 % of the bob's: leaving it out (or a drive that did not react on the foot) fails.
  const double n = 10.0, j_r = 1e-4;
  Environment env;
  env.contact = ContactMode::unilateral;
  env.gravity_mps2 = 0.0;
  Run run(nlohmann::json::object(),
          pendulum({{"gear_ratio", n}, {"rotor_inertia_kgm2", j_r}, {"stiffness_nm_per_rad", 100.0}}), env);
  run.reset(0.0);
  const auto& links = run.model.links();
  LinkPoses before{}, now{}, after{};
  for (int i = 0; i < 300; ++i) run.step(0.5);
  REQUIRE(run.backend->ground_truth(before));
  run.step(0.5);
  REQUIRE(run.backend->ground_truth(now));
  const double qdot_r = run.model.joints()[0].angle_sign * run.frame.theta_dot_radps[0];
  run.step(0.5);
  REQUIRE(run.backend->ground_truth(after));
  const double h = run.backend->physics_step_s();
  double m_total = 0.0;
  Vec2 c{};
  for (std::size_t i = 0; i < links.size(); ++i) {
    m_total += links[i].mass_kg;
    c = c + links[i].mass_kg * now[i].apply(links[i].com_m);
  }
  c = (1.0 / m_total) * c;
  double h_links = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < links.size(); ++i) {
    const double w = (after[i].angle_rad - before[i].angle_rad) / (2.0 * h);  // central differences
    const Vec2 v = (1.0 / (2.0 * h)) * (after[i].apply(links[i].com_m) - before[i].apply(links[i].com_m));
    const Vec2 r = now[i].apply(links[i].com_m) - c;
    const double hi = links[i].inertia_kgm2 * w + links[i].mass_kg * (r.x * v.y - r.y * v.x);
    h_links += hi;
    scale = std::max(scale, std::fabs(hi));
  }
  const double w_foot = (after[0].angle_rad - before[0].angle_rad) / (2.0 * h);
  const double h_rotor = j_r * (w_foot + n * qdot_r);
  MESSAGE("links " << h_links << ", rotor " << h_rotor << ", largest link term " << scale << " N m s");
  CHECK(std::fabs(h_rotor) > 0.01 * scale);
  CHECK(std::fabs(h_links + h_rotor) < 1e-4 * scale);
}
