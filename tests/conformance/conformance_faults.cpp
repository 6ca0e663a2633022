// Conformance 7 and the backend contract: blow-ups are reported as a Status (never an
// abort), the lifecycle is enforced, the per-tick path does not allocate, describe() reports
// the model as built, and parameters go through the plugin's schema.
#include <algorithm>
#include <limits>

#include "conformance_support.hpp"
#include "zmpctl/error.hpp"

namespace zc = zmpctl::conformance;
using namespace zmpctl;

namespace {
bool is_blow_up(Status s) { return s == Status::not_finite || s == Status::runaway || s == Status::engine_error; }
}  // namespace

TEST_CASE("conformance: a huge torque is caught as a non-ok status, and reset recovers") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"unilateral", "welded"})) continue;
    for (const ContactMode mode : {ContactMode::unilateral, ContactMode::welded}) {
      const std::string mode_name = zc::str(mode);
      CAPTURE(mode_name);
      Environment env = zc::environment(mode);
      zc::Rig rig(name, zc::single_link_model(), env);
      // 1e30 N m: the state leaves any plausible range at once; the largest double overflows
      // the engine's arithmetic (ODE then reports an internal error through its handlers).
      for (const double tau : {1e30, std::numeric_limits<double>::max()}) {
        CAPTURE(tau);
        rig.reset(zc::initial(0.0));
        Status s = Status::ok;
        int steps = 0;
        for (; steps < 2000 && s == Status::ok; ++steps) s = rig.step(tau);
        MESSAGE(name << " (" << zc::str(mode) << "): tau = " << tau << " N m gave " << zc::str(s) << " after " << steps
                     << " steps");
        CHECK(is_blow_up(s));
        // The fault is latched until reset: stepping on does not pretend all is well.
        CHECK(rig.backend->advance(rig.h) != Status::ok);
        CHECK(rig.backend->read(rig.frame) != Status::ok);
        // reset brings back a working simulation.
        rig.reset(zc::initial(0.0));
        for (int i = 0; i < 100; ++i) rig.step_ok(zc::ankle_pd(rig.frame, 0.0));
        CHECK(std::fabs(rig.frame.theta_rad[0]) < 1e-3);
      }
    }
  }
}

TEST_CASE("conformance: a NaN torque is refused by write and never reaches the engine") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    zc::Rig rig(name, zc::single_link_model(), Environment{});
    rig.reset(zc::initial(0.0));
    rig.command.tau_nm[0] = std::numeric_limits<double>::quiet_NaN();
    CHECK(rig.backend->write(rig.command, rig.contacts) == Status::not_finite);
    CHECK(rig.backend->advance(rig.h) == Status::ok);
    CHECK(rig.backend->read(rig.frame) == Status::ok);
    CHECK(std::isfinite(rig.frame.theta_rad[0]));
    CHECK(std::isfinite(rig.frame.cell_force_n[0]));
  }
}

TEST_CASE("conformance: calls out of lifecycle order are refused") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    auto backend = zc::make_backend(name);
    SensorFrame frame{};
    ActuatorCommand command{};
    ContactRequest contacts{};
    CHECK(backend->read(frame) == Status::not_configured);
    CHECK(backend->write(command, contacts) == Status::not_configured);
    CHECK(backend->advance(backend->physics_step_s()) == Status::not_configured);
    CHECK_THROWS(backend->reset(zc::initial(0.0)));  // before load
    backend->load(zc::single_link_model(), Environment{});
    CHECK(backend->advance(backend->physics_step_s()) == Status::not_configured);  // before reset
    InitialState bad = zc::initial(0.0);
    bad.base_link = 7;
    CHECK_THROWS(backend->reset(bad));
  }
}

