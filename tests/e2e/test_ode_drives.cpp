// ODE's realisation of the actuator block's mechanics (sims/ode/README.md "Drives"): what its
// README claims beyond the engine-neutral conformance cases (tests/conformance/conformance_actuators.cpp):
// the creep of a joint held by stiction, the static deflection of the compliant transmission,
// the refusals at load, and an allocation-free tick with the paper's robot.
#include <doctest/doctest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support.hpp"
#include "zmpctl/backend.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/host/plugin_loader.hpp"
#include "zmpctl/host/runner.hpp"

using namespace zmpctl;

namespace {

constexpr double kG = 9.81;
/// ODE's rotor gear M (sims/ode/ode_drives.hpp kRotorGear; ODE headers stay in sims/ode).
constexpr double kRotorGearForTest = 100.0;
constexpr double kMass = 5.0, kDist = 0.3, kInertiaCom = 5.0 * 0.6 * 0.6 / 12.0;  // 0.6 m, 5 kg rod

/// A rod hanging from a welded foot (as in the conformance pendulum), with @p actuator at the pivot.
RobotModel pendulum(nlohmann::json actuator) {
  return test::actuated_pendulum(kMass, kDist, kInertiaCom, std::move(actuator), "test_ode_drives.cpp");
}

PluginPtr<Backend> make_ode() {
  return test::registry().create<Backend>("ode", nlohmann::json::object(), "test", "/backends/ode");
}

struct Pendulum {
  PluginPtr<Backend> backend = make_ode();
  RobotModel model;
  SensorFrame frame{};
  ActuatorCommand command{};
  ContactRequest contacts{};
  double h = 0.0;

  Pendulum(RobotModel m, double theta0) : model(std::move(m)) {
    Environment env;
    env.contact = ContactMode::welded;
    env.gravity_mps2 = kG;
    backend->load(model, env);
    backend->activate();
    h = backend->physics_step_s();
    InitialState init;
    init.theta_rad[0] = theta0;
    init.base_pose.position = {0.0, 1.0};
    backend->reset(init);
    command.mode = ActuatorMode::torque;
    contacts.weld.fill(true);
    REQUIRE(backend->read(frame) == Status::ok);
  }
  void run(double seconds) {
    for (long i = 0; i < std::lround(seconds / h); ++i) {
      REQUIRE(backend->write(command, contacts) == Status::ok);
      REQUIRE(backend->advance(h) == Status::ok);
      REQUIRE(backend->read(frame) == Status::ok);
    }
  }
  double link_theta() const {
    LinkPoses poses{};
    REQUIRE(backend->ground_truth(poses));
    const Joint& j = model.joints()[0];
    return j.theta_from_q(poses[j.child].angle_rad - poses[j.parent].angle_rad);
  }
};

/// The ConfigError's issue pointers, or "" if loading @p model succeeds.
std::string load_refusal(const RobotModel& model) {
  auto backend = make_ode();
  Environment env;
  env.contact = ContactMode::welded;
  try {
    backend->load(model, env);
  } catch (const ConfigError& e) {
    std::string out;
    for (const auto& i : e.issues()) out += i.pointer + " ";
    return out;
  }
  return "";
}

}  // namespace

TEST_CASE("ode drives: a joint held by stiction does not creep (rate below 1e-8 rad/s)") {
  // Gravity torque m g d sin(0.02) = 0.294 N m < tau_s = 0.5: the friction constraint holds it.
  // The creep the README states: the constraint's velocity residual cfm * tau = 1e-10 * 0.3.
  Pendulum p(pendulum({{"coulomb_nm", 0.4}, {"stiction_nm", 0.5}}), 0.02);
  p.run(1.0);
  const double theta1 = p.frame.theta_rad[0];
  p.run(1.0);
  const double creep = std::fabs(p.frame.theta_rad[0] - theta1) / 1.0;
  MESSAGE("ode: creep " << creep << " rad/s, rate " << p.frame.theta_dot_radps[0] << " rad/s");
  CHECK(creep < 1e-8);
  CHECK(std::fabs(p.frame.theta_dot_radps[0]) < 1e-8);
  CHECK(std::fabs(p.frame.theta_rad[0] - 0.02) < 1e-6);
}

TEST_CASE("ode drives: the compliant transmission deflects by m g d sin(theta) / k + backlash / 2 under a held rotor") {
  // The rotor is held by stiction (tau_s = 5 N m, above the spring torque's overshoot of about
  // twice the static 1.1 N m when the link falls through the free play); the link settles
  // (c = 5 N m s/rad) where the spring carries gravity: k dz(theta_r - theta_l) = m g d sin(theta_l).
  const double k = 100.0, backlash = 0.01, theta0 = 0.1;
  Pendulum p(pendulum({{"gear_ratio", 100.0},
                       {"rotor_inertia_kgm2", 1e-6},
                       {"coulomb_nm", 4.0},
                       {"stiction_nm", 5.0},
                       {"stiffness_nm_per_rad", k},
                       {"damping_nms_per_rad", 5.0},
                       {"backlash_rad", backlash}}),
             theta0);
  p.run(4.0);
  const double rotor = p.frame.theta_rad[0], link = p.link_theta();
  // Fixed point of δ = m g d sin(θ0 − δ)/k + b/2 (θ_l = θ0 − δ: gravity pulls θ toward 0).
  double delta = 0.0;
  for (int i = 0; i < 50; ++i) delta = kMass * kG * kDist * std::sin(theta0 - delta) / k + backlash / 2.0;
  MESSAGE("ode: rotor " << rotor << " rad, link " << link << " rad, deflection " << rotor - link << ", closed form "
                        << delta);
  CHECK(rotor == doctest::Approx(theta0).epsilon(1e-6));
  CHECK(rotor - link == doctest::Approx(delta).epsilon(1e-3));
}

