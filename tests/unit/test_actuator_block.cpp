// The robot file's "actuator" block (docs/model.md §6) and the paper's robot (§7):
//  (a) every field read, the defaults of an absent key, robots without blocks unchanged;
//  (b) each refusal, asserted by its JSON pointer and a fragment of its message;
//  (c) the plausibility ranges of motor class geared_dc_10_20w, with the brief's numbers written
//      here (not read from the class table): a value just inside passes, just outside fails;
//  (d) the actuator delay against the physics step;
//  (e) configs/robots/biped5_paper.json: inside every range, 2.9 kg, ankles 0.20 m apart, link
//      inertias within ±50 % of the rod/plate estimate from the file's own geometry, and the
//      Sec. V-B CoP reference (50 mm) and threshold (38 mm) under the stance sole.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <tuple>

#include "test_support.hpp"
#include "zmpctl/host/actuator_chain.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/host/run_setup.hpp"
#include "zmpctl/host/scenario.hpp"
#include "zmpctl/model.hpp"

using namespace zmpctl;
using nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;

json robot_json(const std::string& name) {
  return test::read_json(test::source_path("configs/robots/" + name + ".json"));
}

/// The single-link robot of Sec. II with @p block as its ankle's actuator.
json with_actuator(const json& block) {
  json r = robot_json("single_link_l010");
  r["joints"][0]["actuator"] = block;
  return r;
}

/// A geared_dc_10_20w drive with every value comfortably inside the class's ranges (hand-picked).
json good_block() {
  return json{{"motor_class", "geared_dc_10_20w"},
              {"gear_ratio", 100.0},
              {"rotor_inertia_kgm2", 1.2e-6},  // N^2 J_r = 0.012
              {"efficiency", 0.7},
              {"peak_torque_nm", 5.0},
              {"coulomb_nm", 0.25},  // 5 % of peak
              {"lag_s", 5e-4}};
}

std::vector<ConfigIssue> issues_of(const json& robot, const std::string& prefix = "") {
  try {
    (void)RobotModel::from_json(robot, "robot.json", prefix);
  } catch (const ConfigError& e) {
    return e.issues();
  }
  return {};
}

std::string text_of(const std::vector<ConfigIssue>& issues) {
  std::string s;
  for (const auto& i : issues) s += i.format() + "\n";
  return s;
}

/// Exactly one issue, at @p pointer, whose text contains @p fragment.
void check_refused(const json& robot, const std::string& pointer, const std::string& fragment) {
  const auto issues = issues_of(robot);
  INFO(text_of(issues));
  REQUIRE(issues.size() == 1);
  CHECK(issues[0].file == "robot.json");
  CHECK(issues[0].pointer == pointer);
  CHECK(issues[0].format().find(fragment) != std::string::npos);
}

json edited(json block, const std::string& key, const json& value) {
  block[key] = value;
  return block;
}

const std::string kAt = "/joints/0/actuator/";

}  // namespace

TEST_CASE("actuator block: a robot without one parses as before (every joint an ideal torque source)") {
  for (const auto& entry : std::filesystem::directory_iterator(test::source_path("configs/robots"))) {
    const std::string name = entry.path().stem().string();
    if (name == "biped5_paper") continue;
    const json doc = test::read_json(entry.path());
    bool any_block = false;
    for (const auto& j : doc.at("joints")) any_block = any_block || j.contains("actuator");
    REQUIRE_FALSE(any_block);  // the shipped robots are untouched
    const RobotModel m = RobotModel::from_file(entry.path().string());
    CAPTURE(name);
    CHECK_FALSE(m.has_actuators());
    for (const auto& j : m.joints()) {
      CHECK_FALSE(j.has_actuator);
      CHECK(j.actuator.gear_ratio == 1.0);
      CHECK(j.actuator.efficiency == 1.0);
      CHECK(std::isinf(j.actuator.peak_torque_nm));
      CHECK(j.actuator.motor_class.empty());
    }
  }
}

