// The per-tick control path allocates nothing: a counting operator new
// (tests/support/test_main.cpp) around Runner::tick(), which runs estimator, phase machine,
// laws, interpolators, actuator output, recorder and the backend's read/write/advance.
#include <doctest/doctest.h>

#include "test_support.hpp"
#include "zmpctl/host/runner.hpp"

using namespace zmpctl;

namespace {
long allocations_over_ticks(const std::string& scenario, std::vector<std::string> set, int ticks,
                            const std::string& backend = "") {
  LoadOptions o;
  o.set = std::move(set);
  o.backend = backend;
  const Scenario sc = load_scenario(test::source_path("configs/scenarios/" + scenario).string(), o);
  Runner runner(sc, test::registry());
  runner.start();
  for (int i = 0; i < 50; ++i) REQUIRE(runner.tick());  // warm-up: first contacts, first weld
  const test::AllocationCounter counter;
  for (int i = 0; i < ticks; ++i)
    if (!runner.tick()) break;
  const long n = counter.count();
  // The counter is live: work that does allocate (building the summary) is seen.
  const test::AllocationCounter probe;
  (void)runner.summary();
  CHECK(probe.count() > 0);
  return n;
}
}  // namespace

TEST_CASE("a control tick allocates nothing: balance with real contact") {
  CHECK(allocations_over_ticks("balance.json", {"run.duration_s=5"}, 2000) == 0);
}

TEST_CASE("a control tick allocates nothing: balance with a welded foot on a slope") {
  CHECK(allocations_over_ticks("balance_welded.json", {"run.duration_s=5", "environment.slope_rad=0.2"}, 2000) == 0);
}

TEST_CASE("a control tick allocates nothing: balance with encoder and cell noise, quantisation and a delay") {
  CHECK(allocations_over_ticks("balance.json",
                               {"run.duration_s=5", "sensors.encoder_noise_rad=0.0005", "sensors.cell_noise_n=0.05",
                                "sensors.encoder_quantum_rad=0.0015", "sensors.delay_ticks=20", "sensors.seed=7"},
                               2000) == 0);
}

TEST_CASE("a control tick allocates nothing: balance with sensors in physical units and reads between ticks") {
  // Encoder delay 0.7 ms = 7 steps (a read 3 steps into each tick), cells 1.25 ms (a read after
  // 7 steps), a cell filter, bias, drift, the difference velocity filtered, counts per revolution.
  CHECK(allocations_over_ticks("balance.json",
                               {"run.duration_s=5", "sensors.encoder_delay_s=0.0007", "sensors.cell_delay_s=0.0013",
                                "sensors.cell_filter_hz=200", "sensors.cell_bias_n=0.1",
                                "sensors.cell_drift_n_per_s=0.01", "sensors.velocity=\"difference\"",
                                "sensors.velocity_filter_hz=100", "sensors.encoder_counts_per_rev=65536"},
                               2000) == 0);
}

#ifdef ZMPCTL_TEST_MUJOCO
// MuJoCo works in the mjData arena sized at mj_makeData (its stack for the solver's scratch), so
// its step allocates nothing either; the weld switches of stepping.json (welded feet through
// touchdown and lift-off) only change eq_active / eq_data / geom_conaffinity in place.
TEST_CASE("a control tick allocates nothing: MuJoCo, balance with real contact and welded on a slope") {
  CHECK(allocations_over_ticks("balance.json", {"run.duration_s=5"}, 2000, "mujoco") == 0);
  CHECK(allocations_over_ticks("balance_welded.json", {"run.duration_s=5", "environment.slope_rad=0.2"}, 2000,
                               "mujoco") == 0);
}

TEST_CASE("a control tick allocates nothing: MuJoCo, stepping with real contacts through the first lift-off") {
  // stepping.json lifts the left foot at about 5 s: 2000 ticks from 4.9 s cross the lift-off.
  LoadOptions o;
  o.backend = "mujoco";
  o.set = {"run.duration_s=6"};
  const Scenario sc = load_scenario(test::source_path("configs/scenarios/stepping.json").string(), o);
  Runner runner(sc, test::registry());
  runner.start();
  for (int i = 0; i < 49000; ++i) REQUIRE(runner.tick());
  const test::AllocationCounter counter;
  for (int i = 0; i < 2000; ++i)
    if (!runner.tick()) break;
  CHECK(counter.count() == 0);
}
#endif
