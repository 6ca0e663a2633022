// End-to-end: stepping.json with real contacts on MuJoCo (issue 12), flat and on a 0.2 rad slope,
// one step per side (the file's own switch: /phases/hold_left/exits/0/when/all/1/at_least = 1)
// to keep the runtime modest. Checked against the idealised reference model's events (docs/model.md §4.3
// "physical (60/55 mm, 0.3 rad)": lift-off 4.951 / 4.938 s, touchdown 16.323 / 16.372 s on
// α = 0 / 0.2), and physically: no fall, the CoP inside the stance foot in single support.
#include <doctest/doctest.h>

#ifdef ZMPCTL_TEST_MUJOCO

#include <cmath>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "zmpctl/host/runner.hpp"

using namespace zmpctl;

namespace {

struct Outcome {
  RunResult result;
  std::vector<std::pair<std::string, double>> phases;
  std::size_t single = 0, single_outside = 0;
};

Outcome run_mujoco(double slope) {
  LoadOptions o;
  o.backend = "mujoco";
  o.set = {"phases.hold_left.exits.0.when.all.1.at_least=1", "run.duration_s=45",
           "success.0.steps_at_least=2",  // one step per side: two steps, not the file's four
           "environment.slope_rad=" + std::to_string(slope)};
  const Scenario sc = load_scenario(test::source_path("configs/scenarios/stepping.json").string(), o);
  Runner runner(sc, test::registry());
  Outcome out;
  out.result = runner.run(test::temp_dir("stepping-mujoco"));
  const Recorder& rec = runner.recorder();
  const std::size_t cc = rec.column("cop"), cs = rec.column("support");
  for (std::size_t i = 0; i < rec.rows(); ++i) {
    const int s = static_cast<int>(rec.row(i)[cs]);  // 2 = left, 3 = right
    if (s != 2 && s != 3) continue;
    ++out.single;
    const double cop = rec.row(i)[cc];
    const bool inside = s == 2 ? (cop > 0.05 && cop < 0.09) : (cop < -0.05 && cop > -0.09);
    if (!inside) ++out.single_outside;
  }
  for (std::size_t i = 0; i < runner.phases().history_size(); ++i)
    out.phases.emplace_back(runner.phases().phase_name(runner.phases().history(i).phase),
                            runner.phases().history(i).t_s);
  return out;
}

double entry(const Outcome& r, const std::string& phase) {
  for (const auto& [p, t] : r.phases)
    if (p == phase) return t;
  return NAN;
}

void check(const Outcome& r, double lift_off_s, double touchdown_s) {
  REQUIRE(r.result.exit_code == kExitOk);
  CHECK_FALSE(r.result.fell);
  std::vector<std::string> got;
  for (const auto& p : r.phases) got.push_back(p.first);
  const std::vector<std::string> expected = {"shift_left",   "stance_left", "hold_left", "shift_right",
                                             "stance_right", "hold_right",  "settle"};
  REQUIRE(got.size() >= expected.size());
  CHECK(std::vector<std::string>(got.begin(), got.begin() + static_cast<long>(expected.size())) == expected);
  CHECK(r.result.steps_completed == 2);
  MESSAGE("mujoco: lift-off " << entry(r, "stance_left") << " s, touchdown " << entry(r, "hold_left") << " s");
  // The reference model's events within 20 ms (its contacts are idealised; measured: a few ms).
  CHECK(std::abs(entry(r, "stance_left") - lift_off_s) < 0.02);
  CHECK(std::abs(entry(r, "hold_left") - touchdown_s) < 0.02);
  CHECK(r.single > 1000);
  CHECK(r.single_outside == 0);
}

}  // namespace

TEST_CASE("stepping.json on MuJoCo, flat: a step per side without falling, the reference model's switch times") {
  check(run_mujoco(0.0), 4.951, 16.323);
}

TEST_CASE(
    "stepping.json on MuJoCo, 0.2 rad slope: a step per side without falling, the reference model's switch times") {
  check(run_mujoco(0.2), 4.938, 16.372);
}

#endif
