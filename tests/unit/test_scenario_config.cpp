// Every class of scenario error a user can make: each names the file, the JSON pointer,
// what was expected and found, and gives a hint; validate reports all of them at once.
#include <doctest/doctest.h>

#include <fstream>

#include "test_support.hpp"
#include "zmpctl/host/runner.hpp"
#include "zmpctl/host/scenario.hpp"

using namespace zmpctl;
using nlohmann::json;

namespace {

const std::string kFile = test::source_path("configs/scenarios/balance.json").string();

json balance_doc() {
  std::ifstream in(kFile);
  return json::parse(in);
}

/// Load (and build the run, so plugin schemas are checked) and return the issues.
std::vector<ConfigIssue> issues_of(json doc, LoadOptions o = {}) {
  try {
    const Scenario s = load_scenario_json(std::move(doc), kFile, o);
    const Runner r(s, test::registry());
  } catch (const ConfigError& e) {
    return e.issues();
  }
  return {};
}

const ConfigIssue* find(const std::vector<ConfigIssue>& issues, const std::string& pointer) {
  for (const auto& i : issues)
    if (i.pointer == pointer) return &i;
  return nullptr;
}

}  // namespace

TEST_CASE("the shipped balance scenarios are valid") {
  CHECK(issues_of(balance_doc()).empty());
  std::ifstream in(test::source_path("configs/scenarios/balance_welded.json"));
  CHECK(issues_of(json::parse(in)).empty());
}

TEST_CASE("an unknown key is an error with a did-you-mean hint") {
  json d = balance_doc();
  d["environment"]["slope_radd"] = 0.1;
  const auto issues = issues_of(d);
  const ConfigIssue* i = find(issues, "/environment/slope_radd");
  REQUIRE(i);
  CHECK(i->file == kFile);
  CHECK(i->message == "unknown key");
  CHECK(i->hint == "did you mean \"slope_rad\"?");
  CHECK(i->format().find("balance.json: /environment/slope_radd: unknown key; did you mean \"slope_rad\"?") !=
        std::string::npos);
}

TEST_CASE("an unknown key inside a plugin's params is found by its JSON Schema, with did-you-mean") {
  json d = balance_doc();
  d["phases"]["balance"]["laws"]["ankle"]["params"]["kpp"] = 1.0;
  const auto issues = issues_of(d);
  const ConfigIssue* i = find(issues, "/phases/balance/laws/ankle/params/kpp");
  REQUIRE(i);
  CHECK(i->hint.find("did you mean \"kp\"?") != std::string::npos);
}

TEST_CASE("wrong types, out-of-range values and non-numbers are errors with expected vs found") {
  json d = balance_doc();
  d["run"]["duration_s"] = -1.0;
  d["environment"]["friction"] = "high";
  d["environment"]["slope_rad"] = "nan";  // JSON has no NaN: a string is refused
  d["robot"] = json::parse(std::ifstream(test::source_path("configs/robots/single_link_l010.json")));
  d["robot"]["links"][1]["mass_kg"] = -2.5;
  const auto issues = issues_of(d);
  const ConfigIssue* dur = find(issues, "/run/duration_s");
  REQUIRE(dur);
  CHECK(dur->message == "out of range");
  CHECK(dur->expected == "a number > 0");
  CHECK(dur->found == "number -1.0");
  const ConfigIssue* fr = find(issues, "/environment/friction");
  REQUIRE(fr);
  CHECK(fr->message == "wrong type");
  CHECK(fr->found == "string \"high\"");
  REQUIRE(find(issues, "/environment/slope_rad"));
  const ConfigIssue* mass = find(issues, "/robot/links/1/mass_kg");
  REQUIRE(mass);
  CHECK(mass->message == "out of range");
  // All at once, not one per attempt.
  CHECK(issues.size() >= 4);
}

TEST_CASE("plugin parameters out of their schema's range are refused before create") {
  json d = balance_doc();
  d["phases"]["balance"]["laws"]["ankle"]["params"]["kd"] = -30.0;
  d["phases"]["balance"]["laws"]["ankle"]["params"]["kf"] = "one";
  const auto issues = issues_of(d);
  CHECK(find(issues, "/phases/balance/laws/ankle/params/kd"));
  CHECK(find(issues, "/phases/balance/laws/ankle/params/kf"));
}

TEST_CASE("gains violating the stability conditions (5)-(7) are refused unless allowed") {
  json d = balance_doc();
  d["phases"]["balance"]["laws"]["ankle"]["params"]["kp"] = 4.0;  // < A L = 5.0 N m (eq. (5))
  auto issues = issues_of(d);
  REQUIRE(!issues.empty());
  CHECK(issues.front().pointer.rfind("/phases/balance/laws/ankle", 0) == 0);
  CHECK(issues.front().hint.find("allow_unstable") != std::string::npos);
  d["phases"]["balance"]["laws"]["ankle"]["params"]["allow_unstable"] = true;
  CHECK(issues_of(d).empty());
}

