// `zmpctl sweep --shard i/N` and `zmpctl sweep-merge` end to end (docs/sweep_shards.md): three
// shards, each running its share (run index i mod 3), merged into results.csv and report.md equal
// to one unsharded sweep's (wall-time columns aside); a missing, a duplicated and a foreign shard
// (another spec) are refused with exit 2, naming it.
#include <doctest/doctest.h>

#include "sweep_test_helpers.hpp"

namespace {

namespace fs = std::filesystem;
using namespace zmpctl::test::sweep;
using zmpctl::test::run_command;
using zmpctl::test::temp_dir;

/// balance.json for 0.2 s on ODE: 2 slopes × 2 K_p × 2 random frictions = 8 runs.
nlohmann::json small_spec(int seed) {
  return {{"scenario", scenario("balance.json")},
          {"backends", {"ode"}},
          {"set", {{"run.duration_s", 0.2}}},
          {"grid",
           {{"environment.slope_rad", {{"from", -0.1}, {"to", 0.1}, {"n", 2}}},
            {"phases.balance.laws.ankle.params.kp", {300, 500}}}},
          {"random", {{"samples", 2}, {"params", {{"environment.friction", {{"uniform", {0.6, 1.0}}}}}}}},
          {"seed", seed},
          {"limits", {{"wall_time_s", 60}}}};
}

}  // namespace

TEST_SUITE("sweep") {
  TEST_CASE("sweep: three shards merged give the unsharded results.csv and report.md; bad shard sets exit 2") {
    const auto dir = temp_dir("sweep-shards");
    const auto spec = write_spec(dir, small_spec(11)).string();
    std::string out;
    REQUIRE(run_command(zmpctl_bin() + " sweep " + spec + " --jobs 2 --out " + (dir / "full").string(), &out) == 0);
    std::vector<std::string> shard_dirs;
    for (int i = 0; i < 3; ++i) {
      const auto d = (dir / ("shard" + std::to_string(i))).string();
      REQUIRE(run_command(zmpctl_bin() + " sweep " + spec + " --jobs 2 --shard " + std::to_string(i) + "/3 --out " + d,
                          &out) == 0);
      shard_dirs.push_back(d);
      // Its share only: runs 0,3,6 / 1,4,7 / 2,5 of the 8.
      const auto rows = results_without_wall_time(fs::path(d) / "results.csv");
      REQUIRE(rows.size() == (i < 2 ? 4u : 3u));
      for (std::size_t r = 1; r < rows.size(); ++r) CHECK(std::stoi(cells(rows[r])[1]) % 3 == i);
    }
    // Given in any order.
    REQUIRE(run_command(zmpctl_bin() + " sweep-merge " + shard_dirs[2] + " " + shard_dirs[0] + " " + shard_dirs[1] +
                            " --out " + (dir / "merged").string(),
                        &out) == 0);
    INFO(out);
    const auto full = results_without_wall_time(dir / "full" / "results.csv");
    REQUIRE(full.size() == 9);
    CHECK(results_without_wall_time(dir / "merged" / "results.csv") == full);
    const std::string report = read_file(dir / "full" / "report.md");
    REQUIRE_FALSE(report.empty());
    CHECK(read_file(dir / "merged" / "report.md") == report);
    const auto a = nlohmann::json::parse(read_file(dir / "full" / "sweep.json"));
    auto b = nlohmann::json::parse(read_file(dir / "merged" / "sweep.json"));
    CHECK(b["totals"]["done_now"] == 8);
    CHECK(b["totals"]["by_status"] == a["totals"]["by_status"]);
    CHECK(b["resolved"] == a["resolved"]);
    CHECK(b["failures"] == a["failures"]);
    CHECK_FALSE(b.contains("shard"));

    // A missing shard: named with the command that makes it.
    CHECK(run_command(
              zmpctl_bin() + " sweep-merge " + shard_dirs[0] + " " + shard_dirs[1] + " --out " + (dir / "m2").string(),
              &out) == 2);
    CHECK(c_str_contains(out, "missing shard"));
    CHECK(c_str_contains(out, "2/3"));
    // A duplicated one: both folders named.
    CHECK(run_command(zmpctl_bin() + " sweep-merge " + shard_dirs[0] + " " + shard_dirs[1] + " " + shard_dirs[1] + " " +
                          shard_dirs[2] + " --out " + (dir / "m3").string(),
                      &out) == 2);
    CHECK(c_str_contains(out, "duplicated shard"));
    CHECK(c_str_contains(out, shard_dirs[1]));
    // A foreign one: shard 1/3 of a sweep with another seed.
    const auto other = write_spec(dir, small_spec(12), "other.json").string();
    const auto foreign = (dir / "foreign1").string();
    REQUIRE(run_command(zmpctl_bin() + " sweep " + other + " --jobs 2 --shard 1/3 --out " + foreign, &out) == 0);
    CHECK(run_command(zmpctl_bin() + " sweep-merge " + shard_dirs[0] + " " + foreign + " " + shard_dirs[2] + " --out " +
                          (dir / "m4").string(),
                      &out) == 2);
    CHECK(c_str_contains(out, "another sweep"));
    CHECK(c_str_contains(out, foreign));
    CHECK_FALSE(fs::exists(dir / "m2" / "results.csv"));
    CHECK_FALSE(fs::exists(dir / "m4" / "results.csv"));
    // A shard that is not i/N with i < N.
    CHECK(run_command(zmpctl_bin() + " sweep " + spec + " --shard 3/3 --out " + (dir / "bad").string(), &out) == 2);
    CHECK(c_str_contains(out, "--shard"));
  }
}