TEST_CASE("actuator block: every field is read with its JSON name (no class: consistency checks only)") {
  const json block = {{"description", "a drive with every key"},
                      {"dac_bits", 10},
                      {"delay_s", 3e-4},
                      {"lag_s", 7e-4},
                      {"peak_torque_nm", 9.5},
                      {"continuous_torque_nm", 4.25},
                      {"thermal_time_constant_s", 33.0},
                      {"no_load_speed_radps", 12.5},
                      {"gear_ratio", 160.0},
                      {"efficiency", 0.65},
                      {"rotor_inertia_kgm2", 2.5e-6},
                      {"viscous_nms_per_rad", 0.031},
                      {"coulomb_nm", 0.4},
                      {"stiction_nm", 0.55},
                      {"stiffness_nm_per_rad", 320.0},
                      {"damping_nms_per_rad", 0.15},
                      {"backlash_rad", 0.012},
                      {"encoder_counts_per_rev", 1024}};
  const RobotModel m = RobotModel::from_json(with_actuator(block), "robot.json");
  REQUIRE(m.has_actuators());
  const Joint& j = m.joints()[0];
  REQUIRE(j.has_actuator);
  const Actuator& a = j.actuator;
  CHECK(a.motor_class.empty());
  CHECK(a.dac_bits == 10u);
  CHECK(a.delay_s == 3e-4);
  CHECK(a.lag_s == 7e-4);
  CHECK(a.peak_torque_nm == 9.5);
  CHECK(a.continuous_torque_nm == 4.25);
  CHECK(a.thermal_time_constant_s == 33.0);
  CHECK(a.no_load_speed_radps == 12.5);
  CHECK(a.gear_ratio == 160.0);
  CHECK(a.efficiency == 0.65);
  CHECK(a.rotor_inertia_kgm2 == 2.5e-6);
  CHECK(a.viscous_nms_per_rad == 0.031);
  CHECK(a.coulomb_nm == 0.4);
  CHECK(a.stiction_nm == 0.55);
  CHECK(a.stiffness_nm_per_rad == 320.0);
  CHECK(a.damping_nms_per_rad == 0.15);
  CHECK(a.backlash_rad == 0.012);
  CHECK(a.encoder_counts_per_rev == 1024.0);
  // Derived: N^2 J_r = 160^2 * 2.5e-6 = 0.064; encoder quantum at the joint 2π/(1024·160).
  CHECK(a.reflected_inertia_kgm2() == doctest::Approx(0.064).epsilon(1e-12));
  CHECK(a.encoder_quantum_rad() == doctest::Approx(2.0 * kPi / (1024.0 * 160.0)).epsilon(1e-12));
  CHECK(a.compliant());
  // The joint itself is the same as without the block.
  const RobotModel plain = RobotModel::from_file(test::source_path("configs/robots/single_link_l010.json").string());
  CHECK(j.anchor_m.x == plain.joints()[0].anchor_m.x);
  CHECK(j.torque_limit_nm == plain.joints()[0].torque_limit_nm);
  CHECK(j.angle_sign == plain.joints()[0].angle_sign);
}

TEST_CASE("actuator block: absent keys keep the ideal defaults; stiction reads as coulomb when absent") {
  const RobotModel m = RobotModel::from_json(with_actuator(json{{"coulomb_nm", 0.2}, {"delay_s", 1e-3}}), "r.json");
  const Actuator& a = m.joints()[0].actuator;
  CHECK(m.joints()[0].has_actuator);
  CHECK(a.stiction_nm == 0.2);
  CHECK(a.delay_s == 1e-3);
  CHECK(a.dac_bits == 0u);
  CHECK(a.lag_s == 0.0);
  CHECK(std::isinf(a.peak_torque_nm));
  CHECK(std::isinf(a.continuous_torque_nm));
  CHECK(std::isinf(a.no_load_speed_radps));
  CHECK(a.thermal_time_constant_s == 20.0);
  CHECK(a.gear_ratio == 1.0);
  CHECK(a.efficiency == 1.0);
  CHECK(a.rotor_inertia_kgm2 == 0.0);
  CHECK_FALSE(a.compliant());
  CHECK(a.encoder_quantum_rad() == 0.0);
  // An empty block is an actuator too (an ideal drive, written out).
  CHECK(RobotModel::from_json(with_actuator(json::object()), "r.json").joints()[0].has_actuator);
}

