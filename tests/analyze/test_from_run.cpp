// `analyze --from RUN_DIR`: a phase entered from a motion (stepping.json's hold after touchdown,
// "not linearised" without a run) is linearised at the posture of its first logged tick.
#include <fstream>

#include "analyze_helpers.hpp"
#include "zmpctl/error.hpp"

using namespace zmpctl;
using namespace zmpctl::test;

namespace {
nlohmann::json analyse_from(const Scenario& s, const std::string& dir, const std::string& phase) {
  analyze::AnalyzeOptions o;
  o.phase = phase;
  o.from_run = dir;
  return analyze::analyze_scenario(s, registry(), o).json;
}
}  // namespace

TEST_CASE("analyze --from: the hold after touchdown gets an operating point and a verdict") {
  const Scenario s = scenario("stepping.json");
  // Without a run: no operating point (the reason says so).
  const auto plain = phase_of(analyse(s, "hold_left"), "hold_left");
  CHECK_FALSE(plain.at("linearised").get<bool>());
  // A log whose hold_left rows start at a double-support posture with both feet flat: the weight
  // shift's operating point of the same robot (its theta_rad, on the closed chain).
  const auto shift = op_of(phase_of(analyse(s, "shift_left"), "shift_left"), "start");
  const auto dir = temp_dir("analyze_from_run");
  {
    std::ofstream log(dir / "log.csv");
    log << "t,phase";
    for (const auto& j : s.robot.joints()) log << ",q." << j.name;
    log << '\n';
    for (int row = 0; row < 3; ++row) {
      log << 1.0 + 0.1 * row << ',' << (row == 0 ? "shift_left" : "hold_left");  // as the recorder writes it
      for (const auto& j : s.robot.joints()) log << ',' << shift.at("theta_rad").at(j.name).get<double>();
      log << '\n';
    }
  }
  const auto ph = phase_of(analyse_from(s, dir.string(), "hold_left"), "hold_left");
  REQUIRE(ph.at("linearised").get<bool>());
  bool from_run = false;
  for (const auto& a : ph.at("assumptions"))
    from_run = from_run || a.get<std::string>().find("t = 1.1") != std::string::npos;
  CHECK(from_run);
  CHECK(ph.at("held_feet").size() == 2);  // the closed chain of the hold
  REQUIRE(ph.contains("verdict"));
  CHECK(ph.at("verdict") == "stable");
  // The landed_load integrator's equilibrium: the landed foot carries its target F_d = 2 N,
  // so the CoP sits between the stance foot's centre and the body's static CoP.
  const auto op = ph.at("operating_points").at(0);
  CHECK(op.at("force_total_n").get<double>() == doctest::Approx(shift.at("force_total_n").get<double>()).epsilon(1e-3));
}

TEST_CASE("analyze --from: a directory without log.csv is a ConfigError naming the file") {
  const Scenario s = scenario("stepping.json");
  const auto dir = temp_dir("analyze_from_none");
  try {
    analyse_from(s, dir.string(), "hold_left");
    FAIL("no error");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()).find("log.csv") != std::string::npos);
  }
}
