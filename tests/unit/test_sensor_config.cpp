// The scenario's "sensors" block in physical units (host/sensor_model.hpp): every new key is read
// and checked (ranges, types, unknown keys with did-you-mean, conflicting keys, delays against the
// backend's physics step), each refusal naming the file, the JSON pointer, expected, found, a hint.
#include <doctest/doctest.h>

#include <fstream>

#include "test_support.hpp"
#include "zmpctl/host/runner.hpp"
#include "zmpctl/host/scenario.hpp"

using namespace zmpctl;
using nlohmann::json;

namespace {

const std::string kFile = test::source_path("configs/scenarios/balance.json").string();  // h = 0.1 ms, T = 1 ms

/// balance.json with the sensors block @p sensors.
json balance_with(json sensors) {
  std::ifstream in(kFile);
  json d = json::parse(in);
  d["sensors"] = std::move(sensors);
  return d;
}

/// Load and build the run (the delays are checked against the physics step there); the issues.
std::vector<ConfigIssue> issues_of(json doc) {
  try {
    const Scenario s = load_scenario_json(std::move(doc), kFile, LoadOptions{});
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

TEST_CASE("sensors block: every key in physical units is accepted together and read as given") {
  const json sensors = {{"encoder_noise_rad", 1e-4},
                        {"encoder_counts_per_rev", 65536},
                        {"cell_noise_n", 0.05},
                        {"cell_bias_n", {{"uniform_n", 0.2}}},
                        {"cell_drift_n_per_s", 0.01},
                        {"cell_filter_hz", 200},
                        {"encoder_delay_s", 0.0003},
                        {"cell_delay_s", 0.002},
                        {"velocity", "difference"},
                        {"velocity_filter_hz", 50},
                        {"seed", 3},
                        {"description", "as built"}};
  CHECK(issues_of(balance_with(sensors)).empty());
  const Scenario s = load_scenario_json(balance_with(sensors), kFile, LoadOptions{});
  CHECK(s.sensors.encoder_counts_per_rev == 65536.0);
  CHECK(s.sensors.cell_bias_drawn);
  CHECK(s.sensors.cell_bias_n == 0.2);
  CHECK(s.sensors.encoder_delay_s == 0.0003);
  CHECK(s.sensors.cell_delay_s == 0.002);
  CHECK(s.sensors.velocity == VelocitySource::difference);
  CHECK(s.sensors.velocity_filter_hz == 50.0);
  const Runner r(s, test::registry());
  CHECK(r.substeps() == 10);
  // Absent delays are "not given" (and then 0), not 0 given.
  const Scenario none = load_scenario_json(balance_with({{"cell_noise_n", 0.1}}), kFile, LoadOptions{});
  CHECK(none.sensors.encoder_delay_s < 0.0);
  CHECK(none.sensors.cell_bias_n == 0.0);
  CHECK_FALSE(none.sensors.cell_bias_drawn);
}

TEST_CASE("sensors block: a delay off the physics step names the key, the step and the nearest valid values") {
  const auto issues = issues_of(balance_with({{"encoder_delay_s", 0.00015}}));
  const ConfigIssue* i = find(issues, "/sensors/encoder_delay_s");
  REQUIRE(i);
  CHECK(i->file == kFile);
  CHECK(i->message.find("physics step is 0.0001 s") != std::string::npos);
  CHECK(i->expected == "a multiple of 0.0001 s");
  CHECK(i->found == "0.00015 s");
  CHECK(i->hint == "the nearest valid values are 0.0001 s and 0.0002 s");
  CHECK(find(issues_of(balance_with({{"cell_delay_s", 0.00125}})), "/sensors/cell_delay_s"));
  // Both forms of a delay.
  // The issues are kept alive while `both` points into them.
  const std::vector<ConfigIssue> both_issues = issues_of(balance_with({{"delay_ticks", 2}, {"cell_delay_s", 0.002}}));
  const ConfigIssue* both = find(both_issues, "/sensors/delay_ticks");
  REQUIRE(both);
  CHECK(both->hint.find("keep one") != std::string::npos);
}

TEST_CASE("sensors block: ranges, types, names and conflicts are refused with expected vs found") {
  auto one = [](json sensors, const std::string& pointer) {
    CAPTURE(pointer);
    const auto issues = issues_of(balance_with(std::move(sensors)));
    const ConfigIssue* i = find(issues, pointer);
    REQUIRE(i);
    CHECK(i->file == kFile);
    return *i;
  };
  CHECK(one({{"encoder_delay_s", -0.001}}, "/sensors/encoder_delay_s").found == "number -0.001");
  CHECK(one({{"cell_filter_hz", -5}}, "/sensors/cell_filter_hz").message.find("range") != std::string::npos);
  CHECK(one({{"encoder_counts_per_rev", "many"}}, "/sensors/encoder_counts_per_rev").message == "wrong type");
  CHECK(one({{"velocity", "diference"}}, "/sensors/velocity").hint == "did you mean \"difference\"?");
  CHECK(one({{"cell_filter_hertz", 100}}, "/sensors/cell_filter_hertz").hint == "did you mean \"cell_filter_hz\"?");
  CHECK(one({{"encoder_counts_per_rev", 4096}, {"encoder_quantum_rad", 0.001}}, "/sensors/encoder_counts_per_rev")
            .hint.find("keep one") != std::string::npos);
  CHECK(one({{"velocity_filter_hz", 30}}, "/sensors/velocity_filter_hz").expected == "\"velocity\": \"difference\"");
  CHECK(one({{"cell_bias_n", {{"uniform", 1}}}}, "/sensors/cell_bias_n/uniform").hint == "did you mean \"uniform_n\"?");
  CHECK(one({{"cell_bias_n", {{"uniform_n", -1}}}}, "/sensors/cell_bias_n/uniform_n").found == "number -1");
  CHECK(one({{"cell_bias_n", "large"}}, "/sensors/cell_bias_n").message == "wrong type");
  CHECK(one({{"cell_drift_n_per_s", 5000}}, "/sensors/cell_drift_n_per_s").found == "number 5000");
}
