// The per-tick control path allocates nothing (STYLE.md #14): a counting operator new
// (tests/support/test_main.cpp) around Runner::tick(), which runs estimator, phase machine,
// laws, interpolators, actuator output, recorder and the backend's read/write/advance.
#include <doctest/doctest.h>

#include "test_support.hpp"
#include "zmpctl/host/runner.hpp"

using namespace zmpctl;

namespace {
long allocations_over_ticks(const std::string& scenario, std::vector<std::string> set, int ticks) {
  LoadOptions o;
  o.set = std::move(set);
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
