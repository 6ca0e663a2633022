// End-to-end: the paper's own stepping numbers (stepping_paper.json) and the Sec. V-B experiment
// variant (stepping_experiment.json), both with welded feet as the paper's analysis assumes,
// on flat ground and on a 0.2 rad slope with the same file, against docs/model.md §4.3's events.
#include <doctest/doctest.h>

#include <cmath>

#include "test_support.hpp"
#include "zmpctl/host/runner.hpp"

using namespace zmpctl;

namespace {

struct Events {
  RunResult result;
  std::vector<std::pair<std::string, double>> phases;
};

Events run(const std::string& file, double slope) {
  LoadOptions o;
  o.set = {"environment.slope_rad=" + std::to_string(slope)};
  const Scenario sc = load_scenario(test::source_path("configs/scenarios/" + file).string(), o);
  Runner runner(sc, test::registry());
  Events e;
  e.result = runner.run(test::temp_dir("stepping-welded"));
  for (std::size_t i = 0; i < runner.phases().history_size(); ++i)
    e.phases.emplace_back(runner.phases().phase_name(runner.phases().history(i).phase), runner.phases().history(i).t_s);
  return e;
}

double entry(const Events& e, const std::string& phase, int nth = 1) {
  int n = 0;
  for (const auto& [p, t] : e.phases)
    if (p == phase && ++n == nth) return t;
  return NAN;
}

}  // namespace

TEST_CASE("stepping_paper.json (50 mm, 38 mm, 0.9 rad, welded): four steps on flat ground and a 0.2 rad slope") {
  for (double slope : {0.0, 0.2}) {
    CAPTURE(slope);
    const Events e = run("stepping_paper.json", slope);
    REQUIRE(e.result.exit_code == kExitOk);
    CHECK_FALSE(e.result.fell);
    CHECK(e.result.steps_completed == 4);
    CHECK(e.phases.back().first == "end");
    // docs/model.md §4.3 "COP (law 4) + seek": lift-off 4.144 s (α = 0) / 4.152 s (α = 0.2), touchdown
    // 16.681 s / 16.751 s. Indicative events (they depend on the profile and seek choices).
    CHECK(entry(e, "stance_left") == doctest::Approx(slope == 0.0 ? 4.144 : 4.152).epsilon(0.02));
    CHECK(entry(e, "hold_left") == doctest::Approx(slope == 0.0 ? 16.681 : 16.751).epsilon(0.02));
  }
}

TEST_CASE(
    "stepping_experiment.json (Sec. V-B, position-controlled stance ankle, welded): four steps, docs/model.md events") {
  for (double slope : {0.0, 0.2}) {
    CAPTURE(slope);
    const Events e = run("stepping_experiment.json", slope);
    REQUIRE(e.result.exit_code == kExitOk);
    CHECK_FALSE(e.result.fell);
    CHECK(e.result.steps_completed == 4);
    // docs/model.md §4.3 "POS (experiment)": lift-off 4.144 s; touchdown 13.753 s; second lift-off
    // 19.462 s; second touchdown 29.074 s.
    CHECK(entry(e, "stance_left") == doctest::Approx(4.144).epsilon(0.02));
    CHECK(entry(e, "hold_left") == doctest::Approx(13.753).epsilon(0.03));
    CHECK(entry(e, "stance_right") == doctest::Approx(19.462).epsilon(0.03));
    CHECK(entry(e, "hold_right") == doctest::Approx(29.074).epsilon(0.03));
  }
}
