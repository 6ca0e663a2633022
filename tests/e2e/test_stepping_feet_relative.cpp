// End-to-end: stepping.json's CoP target and switch threshold are written relative to the feet
// (docs/scenarios.md), so the same file steps on a robot it was not written for: a
// 5-link robot with x_f = 0.085 m or 0.093 m written by this test from the geometry of docs/model.md
// 2.6, and the shipped biped5_xf10.
// Bad forms exit 2 naming the field; the sensor model is refused on the robot backend and,
// when off, leaves the log as it was.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <sstream>
#include <vector>

#include "test_support.hpp"

using namespace zmpctl;
using nlohmann::json;
using test::run_argv;
using test::zmpctl_bin;

namespace {

/// biped5_xf07 with the ankles at +-xf (l_B = 0.07, L = 0.2, l_f = 0.02): legs tilted inward by
/// asin((xf - l_B)/L), body at height sqrt(L^2 - (xf - l_B)^2), cells at xf +- l_f.
json biped5(double xf) {
  json r = test::read_json(test::source_path("configs/robots/biped5_xf07.json"));
  const double d = xf - 0.07, h = std::sqrt(0.04 - d * d), tilt = std::asin(d / 0.2);
  r["name"] = "biped5_e2e";
  for (auto& l : r["links"]) {
    const std::string n = l["name"];
    const double s = n.rfind("left", 0) == 0 ? 1.0 : -1.0;
    if (n == "body") l["com_m"] = {0.0, h};
    else if (n.find("leg") != std::string::npos) l["com_m"] = {s * (xf + 0.07) / 2, h / 2};
    else l["com_m"] = {s * xf, 0.0};
  }
  for (auto& j : r["joints"]) {
    const std::string n = j["name"];
    const double s = n.rfind("left", 0) == 0 ? 1.0 : -1.0;
    const bool ankle = n.find("ankle") != std::string::npos;
    j["anchor_m"] = ankle ? json{s * xf, 0.0} : json{s * 0.07, h};
    j["angle_offset_rad"] = ankle ? tilt : M_PI / 2 + tilt;
  }
  for (auto& c : r["load_cells"]) {
    const std::string n = c["name"];
    const double s = n.rfind("left", 0) == 0 ? 1.0 : -1.0;
    c["position_m"] = {s * (xf + (n.find("outer") != std::string::npos ? 0.02 : -0.02)), 0.0};
  }
  return r;
}

/// Runs stepping.json unedited on @p robot (ODE) and checks what the file promises for any x_f:
/// exit 0 with its three success checks (4 steps, the graph reached its end, final |CoP| < 10 mm),
/// no fall, and in every logged sample of single support the CoP inside the stance foot, i.e.
/// between its two cells at +-(x_f -+ l_f), l_f = 0.02 m (docs/model.md 2.1).
void check_steps_on(const std::filesystem::path& robot, double xf, const std::string& name) {
  const auto dir = test::temp_dir(name);
  std::string out;
  const int rc = run_argv({zmpctl_bin(), "run", test::scenario_path("stepping.json"), "--set",
                           "robot=" + robot.string(), "--out", (dir / "run").string()},
                          &out);
  CAPTURE(out);
  CHECK(rc == 0);
  CHECK(out.find("success: 3 of 3 checks passed") != std::string::npos);
  const json summary = test::read_json(dir / "run" / "summary.json");
  CAPTURE(summary.dump());
  std::istringstream log(test::read_text(dir / "run" / "log.csv"));
  std::string line;
  std::getline(log, line);
  std::size_t left = 0, right = 0, outside = 0;
  double last_cop = NAN;
  while (std::getline(log, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    if (f.size() < 4) continue;
    const double cop = std::stod(f[3]);
    if (std::isfinite(cop)) last_cop = cop;
    const bool on_left = f[2] == "left", on_right = f[2] == "right";
    if (!on_left && !on_right) continue;
    (on_left ? left : right) += 1;
    const double s = on_left ? 1.0 : -1.0;
    const double inner = xf - 0.02, outer = xf + 0.02;
    if (!(s * cop >= inner - 1e-9 && s * cop <= outer + 1e-9)) ++outside;
  }
  // Two single supports per side of ~11 s each, logged every 10 ms.
  CHECK(left > 1500);
  CHECK(right > 1500);
  CHECK(outside == 0);
  CHECK(std::abs(last_cop) < 0.01);
}

}  // namespace

TEST_CASE("stepping.json steps, unedited, on the shipped biped5_xf10 (x_f = 0.10 m) on ODE") {
  // Until the stance hips' Kd went from 100 to 50 this robot fell in the first single support:
  // the explicit hip D loop, Kd dt / I = 2.45 on the 0.0041 kg m^2 body while the swing foot
  // still touched, fell into a period-2 oscillation at the 20 N m torque limit.
  check_steps_on(test::source_path("configs/robots/biped5_xf10.json"), 0.10, "feet_relative_xf10");
}

TEST_CASE("stepping.json steps, unedited, on a robot with x_f = 0.093 m (not shipped) written by the test") {
  const auto dir = test::temp_dir("feet_relative_093");
  test::write_text(dir / "robot.json", biped5(0.093).dump(2));
  check_steps_on(dir / "robot.json", 0.093, "feet_relative_093_run");
}

TEST_CASE("stepping.json steps, unedited, on a robot with x_f = 0.085 m written by the test") {
  const auto dir = test::temp_dir("feet_relative");
  test::write_text(dir / "robot.json", biped5(0.085).dump(2));
  std::string out;
  const int rc = run_argv({zmpctl_bin(), "run", test::scenario_path("stepping.json"), "--set",
                           "robot=" + (dir / "robot.json").string(), "--out", (dir / "run").string()},
                          &out);
  CAPTURE(out);
  CHECK(rc == 0);
  const json summary = test::read_json(dir / "run" / "summary.json");
  CAPTURE(summary.dump());
  CHECK(out.find("success: 3 of 3 checks passed") != std::string::npos);
  // Where the weight went: in the left single support the CoP stays on the left foot (cells at
  // 0.065 .. 0.105), around its target 10 mm inside the foot's centre (0.075), not near the
  // 60 mm an absolute number would give.
  std::istringstream log(test::read_text(dir / "run" / "log.csv"));
  std::string line;
  std::getline(log, line);
  std::size_t rows = 0, on_foot = 0;
  double sum = 0.0;
  while (std::getline(log, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    if (f.size() < 4 || f[1] != "stance_left" || f[2] != "left") continue;
    const double cop = std::stod(f[3]);
    ++rows;
    on_foot += cop >= 0.065 - 1e-9 && cop <= 0.105 + 1e-9 ? 1 : 0;
    sum += cop;
  }
  REQUIRE(rows > 100);
  CHECK(on_foot == rows);
  CHECK(sum / static_cast<double>(rows) == doctest::Approx(0.075).epsilon(0.1));
}

TEST_CASE("a foot-relative CoP position naming no foot of the robot exits 2 with the pointer and the fix") {
  std::string out;
  const int rc = run_argv({zmpctl_bin(), "validate", test::scenario_path("stepping.json"), "--set",
                           R"(phases.shift_left.exits.0.when.above={"foot": "middle", "offset_m": 0})"},
                          &out);
  CHECK(rc == 2);
  CHECK(out.find("/phases/shift_left/exits/0/when/above/foot: robot \"biped5_xf07\" has no such foot") !=
        std::string::npos);
  CHECK(out.find("one of its feet: right_foot (right), left_foot (left)") != std::string::npos);
}

TEST_CASE("the sensor model: refused on the robot backend (exit 2); off, the log is the one without the block") {
  std::string out;
  CHECK(run_argv({zmpctl_bin(), "validate", test::scenario_path("balance.json"), "--backend", "robot", "--set",
                  "sensors.cell_noise_n=0.1"},
                 &out) == 2);
  CHECK(out.find("/sensors: the robot backend has real sensors") != std::string::npos);
  const auto dir = test::temp_dir("sensors_off");
  REQUIRE(run_argv({zmpctl_bin(), "run", test::scenario_path("balance.json"), "--set", "run.duration_s=3", "--out",
                    (dir / "a").string()}) == 0);
  REQUIRE(run_argv({zmpctl_bin(), "run", test::scenario_path("balance.json"), "--set", "run.duration_s=3", "--set",
                    R"(sensors={"encoder_noise_rad": 0, "cell_noise_n": 0, "delay_ticks": 0, "seed": 99})", "--out",
                    (dir / "b").string()}) == 0);
  const std::string a = test::read_text(dir / "a" / "log.csv");
  CHECK(!a.empty());
  CHECK(a == test::read_text(dir / "b" / "log.csv"));
  // On: the same run with cell noise differs, and again with the same seed is the same.
  REQUIRE(run_argv({zmpctl_bin(), "run", test::scenario_path("balance.json"), "--set", "run.duration_s=3", "--set",
                    "sensors.cell_noise_n=0.05", "--out", (dir / "c").string()}) == 0);
  REQUIRE(run_argv({zmpctl_bin(), "run", test::scenario_path("balance.json"), "--set", "run.duration_s=3", "--set",
                    "sensors.cell_noise_n=0.05", "--out", (dir / "d").string()}) == 0);
  const std::string c = test::read_text(dir / "c" / "log.csv");
  CHECK(c != a);
  CHECK(c == test::read_text(dir / "d" / "log.csv"));
}