TEST_CASE("conformance: reset places the robot at the requested angles, at rest") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"unilateral", "welded", "ground_truth"})) continue;
    for (const ContactMode mode : {ContactMode::unilateral, ContactMode::welded}) {
      zc::Rig rig(name, zc::single_link_model(), zc::environment(mode));
      for (const double theta0 : {0.0, 0.3, -0.7}) {
        rig.reset(zc::initial(theta0));
        CHECK(rig.frame.theta_rad[0] == doctest::Approx(theta0).epsilon(1e-12));
        CHECK(rig.frame.theta_dot_radps[0] == 0.0);
        CHECK(rig.frame.t_s == 0.0);
        CHECK((rig.frame.status & kSensorSimulated) != 0u);
        // Ground truth agrees with the model's forward kinematics.
        LinkPoses truth{}, fk{};
        REQUIRE(rig.backend->ground_truth(truth));
        std::array<double, kMaxJoints> th{};
        th[0] = theta0;
        forward_kinematics(rig.model, 0, Pose2{}, std::span<const double>(th.data(), 1), fk);
        for (std::size_t i = 0; i < rig.model.links().size(); ++i) {
          CHECK(truth[i].position.x == doctest::Approx(fk[i].position.x).epsilon(1e-12).scale(1.0));
          CHECK(truth[i].position.y == doctest::Approx(fk[i].position.y).epsilon(1e-12).scale(1.0));
          CHECK(truth[i].angle_rad == doctest::Approx(fk[i].angle_rad).epsilon(1e-12).scale(1.0));
        }
      }
    }
  }
}

TEST_CASE("conformance: the per-tick path allocates nothing") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"unilateral", "welded"})) continue;
    for (const ContactMode mode : {ContactMode::unilateral, ContactMode::welded}) {
      zc::Rig rig(name, zc::single_link_model(), zc::environment(mode));
      rig.reset(zc::initial(0.1));
      for (int i = 0; i < 10; ++i) rig.step_ok(zc::ankle_pd(rig.frame, 0.1));  // warm-up
      test::AllocationCounter counter;
      for (int i = 0; i < 2000; ++i) {
        rig.contacts.weld[0] = mode == ContactMode::welded && (i / 500) % 2 == 0;  // release, re-weld
        (void)rig.step(zc::ankle_pd(rig.frame, 0.1));
      }
      const auto count = counter.count();
      // A backend whose engine allocates inside its own step (Simbody's Integrator::stepTo
      // builds an error-estimate Vector per step) declares it; the count is then reported, not
      // required to be zero: our side of its per-tick path is fixed arrays (see its README).
      const BackendInfo info = rig.backend->describe();
      if (std::find(info.capabilities.begin(), info.capabilities.end(), "engine_allocates") !=
          info.capabilities.end()) {
        MESSAGE(name << " (" << zc::str(mode) << "): skipped: capability 'engine_allocates': " << count
                     << " allocations in 2000 ticks inside the engine's step");
        continue;
      }
      CHECK(count == 0);
    }
  }
}

TEST_CASE("conformance: describe() names the engine and the model as built") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    zc::Rig rig(name, zc::single_link_model(), Environment{});
    rig.reset(zc::initial(0.0));
    const BackendInfo info = rig.backend->describe();
    CHECK(info.name == name);
    CHECK(!info.engine.empty());
    CHECK(!info.engine_version.empty());
    CHECK(info.physics_step_s == rig.h);
    auto has = [&](const std::vector<std::string>& v, const char* s) {
      return std::find(v.begin(), v.end(), s) != v.end();
    };
    CHECK(has(info.capabilities, "unilateral"));
    CHECK(has(info.capabilities, "welded"));
    CHECK(has(info.honoured, "slope_rad"));
    REQUIRE(info.links.size() == rig.model.links().size());
    for (std::size_t i = 0; i < info.links.size(); ++i) {
      CHECK(info.links[i].name == rig.model.links()[i].name);
      CHECK(info.links[i].mass_kg == doctest::Approx(rig.model.links()[i].mass_kg));
      CHECK(info.links[i].inertia_kgm2 == doctest::Approx(rig.model.links()[i].inertia_kgm2));
    }
    CHECK(info.links[1].com_m.y == doctest::Approx(0.2));
  }
}

TEST_CASE("conformance: backend parameters are checked against the plugin's schema") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    CHECK_THROWS_AS(
        test::registry().create<Backend>(name, nlohmann::json{{"no_such_key", 1}}, "conformance", "/backends/" + name),
        ConfigError);
  }
}

TEST_CASE("conformance: an external force on an unknown link is a config error at load") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    auto backend = zc::make_backend(name);
    Environment env;
    env.external_force_n = {1.0, 0.0};
    env.external_force_link = "bdy";
    CHECK_THROWS_AS(backend->load(zc::single_link_model(), env), ConfigError);
  }
}
