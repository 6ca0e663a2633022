// Law "landed_load" (the stance ankle in the HOLD after touchdown): through the real loader on
// biped5_xf07, against the law's formula computed here by hand, the sign s from the feet's
// geometry (the landed foot on the T side of the stance foot: s = +1), the bumpless start, the
// error clamp, the config errors a user can cause, and no allocation in update(). The physics
// (the landed foot's load settles at F_d and the stance CoP sits at F_L D / F_stance, the
// closed-chain statics) is checked on a real engine in tests/e2e/test_stepping.cpp.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <fstream>
#include <string>

#include "plugin_schema_check.hpp"
#include "test_support.hpp"
#include "zmpctl/command.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/law.hpp"
#include "zmpctl/model.hpp"
#include "zmpctl/setup.hpp"
#include "zmpctl/state.hpp"

namespace {

zmpctl::PluginPtr<zmpctl::ControlLaw> make(const nlohmann::json& params) {
  return zmpctl::test::registry().create<zmpctl::ControlLaw>("landed_load", params, "test", "/law");
}

zmpctl::RobotModel biped() {
  std::ifstream in(zmpctl::test::source_path("configs/robots/biped5_xf07.json"));
  return zmpctl::RobotModel::from_json(nlohmann::json::parse(in), "biped5_xf07.json");
}

double tau_of(zmpctl::ControlLaw& law, const zmpctl::State& s, std::size_t j) {
  zmpctl::JointTorques out;
  REQUIRE(law.update(s, {}, out) == zmpctl::Status::ok);
  CHECK(out.driven[j]);
  return out.tau_nm[j];
}

zmpctl::ConfigIssue config_issue(const nlohmann::json& params, const zmpctl::RobotModel& model, std::size_t joint) {
  const zmpctl::Environment env;
  const std::array<std::size_t, 1> joints{joint};
  // The law outlives the handler: the exception may come from the plugin's code.
  auto law = make(params);
  try {
    law->configure(zmpctl::SetupContext{model, env, 1e-3, "scenario.json", "/phases/hold/laws/ankle"}, joints);
  } catch (const zmpctl::ConfigError& e) {
    return e.issues().at(0);
  }
  FAIL("expected a ConfigError");
  return {};
}

}  // namespace

TEST_CASE("landed_load: descriptor and schema") {
  const auto& info = zmpctl::test::check_plugin_descriptor("landed_load", "law");
  const auto& p = info.params_schema["properties"];
  CHECK(p["target_n"]["default"] == 2);
  CHECK(p["ki"]["default"] == 1);
  CHECK(p["kp"]["default"] == 500);
  CHECK(p["kd"]["default"] == 30);
}

