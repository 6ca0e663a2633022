// End-to-end: a scenario's "success" checks, through the real command line. A run that ran to
// its end but did not do what its checks ask exits 4 and says which check failed with what it
// measured; checks that hold give exit 0 with passed: true and the measured value; bad blocks are
// refused (exit 2) naming the file and the JSON pointer; a fall stays a fall (exit 1).
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace {

using zmpctl::test::read_json;
using zmpctl::test::scenario_path;
using zmpctl::test::zmpctl_bin;

namespace fs = std::filesystem;

struct Outcome {
  int code = -1;
  std::string text;
  nlohmann::json summary;
};
Outcome run(const std::vector<std::string>& args, const fs::path& out) {
  std::vector<std::string> argv{zmpctl_bin()};
  argv.insert(argv.end(), args.begin(), args.end());
  if (argv[1] == "run") argv.insert(argv.end(), {"--out", out.string()});
  Outcome o;
  o.code = zmpctl::test::run_argv(argv, &o.text);
  if (fs::exists(out / "summary.json")) o.summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  return o;
}
bool has(const Outcome& o, const std::string& s) { return o.text.find(s) != std::string::npos; }

// A copy of a shipped scenario in @p dir with its robot path made absolute and "success"
// replaced by @p success (given as JSON text, so that a bad block is written as it is).
fs::path scenario_copy(const fs::path& dir, const std::string& name, const std::string& success) {
  nlohmann::json doc = read_json(scenario_path(name));
  doc["robot"] = fs::absolute(fs::path(scenario_path(name)).parent_path() / doc["robot"].get<std::string>()).string();
  doc.erase("success");
  std::string text = doc.dump(2);
  text.insert(text.rfind('}'), ",\n  \"success\": " + success + "\n");
  const fs::path p = dir / ("copy_" + name);
  std::ofstream(p) << text;
  return p;
}

// The total mass of a robot file (kg): the weight on the load cells of a robot standing still.
double robot_mass(const std::string& robot_file) {
  double m = 0.0;
  const nlohmann::json robot = read_json(zmpctl::test::source_path("configs/robots/" + robot_file));
  for (const auto& l : robot["links"]) m += l["mass_kg"].get<double>();
  return m;
}

}  // namespace