TEST_CASE("actuator block: refusals name the pointer, what was expected and found") {
  const json none = json::object();
  SUBCASE("negative inertia") {
    check_refused(with_actuator(edited(none, "rotor_inertia_kgm2", -1e-6)), kAt + "rotor_inertia_kgm2",
                  "cannot be negative");
  }
  SUBCASE("zero and negative gear ratio") {
    check_refused(with_actuator(edited(none, "gear_ratio", 0.0)), kAt + "gear_ratio", "expected a number > 0");
    check_refused(with_actuator(edited(none, "gear_ratio", -50.0)), kAt + "gear_ratio", "found number -50");
  }
  SUBCASE("NaN and infinity where a finite number is needed (possible in JSON built in code)") {
    check_refused(with_actuator(edited(none, "lag_s", std::numeric_limits<double>::quiet_NaN())), kAt + "lag_s",
                  "out of range");
    check_refused(with_actuator(edited(none, "peak_torque_nm", std::numeric_limits<double>::infinity())),
                  kAt + "peak_torque_nm", "out of range");
    check_refused(with_actuator(edited(none, "gear_ratio", "100")), kAt + "gear_ratio", "wrong type");
  }
  SUBCASE("efficiency outside (0, 1]") {
    check_refused(with_actuator(edited(none, "efficiency", 0.0)), kAt + "efficiency", "expected a number in (0, 1]");
    check_refused(with_actuator(edited(none, "efficiency", 1.05)), kAt + "efficiency", "found number 1.05");
    CHECK(issues_of(with_actuator(edited(none, "efficiency", 1.0))).empty());
  }
  SUBCASE("stiction below coulomb") {
    check_refused(with_actuator(json{{"coulomb_nm", 0.3}, {"stiction_nm", 0.2}}), kAt + "stiction_nm",
                  "breakaway torque below the Coulomb friction; expected >= coulomb_nm (0.3), found 0.2");
    CHECK(issues_of(with_actuator(json{{"coulomb_nm", 0.3}, {"stiction_nm", 0.3}})).empty());
  }
  SUBCASE("backlash or transmission damping without stiffness") {
    check_refused(with_actuator(edited(none, "backlash_rad", 0.01)), kAt + "backlash_rad",
                  "backlash needs a compliant transmission");
    check_refused(with_actuator(edited(none, "damping_nms_per_rad", 0.1)), kAt + "damping_nms_per_rad",
                  "transmission damping needs a compliant transmission");
    CHECK(issues_of(with_actuator(json{{"stiffness_nm_per_rad", 200.0}, {"backlash_rad", 0.01}})).empty());
  }
  SUBCASE("dac_bits without a finite peak torque, and fractional bits") {
    check_refused(with_actuator(edited(none, "dac_bits", 12)), kAt + "dac_bits",
                  "a D/A resolution needs a finite peak torque");
    check_refused(with_actuator(json{{"dac_bits", 12.5}, {"peak_torque_nm", 5.0}}), kAt + "dac_bits",
                  "not a whole number");
    check_refused(with_actuator(json{{"dac_bits", 40}, {"peak_torque_nm", 5.0}}), kAt + "dac_bits", "out of range");
  }
  SUBCASE("continuous above peak") {
    check_refused(with_actuator(json{{"peak_torque_nm", 5.0}, {"continuous_torque_nm", 6.0}}),
                  kAt + "continuous_torque_nm", "continuous torque above the peak torque");
  }
  SUBCASE("an unknown key, with did-you-mean") {
    check_refused(with_actuator(edited(none, "peak_torque", 5.0)), kAt + "peak_torque",
                  "did you mean \"peak_torque_nm\"?");
  }
  SUBCASE("an unknown motor class lists the known ones") {
    check_refused(
        with_actuator(edited(good_block(), "motor_class", "geared_dc_10_20")), kAt + "motor_class",
        "expected one of \"geared_dc_10_20w\", found \"geared_dc_10_20\"; did you mean \"geared_dc_10_20w\"?");
  }
  SUBCASE("not an object") { check_refused(with_actuator(json(5)), "/joints/0/actuator", "expected an object"); }
  SUBCASE("an inline robot's pointer carries its prefix") {
    const auto issues = issues_of(with_actuator(edited(none, "gear_ratio", 0.0)), "/robot");
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].pointer == "/robot/joints/0/actuator/gear_ratio");
  }
}

