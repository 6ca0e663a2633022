// `zmpctl sweep` end to end, through the real command line and real runs (balance.json cut to a
// fraction of a second): results independent of --jobs, resume, a crashing and a hanging run
// recorded while the sweep goes on, and bad specs refused (exit 2) before any run starts.
#include <doctest/doctest.h>

#include <set>

#include "sweep_test_helpers.hpp"

namespace {

namespace fs = std::filesystem;
using namespace zmpctl::test::sweep;
using zmpctl::test::run_command;
using zmpctl::test::temp_dir;

/// balance.json for 0.2 s on ODE: a 2 × 2 grid (slope × K_p) × 2 random frictions = 8 runs.
nlohmann::json small_spec() {
  return {{"scenario", scenario("balance.json")},
          {"backends", {"ode"}},
          {"set", {{"run.duration_s", 0.2}}},
          {"grid",
           {{"environment.slope_rad", {{"from", -0.1}, {"to", 0.1}, {"n", 2}}},
            {"phases.balance.laws.ankle.params.kp", {300, 500}}}},
          {"random", {{"samples", 2}, {"params", {{"environment.friction", {{"uniform", {0.6, 1.0}}}}}}}},
          {"seed", 11},
          {"metrics", {{{"name", "max_abs_phi"}, {"signal", "phi"}, {"stat", "max_abs"}, {"phase", "balance"}}}},
          {"limits", {{"wall_time_s", 60}}}};
}

std::size_t data_rows(const fs::path& csv) { return results_without_wall_time(csv).size() - 1; }

}  // namespace