TEST_CASE("success: stepping.json with the feet too far apart for a step runs to its end but exits 4, steps 0") {
  // A copy of biped5_xf07 with the ankles 0.20 m each side of the middle (legs tilted inward):
  // the weight shift never brings the CoP to a 55 mm switch, no foot ever leaves the ground, and
  // the run goes on until run.duration_s without a fall (measured on ODE: 80 s, steps 0, final
  // CoP -125 mm). That end is not a success: exit 4, naming the steps check.
  const fs::path dir = zmpctl::test::temp_dir("success-wide");
  nlohmann::json robot = read_json(zmpctl::test::source_path("configs/robots/biped5_xf07.json"));
  const double xf = 0.20, lb = 0.07;
  const double a = std::asin((xf - lb) / 0.2), h = 0.2 * std::cos(a);
  robot["name"] = "biped5_wide";
  for (auto& l : robot["links"]) {
    const std::string n = l["name"];
    const double side = n.rfind("left", 0) == 0 ? 1.0 : -1.0;
    if (n.find("foot") != std::string::npos) l["com_m"] = {side * xf, 0.0};
    else if (n.find("leg") != std::string::npos) l["com_m"] = {side * (xf + lb) / 2, h / 2};
    else l["com_m"] = {0.0, h};
  }
  for (auto& j : robot["joints"]) {
    const std::string n = j["name"];
    const double side = n.rfind("left", 0) == 0 ? 1.0 : -1.0;
    if (n.find("ankle") != std::string::npos) {
      j["anchor_m"] = {side * xf, 0.0};
      j["angle_offset_rad"] = a;
    } else {
      j["anchor_m"] = {side * lb, h};
      j["angle_offset_rad"] = M_PI / 2 + a;
    }
  }
  for (auto& c : robot["load_cells"]) {
    const std::string n = c["name"];
    const double side = n.rfind("left", 0) == 0 ? 1.0 : -1.0;
    const double off = n.find("outer") != std::string::npos ? 0.02 : -0.02;
    c["position_m"] = {side * (xf + off), 0.0};
  }
  std::ofstream(dir / "wide.json") << robot.dump(2);
  // stepping.json gives its target and switch relative to the feet, which would move them out
  // with the wide feet: they are set to the absolute 60 / 55 mm that xf07 resolves to.
  const Outcome o =
      run({"run", scenario_path("stepping.json"), "--set", "robot=" + (dir / "wide.json").string(), "--set",
           "run.duration_s=30", "--set", "phases.shift_left.laws.shift.references.cop.params.segments.0.to=0.06",
           "--set", "phases.shift_left.exits.0.when.above=0.055"},
          dir / "out");
  INFO(o.text);
  CHECK(o.code == 4);
  REQUIRE(o.summary.is_object());
  CHECK(o.summary["exit_code"] == 4);
  CHECK(o.summary["fell"] == false);
  CHECK(o.summary["ran_to_end"] == true);
  CHECK(o.summary["steps_completed"] == 0);
  CHECK(o.summary["t_end_s"].get<double>() == doctest::Approx(30.0).epsilon(1e-3));  // ran to run.duration_s
  const auto& s = o.summary["success"];
  REQUIRE(s.size() == 3);
  CHECK(s[0]["check"]["steps_at_least"] == 4);
  CHECK(s[0]["passed"] == false);
  CHECK(s[0]["value"] == 0);
  CHECK(s[1]["check"]["reached"] == "end");
  CHECK(s[1]["passed"] == false);
  CHECK(s[1]["value"] == 0);
  // The message names the first failed check, where it is written and what was measured.
  const std::string msg = o.summary["message"];
  CHECK(msg.find("/success/0 ") != std::string::npos);
  CHECK(msg.find("steps_completed = 0") != std::string::npos);
  CHECK(msg.find("did not meet its success checks") != std::string::npos);
  CHECK(has(o, "zmpctl run: " + msg));
  CHECK(has(o, "success: "));
}

TEST_CASE("success: checks that hold exit 0 with passed: true and the measured value; one that fails exits 4") {
  const fs::path dir = zmpctl::test::temp_dir("success-balance");
  // balance.json as shipped (flat): its checks hold; the weight on the cells is M g of the robot file.
  {
    const Outcome o = run({"run", scenario_path("balance.json")}, dir / "flat");
    INFO(o.text);
    CHECK(o.code == 0);
    REQUIRE(o.summary.is_object());
    const auto& s = o.summary["success"];
    REQUIRE(s.size() == 2);
    CHECK(s[0]["check"]["signal"] == "force_total");
    CHECK(s[0]["passed"] == true);
    CHECK(s[0]["value"].get<double>() == doctest::Approx(robot_mass("single_link_l010.json") * 9.81).epsilon(1e-3));
    CHECK(s[1]["passed"] == true);
    CHECK(s[1]["value"] == o.summary["final"]["cop_m"]);
    CHECK(std::fabs(s[1]["value"].get<double>()) < 1e-3);
    CHECK(o.summary["message"] == "");
    CHECK(has(o, "success: 2 of 2 checks passed"));
  }
  // On a 0.2 rad slope the robot settles at phi = slope (paper Sec. II): the check phi in
  // (0.195, 0.205) holds, |phi| < 0.1 does not, and the run exits 4 naming it.
  {
    const std::string success =
        R"([{"signal": "phi", "above": 0.195}, {"signal": "phi", "below": 0.205}, {"signal": "phi", "abs_below": 0.1}])";
    const Outcome o =
        run({"run", scenario_path("balance.json"), "--set", "environment.slope_rad=0.2", "--set", "success=" + success},
            dir / "slope");
    INFO(o.text);
    CHECK(o.code == 4);
    REQUIRE(o.summary.is_object());
    CHECK(o.summary["fell"] == false);
    const auto& s = o.summary["success"];
    REQUIRE(s.size() == 3);
    CHECK(s[0]["passed"] == true);
    CHECK(s[1]["passed"] == true);
    CHECK(s[2]["passed"] == false);
    for (const auto& c : s) {
      CHECK(c["value"] == o.summary["final"]["phi_rad"]);
      CHECK(c["value"].get<double>() == doctest::Approx(0.2).epsilon(0.005));
    }
    const std::string msg = o.summary["message"];
    CHECK(msg.find("/success/2 {\"abs_below\":0.1,\"signal\":\"phi\"}") != std::string::npos);
    CHECK(msg.find("phi = " + o.summary["final"]["phi_rad"].dump()) != std::string::npos);
    CHECK(has(o, "success: 2 of 3 checks passed"));
  }
}