TEST_CASE("landed_load: tau = -Kd theta' + Kp (theta_0 - theta) + tau_I, tau_I' = -s Ki clamp(F_L - F_d)") {
  const auto model = biped();
  const zmpctl::Environment env;
  const double dt = 1e-4;
  for (const char* stance : {"left", "right"}) {
    CAPTURE(stance);
    const std::string st(stance), other = st == "left" ? "right" : "left";
    const std::size_t j = model.joint_index(st + "_ankle");
    const std::size_t landed = model.foot_index(other + "_foot");
    const std::array<std::size_t, 1> joints{j};
    // Default cells: T = inner (toward the landed foot), so s = +1; naming them the other way
    // round puts the landed foot on the H side, s = -1.
    for (const double s_expected : {1.0, -1.0}) {
      CAPTURE(s_expected);
      nlohmann::json params = {{"target_n", 2.0}, {"ki", 1.5}, {"kp", 100.0}, {"kd", 20.0}, {"max_error_n", 10.0}};
      if (s_expected < 0.0) {
        params["toe_cell"] = st + "_outer";
        params["heel_cell"] = st + "_inner";
      }
      auto law = make(params);
      law->configure(zmpctl::SetupContext{model, env, dt, "test", "/law"}, joints);
      CHECK(law->reference_names().empty());
      zmpctl::State s;
      s.theta_rad[j] = -0.48;
      s.theta_dot_radps[j] = 0.01;
      s.feet[landed].force_n = 6.0;
      zmpctl::JointTorques previous;
      previous.tau_nm[j] = 0.63;
      law->start(s, previous);
      // Bumpless: the first torque is the previous one.
      CHECK(tau_of(*law, s, j) == doctest::Approx(0.63).epsilon(1e-12));
      // Then tau_I has integrated -s Ki (6 - 2) dt once; the PD acts on the new state.
      s.theta_rad[j] = -0.481;
      s.theta_dot_radps[j] = -0.02;
      const double tau_i = 0.63 + 20.0 * 0.01 - s_expected * 1.5 * 4.0 * dt;
      CHECK(tau_of(*law, s, j) == doctest::Approx(-20.0 * -0.02 + 100.0 * (-0.48 + 0.481) + tau_i).epsilon(1e-12));
      // A touchdown spike is clamped to max_error_n before integration.
      s.feet[landed].force_n = 300.0;
      const double before = tau_of(*law, s, j);  // integrates (6 - 2) from the last tick
      const double after = tau_of(*law, s, j);   // integrates the clamped 10 N
      CHECK(after - before == doctest::Approx(-s_expected * 1.5 * 10.0 * dt).epsilon(1e-9));
      // Below the target the torque moves the other way (presses the landed foot).
      s.feet[landed].force_n = 0.0;
      const double t0 = tau_of(*law, s, j);
      const double t1 = tau_of(*law, s, j);
      CHECK(t1 - t0 == doctest::Approx(s_expected * 1.5 * 2.0 * dt).epsilon(1e-9));
    }
  }
}

TEST_CASE("landed_load: the errors a user can cause name the field") {
  const auto model = biped();
  const std::size_t la = model.joint_index("left_ankle");
  auto i = config_issue({{"landed_foot", "left_foot"}}, model, la);
  CHECK(i.file == "scenario.json");
  CHECK(i.pointer == "/phases/hold/laws/ankle/params/landed_foot");
  CHECK(i.message.find("stance foot") != std::string::npos);
  i = config_issue({{"landed_foot", "rigth_foot"}}, model, la);
  CHECK(i.pointer == "/phases/hold/laws/ankle/params/landed_foot");
  CHECK(i.hint.find("right_foot") != std::string::npos);
  i = config_issue({{"heel_cell", "left_inner"}}, model, la);
  CHECK(i.pointer == "/phases/hold/laws/ankle/params/heel_cell");
  i = config_issue({{"toe_cell", "left_toe"}}, model, la);
  CHECK(i.pointer == "/phases/hold/laws/ankle/params/toe_cell");
  i = config_issue(nlohmann::json::object(), model, model.joint_index("left_hip"));
  CHECK(i.pointer == "/phases/hold/laws/ankle/joints");
  CHECK(i.message.find("attaches no foot") != std::string::npos);
  CHECK_THROWS_AS(make({{"target_n", -1.0}}), zmpctl::ConfigError);
  CHECK_THROWS_AS(make({{"max_error_n", 0.0}}), zmpctl::ConfigError);
  CHECK_THROWS_AS(make({{"landed_foot", 3}}), zmpctl::ConfigError);
}

TEST_CASE("landed_load: update() allocates nothing") {
  const auto model = biped();
  const zmpctl::Environment env;
  const std::size_t j = model.joint_index("right_ankle");
  const std::array<std::size_t, 1> joints{j};
  auto law = make(nlohmann::json::object());
  law->configure(zmpctl::SetupContext{model, env, 1e-4, "test", "/law"}, joints);
  zmpctl::State s;
  law->start(s, zmpctl::JointTorques{});
  zmpctl::JointTorques out;
  double sum = 0.0;
  zmpctl::test::AllocationCounter alloc;
  for (int k = 0; k < 10000; ++k) {
    s.feet[model.foot_index("left_foot")].force_n = 2.0 + std::sin(1e-3 * k);
    (void)law->update(s, {}, out);
    sum += out.tau_nm[j];
  }
  CHECK(alloc.count() == 0);
  CHECK(std::isfinite(sum));
}
