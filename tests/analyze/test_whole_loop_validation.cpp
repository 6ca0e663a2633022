// analyze's whole-loop predictions against where simulated runs start to grow: the boundaries
// measured by tools/analyze_validation/run_boundary.py (bisection of `zmpctl run` over an added
// sensor delay or the control period, each file naming its command) and committed in
// tests/data/analyze/boundary_*.json. The predicted critical delay and largest stable period must
// lie within a factor 1.5 of the runs' boundary (the verdict flips inside that band), stay the same
// when the physics step is halved, and the runs' verdicts either side of the boundary must not
// have depended on the physics step.
#include <cmath>

#include "analyze_helpers.hpp"

using namespace zmpctl;
using namespace zmpctl::test;

namespace {

struct Prediction {
  double delay_ticks = 0.0;  // first unstable added delay, control ticks
  double period_s = 0.0;     // largest stable control period
  double first_unstable_period_s = 0.0;
};

Prediction predict(const nlohmann::json& data, std::vector<std::string> extra = {}) {
  std::vector<std::string> set = data.at("set").get<std::vector<std::string>>();
  set.insert(set.end(), extra.begin(), extra.end());
  const std::string file = data.at("config").get<std::string>();
  const std::string name = file.substr(file.rfind('/') + 1);
  const auto a = analyse(scenario(name, set));
  Prediction p;
  bool first = true;
  // Every operating point of the phase must be stable: the worst one decides.
  for (const auto& op : a.at("phases").at(0).at("operating_points")) {
    const auto& w = op.at("whole_loop");
    const double t = w.at("control_period_s").get<double>();
    const double d = w.at("critical_delay").at("added_s").get<double>() / t;
    const double per = w.at("largest_stable_control_period").at("period_s").get<double>();
    const double per_u = w.at("largest_stable_control_period").at("first_unstable_s").get<double>();
    p.delay_ticks = first ? d : std::min(p.delay_ticks, d);
    p.period_s = first ? per : std::min(p.period_s, per);
    p.first_unstable_period_s = first ? per_u : std::min(p.first_unstable_period_s, per_u);
    first = false;
  }
  return p;
}

void check_boundary(const std::string& file) {
  const nlohmann::json data = read_source_json("tests/data/analyze/" + file);
  INFO(file << ": " << data.at("command").get<std::string>());
  CHECK(data.at("halved_physics_step_same_verdicts").get<bool>());
  const Prediction p = predict(data);
  const Prediction half = predict(data, {"backends.ode.physics_step_s=5e-05"});
  if (data.at("axis") == "delay") {
    const double last = data.at("last_stable").get<double>(), first = data.at("first_unstable").get<double>();
    INFO("predicted first unstable added delay " << p.delay_ticks << " ticks; runs: stable at " << last
                                                 << ", growing at " << first);
    CHECK(p.delay_ticks > last / 1.5);
    CHECK(p.delay_ticks <= first * 1.5);
    CHECK(half.delay_ticks == doctest::Approx(p.delay_ticks).epsilon(0.02));
  } else {
    const double last = data.at("last_stable_s").get<double>(), first = data.at("first_unstable_s").get<double>();
    INFO("predicted largest stable period " << p.period_s << " s; runs: stable at " << last << " s, growing at "
                                            << first << " s");
    CHECK(p.first_unstable_period_s > last / 1.5);
    CHECK(p.period_s < first * 1.5);
    CHECK(half.period_s == doctest::Approx(p.period_s).epsilon(0.02));
  }
}

}  // namespace

TEST_CASE("whole loop vs runs: balance.json, added sensor delay (unilateral and welded contact)") {
  check_boundary("boundary_balance_delay.json");
  check_boundary("boundary_balance_welded_delay.json");
  // The verdict itself at delays a factor 1.5 either side of the welded runs' boundary.
  const nlohmann::json data = read_source_json("tests/data/analyze/boundary_balance_welded_delay.json");
  const auto below = static_cast<int>(std::floor(data.at("last_stable").get<double>() / 1.5));
  const auto above = static_cast<int>(std::ceil(data.at("first_unstable").get<double>() * 1.5));
  auto verdict = [&](int ticks) {
    return phase_of(analyse(scenario("balance.json",
                                     {"environment.contact=welded", "sensors.delay_ticks=" + std::to_string(ticks)})),
                    "balance")
        .at("verdict")
        .get<std::string>();
  };
  CHECK(verdict(below) == "stable");
  CHECK(verdict(above) == "unstable");
}

TEST_CASE("whole loop vs runs: balance.json, control period (unilateral and welded contact)") {
  check_boundary("boundary_balance_period.json");
  check_boundary("boundary_balance_welded_period.json");
}

TEST_CASE("whole loop vs runs: weight_shift.json, added sensor delay and control period") {
  check_boundary("boundary_weight_shift_delay.json");
  check_boundary("boundary_weight_shift_period.json");
}