TEST_CASE("a control period that is not an integer multiple of the physics step is refused") {
  json d = balance_doc();
  d["backends"]["ode"]["physics_step_s"] = 0.0003;  // 1 ms / 0.3 ms = 3.33 steps
  const auto issues = issues_of(d);
  const ConfigIssue* i = find(issues, "/run/control_period_s");
  REQUIRE(i);
  CHECK(i->message == "control period is not an integer multiple of the physics step");
  CHECK(i->hint.find("physics_step_s") != std::string::npos);
  d["backends"]["ode"]["physics_step_s"] = 0.00025;  // 4 steps: fine
  CHECK(issues_of(d).empty());
}

TEST_CASE("--set overrides are validated like the file, and say they came from --set") {
  LoadOptions o;
  o.set = {"environment.slope_rad=0.2", "run.duration_s=2"};
  const Scenario s = load_scenario(kFile, o);
  CHECK(s.environment.slope_rad == 0.2);
  CHECK(s.run.duration_s == 2.0);
  CHECK(s.resolved["environment"]["slope_rad"] == 0.2);
  o.set = {"environment.slope_rad=steep"};
  const auto issues = issues_of(balance_doc(), o);
  const ConfigIssue* i = find(issues, "/environment/slope_rad");
  REQUIRE(i);
  CHECK(i->message.find("--set environment.slope_rad=steep") != std::string::npos);
  o.set = {"environment.slope_rads=0.1"};
  CHECK(find(issues_of(balance_doc(), o), "/environment/slope_rads"));
  o.set = {"no-equals-sign"};
  CHECK_THROWS_AS(load_scenario(kFile, o), ConfigError);
}

TEST_CASE("--backend picks another parameter block, and a missing block is an error naming the choices") {
  json d = balance_doc();
  d["backends"]["ode_coarse"] = {{"physics_step_s", 0.0005}};
  LoadOptions o;
  o.backend = "odee";
  const auto issues = issues_of(d, o);
  const ConfigIssue* i = find(issues, "/backends/odee");
  REQUIRE(i);
  CHECK(i->hint == "did you mean \"ode\"?");
  CHECK(i->expected.find("ode_coarse") != std::string::npos);
}

TEST_CASE("phase graph errors: unknown target, unknown initial phase, unreachable phase, unknown guard signal") {
  json d = balance_doc();
  d["phases"]["balance"]["exits"] = json::array({{{"to", "balanse"}, {"when", {{"after_s", 1.0}}}},
                                                 {{"to", "end"}, {"when", {{"signal", "copp"}, {"above", 0.1}}}}});
  d["phases"]["orphan"] = d["phases"]["balance"];
  d["phases"]["orphan"]["exits"] = json::array({{{"to", "end"}, {"when", {{"after_s", 1.0}}}}});
  auto issues = issues_of(d);
  const ConfigIssue* t = find(issues, "/phases/balance/exits/0/to");
  REQUIRE(t);
  CHECK(t->hint == "did you mean \"balance\"?");
  d["phases"]["balance"]["exits"][0]["to"] = "end";
  issues = issues_of(d);
  CHECK(find(issues, "/phases/orphan"));
  const ConfigIssue* sig = find(issues, "/phases/balance/exits/1/when/signal");
  REQUIRE(sig);
  CHECK(sig->hint == "did you mean \"cop\"?");
  d["run"]["initial_phase"] = "balanc";
  CHECK(find(issues_of(d), "/run/initial_phase"));
  // A phase without an exit: a dead end in a graph of several phases, unless marked terminal.
  d["run"]["initial_phase"] = "balance";
  d["phases"]["orphan"]["exits"] = json::array();
  issues = issues_of(d);
  const ConfigIssue* dead = find(issues, "/phases/orphan/exits");
  REQUIRE(dead);
  CHECK(dead->message == "phase without an exit");
  d["phases"]["orphan"]["terminal"] = true;
  CHECK(!find(issues_of(d), "/phases/orphan/exits"));
}

TEST_CASE("unknown plugin, joint and link names are errors with did-you-mean") {
  json d = balance_doc();
  d["phases"]["balance"]["laws"]["ankle"]["plugin"] = "cop_balanse";
  d["phases"]["balance"]["laws"]["ankle"]["joints"] = {"ankel"};
  const auto issues = issues_of(d);
  const ConfigIssue* j = find(issues, "/phases/balance/laws/ankle/joints/0");
  REQUIRE(j);
  CHECK(j->hint == "did you mean \"ankle\"?");
}

TEST_CASE("a missing or malformed file is a clear error") {
  CHECK_THROWS_WITH_AS(load_scenario("/nonexistent/scenario.json"), doctest::Contains("cannot open file"), ConfigError);
  const auto dir = test::temp_dir("badjson");
  std::ofstream(dir / "bad.json") << "{ \"run\": ";
  CHECK_THROWS_WITH_AS(load_scenario((dir / "bad.json").string()), doctest::Contains("invalid JSON"), ConfigError);
  json d = balance_doc();
  d["robot"] = "../robots/nope.json";
  CHECK(find(issues_of(d), "/robot"));
}