TEST_CASE("motor class geared_dc_10_20w: a value just inside its range passes, just outside fails") {
  REQUIRE(issues_of(with_actuator(good_block())).empty());
  // The brief's ranges for 10–20 W geared DC motors, and the ones docs/model.md §6.3 states.
  // Each row: the key reported, the quantity's bounds, and how to write the quantity q into the block.
  struct Row {
    const char* key;
    double lo, hi;
    void (*write)(json& b, double q);
  };
  const Row rows[] = {
      {"rotor_inertia_kgm2", 0.003, 0.05, [](json& b, double q) { b["rotor_inertia_kgm2"] = q / (100.0 * 100.0); }},
      {"viscous_nms_per_rad", -1.0, 0.05, [](json& b, double q) { b["viscous_nms_per_rad"] = q; }},
      {"coulomb_nm", 0.03, 0.10, [](json& b, double q) { b["coulomb_nm"] = q * 5.0; }},
      {"efficiency", 0.6, 0.85, [](json& b, double q) { b["efficiency"] = q; }},
      {"peak_torque_nm", 3.0, 8.0,
       [](json& b, double q) {
         b["peak_torque_nm"] = q;
         b["coulomb_nm"] = 0.05 * q;
       }},
      {"stiffness_nm_per_rad", 50.0, 500.0, [](json& b, double q) { b["stiffness_nm_per_rad"] = q; }},
      {"backlash_rad", 0.2, 1.5,
       [](json& b, double q) {
         b["stiffness_nm_per_rad"] = 200.0;
         b["backlash_rad"] = q * kPi / 180.0;
       }},
      {"encoder_counts_per_rev", 400.0, 4000.0, [](json& b, double q) { b["encoder_counts_per_rev"] = std::round(q); }},
      {"lag_s", 1e-4, 5e-3, [](json& b, double q) { b["lag_s"] = q; }},
      {"delay_s", -1.0, 5e-3, [](json& b, double q) { b["delay_s"] = q; }},
      {"gear_ratio", 20.0, 300.0,
       [](json& b, double q) {
         b["gear_ratio"] = q;
         b["rotor_inertia_kgm2"] = 0.012 / (q * q);  // keep N^2 J_r inside
       }},
      {"continuous_torque_nm", 0.2, 1.0 + 1e9, [](json& b, double q) { b["continuous_torque_nm"] = q * 5.0; }},
  };
  for (const Row& row : rows) {
    const std::string key = row.key;
    CAPTURE(key);
    // Integer counts: one count inside / outside; the rest 0.1 % inside / outside.
    const bool counts = key == "encoder_counts_per_rev";
    auto at = [&](double q) {
      json b = good_block();
      row.write(b, q);
      return issues_of(with_actuator(b));
    };
    if (row.lo > 0.0) {
      CHECK(at(counts ? row.lo : row.lo * 1.001).empty());
      const auto out = at(counts ? row.lo - 1.0 : row.lo * 0.999);
      INFO(text_of(out));
      REQUIRE(out.size() == 1);
      CHECK(out[0].pointer == kAt + row.key);
      CHECK(out[0].message == "outside the plausible range of motor class \"geared_dc_10_20w\"");
      CHECK(out[0].expected.find("catalogue") != std::string::npos);  // where the range comes from
    }
    if (row.hi < 1e9) {
      CHECK(at(counts ? row.hi : row.hi * 0.999).empty());
      const auto out = at(counts ? row.hi + 1.0 : row.hi * 1.001);
      INFO(text_of(out));
      REQUIRE(out.size() == 1);
      CHECK(out[0].pointer == kAt + row.key);
    }
  }
  // Continuous torque: ≤ peak always, and at least 20 % of it for this class.
  {
    json b = good_block();
    b["continuous_torque_nm"] = 0.199 * 5.0;
    CHECK(issues_of(with_actuator(b)).size() == 1);
    b["continuous_torque_nm"] = 5.0;
    CHECK(issues_of(with_actuator(b)).empty());
  }
  // The message names the class, the range with its unit, and the value found.
  {
    json b = good_block();
    b["rotor_inertia_kgm2"] = 1.2e-4;  // given at the joint instead of the motor: N^2 J_r = 1.2
    const auto out = issues_of(with_actuator(b));
    REQUIRE(out.size() == 1);
    CHECK(out[0].expected.find("reflected inertia N^2*J_r in [0.003, 0.05] kg m^2, motor class \"geared_dc_10_20w\"") ==
          0);
    CHECK(out[0].found == "reflected inertia N^2*J_r = 1.2 kg m^2");
  }
  // A class needs the keys without which a drive is ideal: each missing one is reported.
  for (const std::string key :
       {"gear_ratio", "efficiency", "peak_torque_nm", "lag_s", "coulomb_nm", "rotor_inertia_kgm2"}) {
    CAPTURE(key);
    json b = good_block();
    b.erase(key);
    const auto out = issues_of(with_actuator(b));
    INFO(text_of(out));
    REQUIRE(!out.empty());
    CHECK(out[0].pointer == kAt + key);
    CHECK(out[0].message == "missing key needed by motor class \"geared_dc_10_20w\"");
  }
  // Optional keys written as 0 ("none": rigid, exact encoder, no D/A) are not range-checked.
  {
    json b = good_block();
    b["stiffness_nm_per_rad"] = 0.0;
    b["encoder_counts_per_rev"] = 0;
    b["dac_bits"] = 0;
    CHECK(issues_of(with_actuator(b)).empty());
  }
}

