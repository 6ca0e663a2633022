// `zmpctl view` on a sweep directory that is broken: exit 2 naming the file and what is wrong, no
// page written; a sweep is shown alone.
#include <doctest/doctest.h>

#include "sweep_test_helpers.hpp"

namespace {

namespace fs = std::filesystem;
using namespace zmpctl::test::sweep;
using zmpctl::test::run_command;
using zmpctl::test::temp_dir;

}  // namespace

TEST_SUITE("sweep") {
  TEST_CASE("sweep view: a broken sweep.json or results.csv exits 2 naming the file; a sweep is shown alone") {
    const auto dir = temp_dir("sweep-view-bad");
    const nlohmann::json s = {{"scenario", scenario("balance.json")},
                              {"backends", {"ode"}},
                              {"set", {{"run.duration_s", 0.1}}},
                              {"grid", {{"environment.slope_rad", {0.0, 0.1}}}}};
    std::string out;
    REQUIRE(run_command(zmpctl_bin() + " sweep " + write_spec(dir, s).string() + " --out " + (dir / "sw").string(),
                        &out) == 0);
    REQUIRE(fs::exists(dir / "sw" / "report.html"));
    REQUIRE(run_command(zmpctl_bin() + " view " + (dir / "sw").string(), &out) == 0);
    CHECK(fs::exists(dir / "sw" / "view.html"));

    // Two directories: a sweep is shown alone.
    CHECK(run_command(zmpctl_bin() + " view " + (dir / "sw").string() + " " + (dir / "sw").string() + " --out " +
                          (dir / "two.html").string(),
                      &out) == 2);
    CHECK(c_str_contains(out, "a sweep is shown alone"));
    CHECK(!fs::exists(dir / "two.html"));

    // results.csv without the columns of a sweep's results.
    fs::copy(dir / "sw", dir / "cut", fs::copy_options::recursive);
    std::ofstream(dir / "cut" / "results.csv") << "a,b,c\n1,2,3\n";
    fs::remove(dir / "cut" / "view.html");
    CHECK(run_command(zmpctl_bin() + " view " + (dir / "cut").string(), &out) == 2);
    CHECK(c_str_contains(out, (dir / "cut" / "results.csv").string() + ": /: no column run_id"));
    CHECK(c_str_contains(out, "run the sweep again"));
    CHECK(!fs::exists(dir / "cut" / "view.html"));

    // sweep.json cut short.
    fs::copy(dir / "sw", dir / "trunc", fs::copy_options::recursive);
    std::ofstream(dir / "trunc" / "sweep.json") << "{\"spec_file\": \"x\", ";
    fs::remove(dir / "trunc" / "view.html");
    CHECK(run_command(zmpctl_bin() + " view " + (dir / "trunc").string(), &out) == 2);
    CHECK(c_str_contains(out, (dir / "trunc" / "sweep.json").string() + ": /: not valid JSON"));
    CHECK(!fs::exists(dir / "trunc" / "view.html"));

    // sweep.json that is JSON but not an object: exit 2 naming it.
    std::ofstream(dir / "trunc" / "sweep.json") << "[1, 2]";
    CHECK(run_command(zmpctl_bin() + " view " + (dir / "trunc").string(), &out) == 2);
    CHECK(c_str_contains(out, (dir / "trunc" / "sweep.json").string() + ": /: not the sweep.json of zmpctl sweep"));
    CHECK(!c_str_contains(out, "json.exception"));

    // A hand-edited sweep.json whose fields have other types than the sweep writes: the page is
    // written from what there is (results.csv's rows), never a raw library error.
    for (const char* edited : {R"({"resolved": 5, "spec": "x", "totals": 2, "interrupted": "no"})",
                               R"({"spec_file": 3, "spec": {"description": 4, "metrics": 5},
                                   "resolved": {"scenario": 1, "backends": "ode", "grid": 3, "samples": "many",
                                                "value_columns": [7, "environment.slope_rad"]},
                                   "analytic_boundary": [1]})"}) {
      std::ofstream(dir / "trunc" / "sweep.json") << edited;
      INFO(edited);
      CHECK(run_command(zmpctl_bin() + " view " + (dir / "trunc").string(), &out) == 0);
      CHECK(!c_str_contains(out, "json.exception"));
      CHECK(fs::exists(dir / "trunc" / "view.html"));
      fs::remove(dir / "trunc" / "view.html");
    }
  }
}