TEST_CASE("ode drives: refused at load, naming the field: compliance without rotor inertia, an unstable spring") {
  CHECK(load_refusal(pendulum({{"stiffness_nm_per_rad", 100.0}})) == "/joints/0/actuator/rotor_inertia_kgm2 ");
  // k = 1e8 on N^2 J_r = 0.01: (omega h)^2 = 1e8 / 0.0099 * 1e-8 = 10 > 1 (explicit Euler's limit is 4).
  CHECK(load_refusal(pendulum({{"gear_ratio", 100.0}, {"rotor_inertia_kgm2", 1e-6}, {"stiffness_nm_per_rad", 1e8}})) ==
        "/joints/0/actuator/stiffness_nm_per_rad ");
  // The same drive at k = 500 N m/rad (the motor class's upper end) loads: margin 5e-4.
  CHECK(load_refusal(pendulum({{"gear_ratio", 100.0}, {"rotor_inertia_kgm2", 1e-6}, {"stiffness_nm_per_rad", 500.0}}))
            .empty());
}

TEST_CASE("ode drives: a control tick allocates nothing with the paper's robot (rigid ankles, compliant hips)") {
  LoadOptions o;
  o.set = {"robot=../robots/biped5_paper.json", "run.duration_s=3"};
  o.backend = "ode";
  const Scenario sc = load_scenario(test::source_path("configs/scenarios/weight_shift.json").string(), o);
  REQUIRE(sc.robot.has_actuators());
  Runner runner(sc, test::registry());
  runner.start();
  for (int i = 0; i < 50; ++i) REQUIRE(runner.tick());
  const test::AllocationCounter counter;
  for (int i = 0; i < 1000; ++i) REQUIRE(runner.tick());
  CHECK(counter.count() == 0);
}

TEST_CASE("ode drives: on a free-floating parent the rotor couples with the parent's rotation by 1/M only") {
  // Two bodies with their CoMs on the hinge, floating (no gravity, 1 m up): translation
  // decouples and the internal torque tau gives, with armature A on the joint coordinate,
  //   qdd = tau (I1 + I2) / (I1 I2 + A (I1 + I2))                       (exact armature)
  // and with ODE's rotor body (inertia A/M^2 geared at -M to the joint, on the parent)
  //   M = [[I1 + I2 + A/M^2, I2 - A/M], [I2 - A/M, I2 + A]],  qdd = tau (M00) / det(M).
  const double i1 = 0.01, i2 = 0.01, n = 100.0, j_r = 3e-6, tau = 0.1;
  const double a = n * n * j_r;  // 0.03 kg m^2
  nlohmann::json doc = nlohmann::json::parse(R"({
    "name": "ode_drive_free_pair",
    "links": [
      {"name": "foot", "mass_kg": 1.0, "inertia_kgm2": 0.01, "com_m": [0.0, 0.0]},
      {"name": "arm", "mass_kg": 1.0, "inertia_kgm2": 0.01, "com_m": [0.0, 0.0]}
    ],
    "joints": [{"name": "pivot", "parent": "foot", "child": "arm", "anchor_m": [0.0, 0.0]}],
    "load_cells": [
      {"name": "toe", "link": "foot", "position_m": [0.1, 0.0]},
      {"name": "heel", "link": "foot", "position_m": [-0.1, 0.0]}
    ],
    "feet": [{"name": "foot", "link": "foot", "inner_cell": "toe", "outer_cell": "heel"}]
  })");
  doc["joints"][0]["actuator"] = {{"gear_ratio", n}, {"rotor_inertia_kgm2", j_r}};
  const RobotModel model = RobotModel::from_json(doc, "test_ode_drives.cpp");
  auto backend = make_ode();
  Environment env;
  env.gravity_mps2 = 0.0;
  backend->load(model, env);
  backend->activate();
  const double h = backend->physics_step_s();
  InitialState init;
  init.base_pose.position = {0.0, 1.0};
  backend->reset(init);
  ActuatorCommand command{};
  command.mode = ActuatorMode::torque;
  command.tau_nm[0] = tau;
  const ContactRequest contacts{};
  SensorFrame frame{};
  const long steps = 100;  // 10 ms: q = qdd t^2 / 2 (semi-implicit Euler: qdd h^2 k (k + 1) / 2)
  for (long k = 0; k < steps; ++k) {
    REQUIRE(backend->write(command, contacts) == Status::ok);
    REQUIRE(backend->advance(h) == Status::ok);
  }
  REQUIRE(backend->read(frame) == Status::ok);
  const double kk = static_cast<double>(steps);
  const double measured = frame.theta_rad[0] / (h * h * kk * (kk + 1.0) / 2.0);
  const double armature = tau * (i1 + i2) / (i1 * i2 + a * (i1 + i2));
  const double m00 = i1 + i2 + a / (kRotorGearForTest * kRotorGearForTest), m01 = i2 - a / kRotorGearForTest;
  const double geared = tau * m00 / (m00 * (i2 + a) - m01 * m01);
  MESSAGE("ode: qdd " << measured << " rad/s^2; exact armature " << armature << ", rotor geared at M " << geared);
  CHECK(measured == doctest::Approx(geared).epsilon(1e-6));
  CHECK(std::fabs(measured - armature) / armature < 2.0 / kRotorGearForTest);  // the stated O(1/M)
}