TEST_CASE("actuator delay: a multiple of the physics step, else an issue at the robot joint's pointer") {
  // The host's chain (host/actuator_chain.hpp), built when a backend loads the model, checks it.
  auto issues_for = [](const RobotModel& m, double h) {
    try {
      ActuatorChain chain(m, h);
    } catch (const ConfigError& e) {
      return e.issues();
    }
    return std::vector<ConfigIssue>{};
  };
  json block = {{"delay_s", 5e-4}};
  RobotModel m = RobotModel::from_json(with_actuator(block), "robots/r.json");
  CHECK(issues_for(m, 1e-4).empty());  // 5 steps
  CHECK(issues_for(m, 5e-5).empty());  // 10 steps
  block["delay_s"] = 2.5e-4;
  m = RobotModel::from_json(with_actuator(block), "robots/r.json");
  const auto bad = issues_for(m, 1e-4);
  REQUIRE(bad.size() == 1);
  CHECK(bad[0].file == "robots/r.json");
  CHECK(bad[0].pointer == "/joints/0/actuator/delay_s");
  CHECK(bad[0].expected == "a non-negative multiple of 0.0001 s");
  CHECK(bad[0].hint.find("use 0.0002 or 0.0003") == 0);
  // An inline robot: the scenario's file and the /robot prefix.
  m = RobotModel::from_json(with_actuator(block), "scenario.json", "/robot");
  const auto inline_bad = issues_for(m, 1e-4);
  REQUIRE(inline_bad.size() == 1);
  CHECK(inline_bad[0].file == "scenario.json");
  CHECK(inline_bad[0].pointer == "/robot/joints/0/actuator/delay_s");
  // A robot without blocks is never checked.
  CHECK(issues_for(RobotModel::from_file(test::source_path("configs/robots/biped5_xf10.json").string()), 1e-4).empty());
}

TEST_CASE("biped5_paper: the paper's robot (Sec. V-A) inside every range of its motor class") {
  const RobotModel m = RobotModel::from_file(test::source_path("configs/robots/biped5_paper.json").string());
  REQUIRE(m.joints().size() == 4);
  for (const auto& j : m.joints()) {
    CAPTURE(j.name);
    REQUIRE(j.has_actuator);
    const Actuator& a = j.actuator;
    CHECK(a.motor_class == "geared_dc_10_20w");
    // The brief's ranges, checked here against the file directly.
    CHECK(a.reflected_inertia_kgm2() >= 0.003);
    CHECK(a.reflected_inertia_kgm2() <= 0.05);
    CHECK(a.viscous_nms_per_rad <= 0.05);
    CHECK(a.coulomb_nm >= 0.03 * a.peak_torque_nm);
    CHECK(a.coulomb_nm <= 0.10 * a.peak_torque_nm);
    CHECK(a.efficiency >= 0.6);
    CHECK(a.efficiency <= 0.85);
    CHECK(a.peak_torque_nm >= 3.0);
    CHECK(a.peak_torque_nm <= 8.0);
    CHECK(a.continuous_torque_nm <= a.peak_torque_nm);
    CHECK(a.lag_s >= 1e-4);
    CHECK(a.lag_s <= 5e-3);
    CHECK(a.encoder_counts_per_rev >= 400.0);
    CHECK(a.encoder_counts_per_rev <= 4000.0);
    CHECK(a.stiction_nm >= a.coulomb_nm);
    // The shipped scenarios' physics steps (0.1 ms, 0.05 ms) divide the delay.
    CHECK(std::abs(a.delay_s / 1e-4 - std::round(a.delay_s / 1e-4)) < 1e-9);
    CHECK(std::abs(a.delay_s / 5e-5 - std::round(a.delay_s / 5e-5)) < 1e-9);
    const bool hip = j.name.find("hip") != std::string::npos;
    CHECK(a.compliant() == hip);  // the hips through a belt, the ankles rigid
    if (hip) {
      CHECK(a.stiffness_nm_per_rad >= 50.0);
      CHECK(a.stiffness_nm_per_rad <= 500.0);
      CHECK(a.backlash_rad >= 0.2 * kPi / 180.0);
      CHECK(a.backlash_rad <= 1.5 * kPi / 180.0);
    }
    CHECK(j.torque_limit_nm <= a.peak_torque_nm);
  }
}

