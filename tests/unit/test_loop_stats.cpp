// LoopStats: quantiles, misses and the longest miss run against hand-counted sequences.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include "zmpctl/host/loop_stats.hpp"

using namespace zmpctl;

TEST_CASE("loop stats: quantiles of 1..100 us are the values themselves to the 50 ns bin") {
  DurationHistogram h;
  for (int i = 1; i <= 100; ++i) h.add(i * 1e-6);
  CHECK(h.count() == 100);
  // The 50th of 100 sorted values is 50 us; the bin [50.00, 50.05) us reports its upper edge.
  CHECK(h.quantile(0.50) == doctest::Approx(50.05e-6).epsilon(1e-9));
  CHECK(h.quantile(0.99) == doctest::Approx(99.05e-6).epsilon(1e-9));
  CHECK(h.max() == doctest::Approx(100e-6));
  CHECK(h.quantile(1.0) == doctest::Approx(100e-6));  // capped by the exact max
  CHECK(h.min() == doctest::Approx(1e-6));
}

TEST_CASE("loop stats: coarse tier (1 us bins beyond 200 us) and values past 200 ms") {
  DurationHistogram h;
  h.add(1.5e-3);
  h.add(2.5e-3);
  h.add(0.5);                                                         // beyond the last bin: counted there, max exact
  CHECK(h.quantile(0.0) == doctest::Approx(1.501e-3).epsilon(1e-9));  // first value's bin upper edge
  CHECK(h.quantile(0.5) == doctest::Approx(2.501e-3).epsilon(1e-9));
  CHECK(h.max() == doctest::Approx(0.5));
  CHECK(h.quantile(1.0) == doctest::Approx(0.2).epsilon(1e-6));  // the last bin's edge (200 ms) < max
}

TEST_CASE("loop stats: misses and the longest run of consecutive misses") {
  LoopStats s(1e-3);
  // slack pattern (ms): + - - + - - - + ; 5 misses, longest run 3, min slack -0.3 ms
  const double slack_ms[] = {0.5, -0.1, -0.2, 0.4, -0.3, -0.1, -0.05, 0.2};
  for (double sl : slack_ms) {
    LoopSample smp;
    smp.slack_s = sl * 1e-3;
    smp.compute_s = 1e-3 - sl * 1e-3;
    smp.period_s = 1.0e-3 + 0.01e-3;  // every period 10 us long
    s.add(smp);
  }
  CHECK(s.ticks() == 8);
  CHECK(s.missed() == 5);
  CHECK(s.longest_miss_run() == 3);
  CHECK(s.min_slack_s() == doctest::Approx(-0.3e-3));
  CHECK(s.period_error().max() == doctest::Approx(10e-6).epsilon(1e-6));
  const nlohmann::json j = s.to_json(true);
  CHECK(j["missed_deadlines"] == 5);
  CHECK(j["longest_miss_run"] == 3);
  CHECK(j["slack_us"]["min"].get<double>() == doctest::Approx(-300.0));
  CHECK(j["compute_us"]["max"].get<double>() == doctest::Approx(1300.0));
  CHECK(j["paced"] == true);
  // 5 of 8 missed: the 1st percentile is clamped at 0, i.e. the first bin, reported by its
  // upper edge of 50 ns.
  CHECK(j["slack_us"]["p1"].get<double>() == doctest::Approx(0.05));
  CHECK(j["period_error_us"]["max"].get<double>() == doctest::Approx(10.0).epsilon(1e-6));
  CHECK(s.to_json(false)["wake_latency_us"].is_null());
}

TEST_CASE("loop stats: deadlines that passed without a tick are misses and extend the run") {
  LoopStats s(1e-3);
  LoopSample ok;
  ok.slack_s = 0.5e-3;
  LoopSample stalled = ok;
  stalled.skipped_periods = 31;  // woke 32 ms late on a 1 ms grid: 31 deadlines had no tick
  LoopSample late = ok;
  late.slack_s = -0.1e-3;
  s.add(ok);
  s.add(stalled);  // 31 misses
  s.add(late);     // 1 more, directly after: a run of 32
  s.add(ok);
  CHECK(s.missed() == 32);
  CHECK(s.longest_miss_run() == 32);
}
