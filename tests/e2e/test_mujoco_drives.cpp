// MuJoCo's realisation of the drives' mechanics (sims/mujoco/README.md "Drives"), beyond the
// engine-neutral conformance cases: the creep of a friction-held joint against the closed form of
// MuJoCo's soft friction-loss row, stiction distinct from Coulomb friction (Karnopp: held below
// the breakaway torque, then sliding at Coulomb), the static deflection of the two-mass
// transmission with backlash, the refusals at load, and a drive's step allocating nothing.
#include <doctest/doctest.h>

#ifdef ZMPCTL_TEST_MUJOCO

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support.hpp"
#include "zmpctl/backend.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/host/plugin_loader.hpp"

using namespace zmpctl;

namespace {

constexpr double kG = 9.81;
// The pendulum of the conformance suite (conformance_actuators.cpp): a welded foot lifted to
// y = 1 m carries a uniform rod hanging from a pivot at the foot's CoM.
constexpr double kFootMass = 0.05, kFootInertia = 1.6667e-4;

struct Bob {
  double mass_kg, dist_m, inertia_com_kgm2;
  double pivot_inertia() const { return inertia_com_kgm2 + mass_kg * dist_m * dist_m; }
};
constexpr Bob kLight{1.0, 0.2, 1.0 * 0.4 * 0.4 / 12.0};
constexpr Bob kHeavy{5.0, 0.3, 5.0 * 0.6 * 0.6 / 12.0};

/// The pendulum with @p actuator as the pivot's block (no motor_class: no plausibility ranges).
RobotModel pendulum(const Bob& bob, nlohmann::json actuator) {
  return test::actuated_pendulum(bob.mass_kg, bob.dist_m, bob.inertia_com_kgm2, std::move(actuator),
                                 "test_mujoco_drives.cpp");
}

/// The pivot's diagonal entry of M⁻¹ in the reference pose with the foot free (MuJoCo's
/// dof_invweight0, which scales the friction row's regularisation), by hand: coordinates (x of
/// the foot, foot angle φ, hinge q; y decouples); the bob's CoM moves at ẋ + d (φ' + q') there.
double pivot_invweight0(const Bob& b, double armature) {
  const double m = b.mass_kg, d = b.dist_m, ip = b.pivot_inertia();
  const double M[3][3] = {{kFootMass + m, m * d, m * d}, {m * d, kFootInertia + ip, ip}, {m * d, ip, ip + armature}};
  // (M⁻¹)_qq = cofactor / det.
  const double cof = M[0][0] * M[1][1] - M[0][1] * M[1][0];
  const double det = M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                     M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                     M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
  return cof / det;
}

struct Rig {
  PluginPtr<Backend> backend;
  RobotModel model;
  double h = 0.0;
  SensorFrame frame{};
  ActuatorCommand command{};
  ContactRequest contacts{};

