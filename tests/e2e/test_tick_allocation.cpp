// The per-tick control path allocates nothing: a counting operator new
// (tests/support/test_main.cpp) around Runner::tick(), which runs estimator, phase machine,
// laws, interpolators, actuator output, recorder and the backend's read/write/advance.
#include <doctest/doctest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "test_support.hpp"
#include "zmpctl/host/recorder.hpp"
#include "zmpctl/host/run_setup.hpp"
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

// The MCAP path (run.log_format mcap, docs/logs.md): the writer thread encodes every row as JSON
// messages, computes the links' poses, compresses and writes chunks, all in buffers sized before
// the run. Counted over every thread while ticks append rows and the writer writes chunks (a
// chunk every 5 ms of wall time here, so that many are written inside the count).
TEST_CASE("a control tick allocates nothing with log.mcap streaming: the writer thread's MCAP path neither") {
  LoadOptions o;
  o.set = {"run.duration_s=8"};
  const Scenario sc = load_scenario(test::source_path("configs/scenarios/stepping.json").string(), o);
  Runner runner(sc, test::registry());
  runner.start();
  // 5.5 s of 0.1 ms ticks: past the first lift-off (phases, support changes).
  for (int i = 0; i < 55000; ++i) REQUIRE(runner.tick());
  const Recorder& from = runner.recorder();
  REQUIRE(from.rows() > 500);
  const auto dir = test::temp_dir("alloc-mcap");
  Recorder rec(from.names(), from.rows());
  std::vector<std::string> phases;
  for (const auto& p : sc.phases) phases.push_back(p.name);
  rec.set_labels(LogSchema::kPhase, phases);
  rec.set_labels(LogSchema::kSupport, LogSchema::support_labels());
  rec.allocate();
  rec.also_mcap(dir / "log.mcap", sc.robot, 0.005);
  rec.stream_to(dir / "log.csv", 0.001);
  long n = 0;
  {
    const test::AllocationCounter counter;
    for (std::size_t i = 0; i < from.rows(); ++i) {
      double* row = rec.next_row();
      REQUIRE(row != nullptr);
      std::copy(from.row(i), from.row(i) + from.columns(), row);
      if (i % 50 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));  // the writer runs
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    n = counter.count();
  }
  CHECK(n == 0);
  CHECK(rec.rows_written() > from.rows() / 2);  // the writer did write while counted
  rec.close();
  rec.finish_mcap("{}");
  CHECK(std::filesystem::file_size(dir / "log.mcap") > 10000);
}