TEST_CASE("biped5_paper: 2.9 kg, ankles 0.20 m apart, link inertias within 50 % of rods and plates") {
  const RobotModel m = RobotModel::from_file(test::source_path("configs/robots/biped5_paper.json").string());
  CHECK(m.total_mass_kg() == doctest::Approx(2.9).epsilon(0.01));
  const Joint& ra = m.joints()[m.joint_index("right_ankle")];
  const Joint& la = m.joints()[m.joint_index("left_ankle")];
  const Joint& rh = m.joints()[m.joint_index("right_hip")];
  const Joint& lh = m.joints()[m.joint_index("left_hip")];
  CHECK(la.anchor_m.x - ra.anchor_m.x == doctest::Approx(0.20).epsilon(1e-9));
  CHECK(ra.anchor_m.y == 0.0);
  CHECK(la.anchor_m.y == 0.0);
  auto link = [&](const char* name) -> const Link& { return m.links()[m.link_index(name)]; };
  auto within_half = [](double file, double estimate) { return file >= 0.5 * estimate && file <= 1.5 * estimate; };
  // Legs: a rod from the ankle to the hip, m·L²/12.
  for (const auto& [leg, ankle, hip] : {std::tuple{"right_leg", &ra, &rh}, std::tuple{"left_leg", &la, &lh}}) {
    CAPTURE(leg);
    const double L = std::hypot(hip->anchor_m.x - ankle->anchor_m.x, hip->anchor_m.y - ankle->anchor_m.y);
    CHECK(L == doctest::Approx(0.20).epsilon(1e-9));
    CHECK(within_half(link(leg).inertia_kgm2, link(leg).mass_kg * L * L / 12.0));
  }
  // Feet: a plate as wide as the sole (between its two cells), m·w²/12.
  for (const auto& f : m.feet()) {
    CAPTURE(f.name);
    const double w = std::abs(m.load_cells()[f.outer_cell].position_m.x - m.load_cells()[f.inner_cell].position_m.x);
    const Link& l = m.links()[f.link];
    CHECK(within_half(l.inertia_kgm2, l.mass_kg * w * w / 12.0));
  }
  // Body: a plate as wide as the hips are apart, from the hip line to the robot's top at about
  // 40 cm (Sec. V-A), m·(w² + h²)/12.
  const double w = lh.anchor_m.x - rh.anchor_m.x;
  const double h = 0.40 - rh.anchor_m.y;
  CHECK(h > 0.15);
  CHECK(within_half(link("body").inertia_kgm2, link("body").mass_kg * (w * w + h * h) / 12.0));
}

TEST_CASE("biped5_paper: the 50 mm CoP reference and 38 mm threshold of Sec. V-B lie under the stance sole") {
  const RobotModel m = RobotModel::from_file(test::source_path("configs/robots/biped5_paper.json").string());
  REQUIRE(m.feet().size() == 2);
  for (const auto& f : m.feet()) {
    CAPTURE(f.name);
    const double inner = m.load_cells()[f.inner_cell].position_m.x;
    const double outer = m.load_cells()[f.outer_cell].position_m.x;
    const double side = f.side == Side::left ? 1.0 : -1.0;  // CoP from the ankles' midpoint, + toward the left
    const double lo = std::min(inner, outer), hi = std::max(inner, outer);
    for (const double cop : {0.038, 0.050}) {
      const double p = side * cop;
      CAPTURE(p);
      // At least 3 mm inside the sole, on the stance foot's side.
      CHECK(p >= lo + 0.003);
      CHECK(p <= hi - 0.003);
    }
    // The ankle is on the sole too, and the soles do not reach the midpoint.
    const double ankle = m.joints()[f.ankle_joint].anchor_m.x;
    CHECK(ankle > lo);
    CHECK(ankle < hi);
    CHECK(side * inner > 0.0);
  }
}