  Rig(RobotModel m, double g, nlohmann::json params = nlohmann::json::object())
      : backend(test::registry().create<Backend>("mujoco", params, "test_mujoco_drives", "/backends/mujoco")),
        model(std::move(m)) {
    Environment env;
    env.contact = ContactMode::welded;
    env.gravity_mps2 = g;
    backend->load(model, env);
    backend->activate();
    h = backend->physics_step_s();
    command.mode = ActuatorMode::torque;
    contacts.weld.fill(true);
  }
  void reset(double theta0) {
    InitialState init;
    init.theta_rad[0] = theta0;
    init.base_pose.position = {0.0, 1.0};
    backend->reset(init);
    REQUIRE(backend->read(frame) == Status::ok);
  }
  void run(double tau, double duration_s) {
    const auto n = static_cast<long>(std::lround(duration_s / h));
    for (long i = 0; i < n; ++i) {
      command.tau_nm[0] = tau;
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
  std::uint64_t counter(const std::string& name) const {
    for (const auto& [n, v] : backend->describe().counters)
      if (n == name) return v;
    return ~std::uint64_t{0};
  }
};

}  // namespace

TEST_CASE("mujoco drives: a joint held by friction creeps at (1 - d) tau_ref invweight0 L / 2") {
  // Two loads from rest: L = m g d sin θ0 below τ_c, and between τ_c and τ_s (held by stiction).
  const double tau_c = 0.4, tau_s = 0.5;
  for (const double theta0 : {0.02, 0.03}) {
    CAPTURE(theta0);
    Rig rig(pendulum(kHeavy, {{"coulomb_nm", tau_c}, {"stiction_nm", tau_s}}), kG);
    rig.reset(theta0);
    const double load = kHeavy.mass_kg * kG * kHeavy.dist_m * std::sin(theta0);
    REQUIRE(load < tau_s);
    rig.run(0.0, 0.1);  // the row settles within a few steps; the rest is steady creep
    const double th0 = rig.frame.theta_rad[0];
    rig.run(0.0, 1.0);
    const double creep = std::fabs(rig.frame.theta_rad[0] - th0) / 1.0;
    // The friction row's solver parameters (mujoco_drives.cpp): τ_ref = 2 h, d = 0.9999.
    const double closed = (1.0 - 0.9999) * 2.0 * rig.h * pivot_invweight0(kHeavy, 0.0) * load / 2.0;
    MESSAGE("load " << load << " N m: creep " << creep << " rad/s, closed form " << closed << " rad/s");
    CHECK(creep == doctest::Approx(closed).epsilon(0.05));
    CHECK(creep < 1e-3);  // the conformance bound (1 mrad/s)
    CHECK(rig.counter("mujoco.stiction_breakaways") == 0);
  }
}

TEST_CASE("mujoco drives: stiction holds up to tau_s, then the joint slides at Coulomb (Karnopp)") {
  const double tau_c = 0.2, tau_s = 0.3;
  Rig rig(pendulum(kLight, {{"coulomb_nm", tau_c}, {"stiction_nm", tau_s}}), 0.0);
  rig.reset(0.0);
  const double i = kLight.pivot_inertia();
  rig.run(0.25, 0.5);  // between τ_c and τ_s: held (creep only)
  CHECK(std::fabs(rig.frame.theta_rad[0]) < 1e-4);
  CHECK(rig.counter("mujoco.stiction_breakaways") == 0);
  rig.run(0.35, 0.01);  // above τ_s: breaks away
  CHECK(rig.counter("mujoco.stiction_breakaways") == 1);
  // Back to 0.25 N m: it keeps sliding, against τ_c only: θ'' = (0.25 − τ_c) / I.
  rig.run(0.25, 0.1);
  const double v0 = rig.frame.theta_dot_radps[0];
  rig.run(0.25, 0.4);
  const double accel = (rig.frame.theta_dot_radps[0] - v0) / 0.4;
  MESSAGE("sliding acceleration " << accel << " rad/s^2, closed form " << (0.25 - tau_c) / i);
  CHECK(accel == doctest::Approx((0.25 - tau_c) / i).epsilon(0.01));
  // No torque: it decelerates at τ_c / I, stops after v/(τ_c/I) and stays (stuck again).
  const double v1 = rig.frame.theta_dot_radps[0];
  const double t_stop = v1 / (tau_c / i);
  rig.run(0.0, 0.5 * t_stop);
  CHECK(rig.frame.theta_dot_radps[0] == doctest::Approx(0.5 * v1).epsilon(0.01));
  rig.run(0.0, 0.5 * t_stop + 0.05);
  const double stopped = rig.frame.theta_rad[0];
  CHECK(std::fabs(rig.frame.theta_dot_radps[0]) < 1e-6);
  rig.run(0.25, 0.5);  // stuck again: holds 0.25 N m once more
  CHECK(std::fabs(rig.frame.theta_rad[0] - stopped) < 1e-4);
  CHECK(rig.counter("mujoco.stiction_breakaways") == 1);
}

TEST_CASE("mujoco drives: two-mass transmission: static deflection tau / k + backlash / 2, encoder on the rotor") {
  const double k = 100.0, backlash = 1.0 * M_PI / 180.0, tau = 0.5;
  Rig rig(pendulum(kLight, {{"gear_ratio", 100.0},
                            {"rotor_inertia_kgm2", 1e-6},
                            {"viscous_nms_per_rad", 0.5},
                            {"stiffness_nm_per_rad", k},
                            {"damping_nms_per_rad", 0.2},
                            {"backlash_rad", backlash}}),
          kG);
  rig.reset(0.0);
  CHECK(rig.frame.theta_rad[0] == 0.0);
  rig.run(tau, 6.0);
  // Equilibrium: gravity m g d sin θ_l = τ through the transmission, k (Δ − b/2) = τ.
  const double link = std::asin(tau / (kLight.mass_kg * kG * kLight.dist_m));
  const double rel = tau / k + backlash / 2.0;
  MESSAGE("link " << rig.link_theta() << " (closed form " << link << "), rotor - link "
                  << rig.frame.theta_rad[0] - rig.link_theta() << " (closed form " << rel << ") rad");
  CHECK(std::fabs(rig.frame.theta_dot_radps[0]) < 1e-4);
  CHECK(rig.link_theta() == doctest::Approx(link).epsilon(1e-3));
  CHECK(rig.frame.theta_rad[0] - rig.link_theta() == doctest::Approx(rel).epsilon(1e-3));
}

TEST_CASE("mujoco drives: a transmission MuJoCo cannot integrate is refused at load, naming the field") {
  auto refused = [](const RobotModel& m, nlohmann::json params, const std::string& pointer, const char* fragment) {
    PluginPtr<Backend> b = test::registry().create<Backend>("mujoco", params, "test", "/backends/mujoco");
    Environment env;
    env.contact = ContactMode::welded;
    try {
      b->load(m, env);
      FAIL("accepted");
    } catch (const ConfigError& e) {
      REQUIRE(!e.issues().empty());
      CHECK(e.issues()[0].pointer == pointer);
      CHECK(std::string(e.what()).find(fragment) != std::string::npos);
    }
  };
  refused(pendulum(kLight, {{"stiffness_nm_per_rad", 100.0}}), nlohmann::json::object(),
          "/joints/0/actuator/rotor_inertia_kgm2", "rotor with inertia");
  refused(pendulum(kLight, {{"gear_ratio", 100.0}, {"rotor_inertia_kgm2", 1e-6}, {"stiffness_nm_per_rad", 100.0}}),
          {{"integrator", "rk4"}}, "/joints/0/actuator/stiffness_nm_per_rad", "rk4");
  // ω = √(k / (N² J_r)) = 1e4 rad/s at h = 0.1 ms: h² ω² = 1, past the refusal's margin.
  refused(pendulum(kLight, {{"gear_ratio", 100.0}, {"rotor_inertia_kgm2", 1e-6}, {"stiffness_nm_per_rad", 1e6}}),
          nlohmann::json::object(), "/joints/0/actuator/stiffness_nm_per_rad", "too stiff");
}

TEST_CASE("mujoco drives: write, advance and read allocate nothing with stiction and a compliant transmission") {
  for (const bool compliant : {false, true}) {
    CAPTURE(compliant);
    nlohmann::json a = {{"gear_ratio", 100.0},
                        {"rotor_inertia_kgm2", 1e-6},
                        {"coulomb_nm", 0.2},
                        {"stiction_nm", 0.3},
                        {"viscous_nms_per_rad", 0.05}};
    if (compliant) a.update({{"stiffness_nm_per_rad", 100.0}, {"backlash_rad", 0.01}, {"damping_nms_per_rad", 0.1}});
    Rig rig(pendulum(kLight, a), kG);
    rig.reset(0.3);
    rig.run(0.0, 0.05);
    rig.command.tau_nm[0] = 0.5;
    bool ok = true;
    const test::AllocationCounter counter;
    for (int i = 0; i < 2000; ++i) {  // swings, sticks and breaks away
      ok = ok && rig.backend->write(rig.command, rig.contacts) == Status::ok;
      ok = ok && rig.backend->advance(rig.h) == Status::ok;
      ok = ok && rig.backend->read(rig.frame) == Status::ok;
    }
    const long n = counter.count();
    const test::AllocationCounter probe;  // the counter is live: describe() allocates
    (void)rig.backend->describe();
    CHECK(probe.count() > 0);
    CHECK(ok);
    CHECK(n == 0);
  }
}

#endif  // ZMPCTL_TEST_MUJOCO
