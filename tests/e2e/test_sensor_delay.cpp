// Sensor delays in physical units through the whole program (zmpctl run, ODE, balance.json: physics
// step 0.1 ms, control period 1 ms): an encoder delay of 3 physics steps changes the run; delays
// of a whole number of ticks in seconds give the log of delay_ticks byte for byte; a delay off the
// physics step exits 2 naming the key.
#include <doctest/doctest.h>

#include "test_support.hpp"

using zmpctl::test::run_argv;
using zmpctl::test::zmpctl_bin;

namespace {
std::string run_balance(const std::filesystem::path& dir, const std::vector<std::string>& sets) {
  std::vector<std::string> argv{
      zmpctl_bin(), "run",       zmpctl::test::scenario_path("balance.json"), "--set", "run.duration_s=3",
      "--out",      dir.string()};
  for (const auto& s : sets) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  std::string out;
  const int rc = run_argv(argv, &out);
  CAPTURE(out);
  CHECK(rc == 0);
  return zmpctl::test::read_text(dir / "log.csv");
}
}  // namespace

TEST_CASE("an encoder delay of 3 physics steps changes a run; whole ticks in seconds equal delay_ticks") {
  const auto dir = zmpctl::test::temp_dir("sensor_delay");
  const std::string none = run_balance(dir / "none", {});
  const std::string zero = run_balance(dir / "zero", {"sensors.encoder_delay_s=0", "sensors.cell_delay_s=0"});
  const std::string steps3 = run_balance(dir / "steps3", {"sensors.encoder_delay_s=0.0003"});
  const std::string ticks2 = run_balance(dir / "ticks2", {"sensors.delay_ticks=2"});
  const std::string secs2 = run_balance(dir / "secs2", {"sensors.encoder_delay_s=0.002", "sensors.cell_delay_s=0.002"});
  REQUIRE(!none.empty());
  CHECK(zero == none);    // a delay of 0 s is no delay: the same bytes
  CHECK(steps3 != none);  // 0.3 ms of encoder delay: the controller acts on older angles
  CHECK(ticks2 != none);
  CHECK(secs2 == ticks2);  // 2 ms = 2 ticks: the same measurement at every tick
  // One physics step less or more than 2 ticks is another run again.
  CHECK(run_balance(dir / "secs2m", {"sensors.encoder_delay_s=0.0019", "sensors.cell_delay_s=0.0019"}) != ticks2);
}

TEST_CASE("a sensor delay that is not a multiple of the physics step exits 2 naming the key") {
  std::string out;
  CHECK(run_argv({zmpctl_bin(), "validate", zmpctl::test::scenario_path("balance.json"), "--set",
                  "sensors.cell_delay_s=0.00025"},
                 &out) == 2);
  CHECK(out.find("/sensors/cell_delay_s") != std::string::npos);
  CHECK(out.find("the nearest valid values are 0.0002 s and 0.0003 s") != std::string::npos);
}