TEST_SUITE("sweep") {
  TEST_CASE(
      "sweep: --jobs 1 and --jobs 2 give the same results.csv (wall-time columns aside), and every row is a real run") {
    const auto dir = temp_dir("sweep-jobs");
    const auto spec = write_spec(dir, small_spec());
    std::string out1, out2;
    REQUIRE(run_command(zmpctl_bin() + " sweep " + spec.string() + " --jobs 1 --out " + (dir / "j1").string(), &out1) ==
            0);
    REQUIRE(run_command(zmpctl_bin() + " sweep " + spec.string() + " --jobs 2 --out " + (dir / "j2").string(), &out2) ==
            0);
    const auto a = results_without_wall_time(dir / "j1" / "results.csv");
    const auto b = results_without_wall_time(dir / "j2" / "results.csv");
    REQUIRE(a.size() == 9);
    CHECK(a == b);
    // The header, then the rows in run order with their swept values and a finished run's metrics.
    const auto h = cells(a[0]);
    REQUIRE(h.size() > 10);
    CHECK(h[0] == "run_id");
    CHECK(h[3] == "environment.slope_rad");
    CHECK(h[4] == "phases.balance.laws.ankle.params.kp");
    CHECK(h[5] == "environment.friction");
    std::set<std::string> frictions;
    for (std::size_t i = 1; i < a.size(); ++i) {
      const auto c = cells(a[i]);
      CHECK(c[1] == std::to_string(i - 1));
      const auto col = [&](const std::string& n) {
        return c[static_cast<std::size_t>(std::find(h.begin(), h.end(), n) - h.begin())];
      };
      CHECK(col("status") == "ok");
      CHECK(col("exit_code") == "0");
      CHECK(col("fell") == "0");
      CHECK(col("ticks") == "200");  // 0.2 s at 1 ms
      // The robot starts at θ = 0.05 rad (balance.json): the largest |φ| in the phase is about that.
      CHECK(std::stod(col("max_abs_phi")) > 0.01);
      CHECK(std::stod(col("max_abs_phi")) < 0.5);
      CHECK(std::stod(col("peak_abs_tau.ankle")) > 0.0);
      frictions.insert(c[5]);
    }
    CHECK(frictions.size() == 8);  // a fresh draw per point
    CHECK(c_str_contains(out1, "8 runs done now"));
    const auto sj = nlohmann::json::parse(read_file(dir / "j2" / "sweep.json"));
    CHECK(sj["totals"]["runs"] == 8);
    CHECK(sj["totals"]["failed_now"] == 0);
    CHECK(sj["resolved"]["grid"]["environment.slope_rad"] == nlohmann::json({-0.1, 0.1}));
    CHECK(!fs::exists(dir / "j1" / "runs" / cells(a[1])[0]));  // a finished run's folder is removed
  }

  TEST_CASE("sweep: --resume runs nothing that is done; a deleted row is run again, alone, to the same result") {
    const auto dir = temp_dir("sweep-resume");
    const auto spec = write_spec(dir, small_spec());
    const std::string cmd = zmpctl_bin() + " sweep " + spec.string() + " --jobs 2 --out " + (dir / "o").string();
    REQUIRE(run_command(cmd) == 0);
    const auto first = results_without_wall_time(dir / "o" / "results.csv");
    std::string out;
    CHECK(run_command(cmd, &out) == 2);  // results are there: refused without --resume
    CHECK(c_str_contains(out, "pass --resume"));
    REQUIRE(run_command(cmd + " --resume", &out) == 0);
    CHECK(c_str_contains(out, "0 runs done now (8 done before)"));
    CHECK(results_without_wall_time(dir / "o" / "results.csv") == first);
    // Delete row 3 (run index 2).
    {
      const std::string text = read_file(dir / "o" / "results.csv");
      std::stringstream ss(text);
      std::string line, kept;
      std::size_t n = 0;
      while (std::getline(ss, line)) {
        if (n++ != 3) kept += line + "\n";
      }
      std::ofstream(dir / "o" / "results.csv") << kept;
    }
    REQUIRE(data_rows(dir / "o" / "results.csv") == 7);
    REQUIRE(run_command(cmd + " --resume", &out) == 0);
    CHECK(c_str_contains(out, "1 runs done now (7 done before)"));
    CHECK(results_without_wall_time(dir / "o" / "results.csv") == first);
  }

  TEST_CASE("sweep: a crashing run and a hanging run are recorded with their exit and error, and the sweep goes on") {
    const auto dir = temp_dir("sweep-failures");
    // The fake backend (tests/plugins_fake) aborts the process at abort_after_s; ODE given 1000 s of
    // simulated time cannot finish within the 2 s wall-time limit and is killed.
    nlohmann::json s = {{"scenario", scenario("balance.json")},
                        {"backends", {"fake"}},
                        {"set", {{"backends.fake", {{"physics_step_s", 0.0001}}}, {"run.duration_s", 0.1}}},
                        {"grid", {{"backends.fake.abort_after_s", {0, 0.05}}}},
                        {"limits", {{"wall_time_s", 2}}}};
    auto spec = write_spec(dir, s, "crash.json");
    std::string out;
    CHECK(
        run_command(with_fake(zmpctl_bin()) + " sweep " + spec.string() + " --jobs 2 --out " + (dir / "crash").string(),
                    &out) == 1);
    auto rows = results_without_wall_time(dir / "crash" / "results.csv");
    REQUIRE(rows.size() == 3);
    const auto h = cells(rows[0]);
    const auto col = [&](const std::vector<std::string>& c, const std::string& n) {
      return c[static_cast<std::size_t>(std::find(h.begin(), h.end(), n) - h.begin())];
    };
    CHECK(col(cells(rows[1]), "status") == "ok");
    const auto crashed = cells(rows[2]);
    CHECK(col(crashed, "status") == "crashed");
    CHECK(col(crashed, "exit_code") == std::to_string(128 + 6));  // SIGABRT
    CHECK(c_str_contains(rows[2], "killed by signal 6"));
    CHECK(fs::exists(dir / "crash" / "runs" / crashed[0] / "run.log"));  // kept for a failed run
    CHECK(!fs::exists(dir / "crash" / "runs" / cells(rows[1])[0]));
    CHECK(c_str_contains(out, "failed: run 1"));

    s = {{"scenario", scenario("balance.json")},
         {"backends", {"ode"}},
         {"grid", {{"run.duration_s", {0.1, 1000}}}},
         {"limits", {{"wall_time_s", 2}}}};
    spec = write_spec(dir, s, "hang.json");
    CHECK(run_command(zmpctl_bin() + " sweep " + spec.string() + " --jobs 2 --out " + (dir / "hang").string(), &out) ==
          1);
    rows = results_without_wall_time(dir / "hang" / "results.csv");
    REQUIRE(rows.size() == 3);
    CHECK(col(cells(rows[1]), "status") == "ok");
    CHECK(col(cells(rows[2]), "status") == "timeout");
    CHECK(col(cells(rows[2]), "exit_code") == std::to_string(128 + 9));  // SIGKILL
    CHECK(c_str_contains(rows[2], "wall-time limit of 2 s"));
    const auto sj = nlohmann::json::parse(read_file(dir / "hang" / "sweep.json"));
    REQUIRE(sj["failures"].size() == 1);
    CHECK(sj["failures"][0]["status"] == "timeout");
  }

  TEST_CASE("sweep: SIGINT stops the sweep (exit 130) with the finished rows kept; --resume runs only the rest") {
    const auto dir = temp_dir("sweep-sigint");
    // Six runs of 30 s simulated (about a second of wall time each): SIGINT once the first row is in.
    const nlohmann::json s = {{"scenario", scenario("balance.json")},
                              {"backends", {"ode"}},
                              {"set", {{"run.duration_s", 30}}},
                              {"grid", {{"environment.slope_rad", {{"from", -0.1}, {"to", 0.1}, {"n", 6}}}}}};
    const auto spec = write_spec(dir, s);
    const auto out = dir / "o";
    const std::string sweep = zmpctl_bin() + " sweep " + spec.string() + " --jobs 2 --out " + out.string();
    const std::string csv = (out / "results.csv").string();
    std::string log;
    REQUIRE(run_command("sh -c '" + sweep + " > " + (dir / "log").string() +
                            " 2>&1 & p=$!; "
                            "until [ -f " +
                            csv + " ] && [ $(wc -l < " + csv +
                            ") -ge 2 ]; do sleep 0.05; done; "
                            "kill -INT $p; wait $p; echo rc=$?'",
                        &log) == 0);
    CAPTURE(log);
    CHECK(c_str_contains(log, "rc=130"));
    const auto sj = nlohmann::json::parse(read_file(out / "sweep.json"));
    CHECK(sj["interrupted"] == true);
    const std::size_t done = sj["totals"]["in_results"];
    CHECK(done >= 1);
    CHECK(done < 6);
    CHECK(data_rows(out / "results.csv") == done);
    std::string out2;
    REQUIRE(run_command(sweep + " --resume", &out2) == 0);
    CHECK(c_str_contains(out2, std::to_string(6 - done) + " runs done now (" + std::to_string(done) + " done before)"));
    CHECK(data_rows(out / "results.csv") == 6);
  }

  TEST_CASE("sweep: bad specs exit 2 before any run, naming the file, the pointer and the fix") {
    const auto dir = temp_dir("sweep-bad");
    struct Case {
      nlohmann::json patch;
      std::string expect;
    };
    const std::vector<Case> cases = {
        {{{"grdi", nlohmann::json::object()}}, "/grdi: unknown key"},
        {{{"backends", "ode"}}, "/backends: wrong type"},
        {{{"grid", {{"environment.slope_rad", nlohmann::json::array()}}}}, "/grid/environment.slope_rad: empty axis"},
        {{{"grid", nlohmann::json::object()}}, "/grid: empty grid"},
        {{{"seed", "x"}}, "/seed: wrong type"},
        // A key the scenario does not have: reported by the scenario loader, with the run and its --set.
        {{{"grid", {{"environment.slop_rad", {0.1}}}}}, "/environment/slop_rad: unknown key"},
    };
    for (std::size_t i = 0; i < cases.size(); ++i) {
      nlohmann::json s = small_spec();
      s.merge_patch(cases[i].patch);
      if (cases[i].patch.contains("grid") && cases[i].patch["grid"].empty())
        s["grid"] = nlohmann::json::object();  // merge_patch merges {}
      const auto spec = write_spec(dir, s, "bad" + std::to_string(i) + ".json");
      const auto out_dir = dir / ("out" + std::to_string(i));
      std::string out;
      CAPTURE(cases[i].expect);
      CHECK(run_command(zmpctl_bin() + " sweep " + spec.string() + " --out " + out_dir.string(), &out) == 2);
      CAPTURE(out);
      CHECK(c_str_contains(out, cases[i].expect));
      CHECK(!fs::exists(out_dir / "results.csv"));  // nothing ran
    }
    std::string out;
    const auto spec = write_spec(dir, small_spec(), "ok.json");
    CHECK(
        run_command(zmpctl_bin() + " sweep " + spec.string() + " --set run.duraton_s=1 --out " + (dir / "cli").string(),
                    &out) == 2);
    CHECK(c_str_contains(out, "/run/duraton_s: unknown key"));
    CHECK(c_str_contains(out, "did you mean \"duration_s\""));
    CHECK(!fs::exists(dir / "cli" / "results.csv"));
  }

}  // TEST_SUITE
