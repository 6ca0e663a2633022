// Predictions of the linear model against runs on the ODE backend (the real command line):
// the settle time of balance.json, with its paper gains and with gains designed for poles
// -1, -15, -60, and the overshoot of the weight shift. The README's measured numbers are
// also kept as data (tests/data/analyze/model_reference.json "measured").
#include <cmath>
#include <fstream>
#include <sstream>

#include "analyze_helpers.hpp"

using namespace zmpctl;
using namespace zmpctl::test;

namespace {

struct Series {
  std::vector<double> t, y;
};

Series read_column(const std::filesystem::path& csv, const std::string& column) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) names.push_back(c);
  }
  const auto col = static_cast<std::size_t>(std::find(names.begin(), names.end(), column) - names.begin());
  REQUIRE(col < names.size());
  Series s;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string c;
    for (std::size_t k = 0; std::getline(ss, c, ','); ++k) {
      if (k == 0) s.t.push_back(std::stod(c));
      if (k == col) s.y.push_back(std::stod(c));
    }
  }
  return s;
}

/// Last time |y − final| exceeds the band (docs/model.md 1.5's settling definition).
double settle(const Series& s, double final, double band) {
  for (std::size_t k = s.y.size(); k-- > 0;)
    if (std::abs(s.y[k] - final) > band) return k + 1 < s.t.size() ? s.t[k + 1] : NAN;
  return 0.0;
}

Series run(const std::string& scenario_file, const std::vector<std::string>& set, const std::string& name,
           const std::string& column) {
  const auto dir = temp_dir(name);
  std::string cmd =
      std::string(ZMPCTL_BINARY_DIR) + "/bin/zmpctl run " + source_path("configs/scenarios/" + scenario_file).string();
  for (const auto& s : set) cmd += " --set " + s;
  cmd += " --out " + dir.string();
  std::string output;
  REQUIRE_MESSAGE(run_command(cmd, &output) == 0, output);
  return read_column(dir / "log.csv", column);
}

}  // namespace

TEST_CASE("balance.json: predicted settle time vs ODE (paper gains, and gains designed 5x faster)") {
  const nlohmann::json measured = read_json("tests/data/analyze/model_reference.json").at("measured");
  const Scenario s = scenario("balance.json");
  // Poles -1, -15, -60: ten times faster. (-2, -20, -150 tips the 0.05 kg foot on its real contacts: docs/analyze.md.)
  const auto a = analyse(s, "", analyze::parse_design("poles=-1,-15,-60", "", ""));
  const nlohmann::json ph = phase_of(a, "balance");
  const double predicted = ph.at("response").at("settle_time_2pct_s").get<double>();
  CHECK(predicted == doctest::Approx(measured.at("balance_settle_2pct_s").get<double>()).epsilon(0.05));

  const Series nominal = run("balance.json", {}, "analyze_balance_nominal", "q.ankle");
  const double t_nominal = settle(nominal, 0.0, 0.02 * 0.05);
  MESSAGE("balance.json on ODE: settles (2 %) at " << t_nominal << " s, predicted " << predicted << " s");
  CHECK(predicted == doctest::Approx(t_nominal).epsilon(0.05));

  const auto& d = ph.at("design");
  REQUIRE(d.at("ok").get<bool>());
  std::vector<std::string> set;
  for (const auto& line : d.at("set")) set.push_back(line.get<std::string>());
  set.push_back("run.duration_s=20");
  const Series fast = run("balance.json", set, "analyze_balance_designed", "q.ankle");
  const Series tau = run("balance.json", set, "analyze_balance_designed_tau", "tau.ankle");
  const double t_fast = settle(fast, 0.0, 0.02 * 0.05);
  const double predicted_fast = d.at("response").at("settle_time_2pct_s").get<double>();
  double peak = 0.0;
  for (double v : tau.y) peak = std::max(peak, std::abs(v));
  MESSAGE("designed gains on ODE: settles (2 %) at " << t_fast << " s (predicted " << predicted_fast
                                                     << " s), peak torque " << peak << " N m (predicted "
                                                     << d.at("response").at("peak_torque_nm") << ")");
  CHECK(predicted_fast == doctest::Approx(t_fast).epsilon(0.05));
  CHECK(t_fast * 5.0 <= t_nominal);
  CHECK(peak <= 20.0);  // balance.json's actuator limit
}

TEST_CASE("weight_shift.json: predicted CoP overshoot vs ODE") {
  const nlohmann::json measured = read_json("tests/data/analyze/model_reference.json").at("measured");
  const Scenario s = scenario("weight_shift.json");
  const nlohmann::json ph = phase_of(analyse(s), "shift");
  // The linear model about the equilibrium at the reference's end (where the overshoot happens).
  const auto& r = ph.contains("response_end_model") ? ph.at("response_end_model") : ph.at("response");
  const double predicted = r.at("peak").get<double>();
  const Series cop = run("weight_shift.json", {}, "analyze_weight_shift", "cop");
  // The first frame carries no load yet (cop is nan there): the peak over the loaded ticks.
  double peak = -1.0;
  std::size_t finite = 0;
  for (const double y : cop.y)
    if (std::isfinite(y)) peak = std::max(peak, y), ++finite;
  REQUIRE(finite + 2 >= cop.y.size());
  MESSAGE("weight shift: peak CoP predicted " << predicted * 1e3 << " mm, ODE " << peak * 1e3 << " mm, README "
                                              << measured.at("weight_shift_peak_m").get<double>() * 1e3 << " mm");
  // The overshoot (peak − 50 mm) within 10 % of the measured one.
  CHECK(predicted - 0.05 == doctest::Approx(peak - 0.05).epsilon(0.10));
  CHECK(predicted - 0.05 == doctest::Approx(measured.at("weight_shift_peak_m").get<double>() - 0.05).epsilon(0.10));
}