TEST_CASE("success: bad success blocks are refused with exit 2, naming the file and the pointer") {
  const fs::path dir = zmpctl::test::temp_dir("success-bad");
  struct Case {
    std::string block, pointer, message;
  };
  const std::vector<Case> cases = {
      {R"([{"steps_atleast": 4}])", "/success/0/steps_atleast", "unknown key; did you mean \"steps_at_least\"?"},
      {R"([{"signal": "phy", "below": 0.1}])", "/success/0/signal", "unknown signal"},
      {R"([{"signal": "phi", "abs_blow": 0.1}])", "/success/0/abs_blow", "unknown key; did you mean \"abs_below\"?"},
      {R"([{"reached": "balanc"}])", "/success/0/reached", "unknown phase"},
      {R"([{"steps_at_least": "four"}])", "/success/0/steps_at_least", "wrong type"},
      {R"([{"steps_at_least": 1.5}])", "/success/0/steps_at_least", "not an integer"},
      {R"([{"signal": "phi"}])", "/success/0", "needs exactly one of"},
      {R"([{"below": 3}])", "/success/0", "missing the kind of check"},
      {R"([{"steps_at_least": 1, "reached": "balance"}])", "/success/0/reached", "a check has one kind"},
      {R"({"steps_at_least": 4})", "/success", "wrong type"},
      {R"([3])", "/success/0", "wrong type"},
  };
  for (const auto& c : cases) {
    const fs::path file = scenario_copy(dir, "balance.json", c.block);
    for (const std::string cmd : {"validate", "run"}) {
      const Outcome o = run({cmd, file.string()}, dir / "out");
      INFO(cmd << " " << c.block << ": " << o.text);
      CHECK(o.code == 2);
      CHECK(has(o, file.string() + ": " + c.pointer + ": "));
      CHECK(has(o, c.message));
      CHECK(has(o, "1 error\n"));  // one bad value, one error
    }
  }
  // The signal hint is a did-you-mean; through --set the pointer is the same and the value is named.
  const Outcome o = run(
      {"validate", scenario_path("balance.json"), "--set", R"(success=[{"signal": "phy", "below": 0.1}])"}, dir / "o");
  INFO(o.text);
  CHECK(o.code == 2);
  CHECK(has(o, "balance.json: /success/0/signal: unknown signal"));
  CHECK(has(o, "did you mean \"phi\"?"));
  CHECK(has(o, "(value from --set success="));
}

TEST_CASE("success: a run that falls exits 1, not 4, and its checks are not evaluated") {
  const fs::path dir = zmpctl::test::temp_dir("success-fall");
  // θ0 = 0.05 rad beyond a fall criterion of 0.01 rad: a fall on the first tick.
  const Outcome o = run({"run", scenario_path("balance.json"), "--set", "fall.max_abs_phi_rad=0.01"}, dir / "out");
  INFO(o.text);
  CHECK(o.code == 1);
  REQUIRE(o.summary.is_object());
  CHECK(o.summary["fell"] == true);
  CHECK(o.summary["exit_code"] == 1);
  REQUIRE(o.summary["success"].size() == 2);
  for (const auto& c : o.summary["success"]) {
    CHECK(c["passed"].is_null());
    CHECK(c["value"].is_null());
  }
  CHECK(has(o, "the robot fell"));
  CHECK_FALSE(has(o, "success checks"));
}
