// The analytic stability boundary a sweep reports (sweep.json "analytic_boundary", report.md, the
// fall heatmap's gnuplot script) against the closed form of docs/model.md 1.3 computed here from the
// robot file's numbers (balance_closed_form.hpp): for balance_slope_gain.json's plant on every one of
// its slopes, and for plants that are not shipped (a heavier body with other K_d, K_f; a K_d axis).
// The runs are cut to 0.2 s: the boundary comes from the analysis of each row's scenario, not from
// the runs (their outcomes only fill the "simulated" columns).
#include <doctest/doctest.h>

#include "balance_closed_form.hpp"
#include "sweep_test_helpers.hpp"

namespace {

namespace fs = std::filesystem;
using namespace zmpctl::test::sweep;
using zmpctl::test::run_command;
using zmpctl::test::temp_dir;
using zmpctl::test::closed_form::single_link;

nlohmann::json shipped_spec() {
  std::ifstream in(zmpctl::test::source_path("configs/sweeps/balance_slope_gain.json"));
  nlohmann::json s = nlohmann::json::parse(in);
  s["scenario"] = scenario("balance.json");
  return s;
}

nlohmann::json sweep_json(const fs::path& spec, const fs::path& out, std::string* output) {
  const int rc = run_command(zmpctl_bin() + " sweep " + spec.string() + " --jobs 2 --out " + out.string(), output);
  INFO(*output);
  REQUIRE(rc == 0);
  return nlohmann::json::parse(read_file(out / "sweep.json"));
}

}  // namespace

TEST_SUITE("sweep") {
  TEST_CASE(
      "sweep boundary: balance_slope_gain's analytic K_p boundary is K_d l A L / (K_d l - K_f I) = 5.133 on "
      "every slope") {
    const auto dir = temp_dir("sweep-boundary-shipped");
    nlohmann::json s = shipped_spec();
    // The shipped grid's nine slopes, K_p on both sides of the boundary, 0.2 s runs.
    s["set"]["run.duration_s"] = 0.2;
    s["grid"]["phases.balance.laws.ankle.params.kp"] = {4.0, 6.0};
    const auto spec = write_spec(dir, s);
    std::string output;
    const nlohmann::json sj = sweep_json(spec, dir / "out", &output);

    const auto plant = single_link("single_link_l010.json");
    const double kd = 30.0, kf = 1.0;  // balance.json's ankle law, not swept
    const double expected = plant.kp_boundary(kd, kf);
    CHECK(expected == doctest::Approx(5.133).epsilon(1e-3));  // the number docs/sweep.md and docs/model.md give
    const nlohmann::json& b = sj["analytic_boundary"];
    REQUIRE(b.is_object());
    CHECK(b["gain"] == "kp");
    CHECK(b["stable"] == "above");
    CHECK(b["other_key"] == "environment.slope_rad");
    REQUIRE(b["rows"].size() == 9);
    for (std::size_t k = 0; k < 9; ++k) {
      const auto& r = b["rows"][k];
      CAPTURE(r.dump());
      CHECK(r["other"].get<double>() == doctest::Approx(-0.4 + 0.1 * static_cast<double>(k)).epsilon(1e-12));
      REQUIRE(r["analytic"].is_number());
      CHECK(r["analytic"].get<double>() == doctest::Approx(expected).epsilon(1e-5));  // central differences: ~3e-6
      CHECK(r["plant"]["inertia_kgm2"].get<double>() == doctest::Approx(plant.inertia).epsilon(1e-6));
      CHECK(r["plant"]["al_nm"].get<double>() == doctest::Approx(plant.al).epsilon(1e-5));
      CHECK(r["plant"]["half_length_m"].get<double>() == doctest::Approx(plant.l).epsilon(1e-9));
      // The simulated side: two runs per row (K_p 4 and 6) on ODE, counted against the limit.
      REQUIRE(r["simulated"].contains("ode"));
      CHECK(r["simulated"]["ode"]["runs"] == 2);
      // A 0.2 s run falls nowhere; K_p = 4 < 5.133 is unstable yet stands: "stands where unstable".
      CHECK(r["simulated"]["ode"]["stands_where_unstable"] == 1);
      CHECK(r["simulated"]["ode"]["falls_where_stable"] == 0);
      CHECK(r["simulated"]["ode"]["simulated"].get<double>() == 4.0);
    }
    // report.md: one "analytic vs simulated" row per slope with the boundary to 4 digits.
    const std::string md = read_file(dir / "out" / "report.md");
    CHECK(c_str_contains(md, "## Analytic vs simulated boundary"));
    CHECK(c_str_contains(md, "| -0.4 | 0.1333 | 4.905 | 0.1 | 5.133 | above | ode | 4 | 0 | 1 |"));
    CHECK(c_str_contains(md, "| 0.4 | 0.1333 | 4.905 | 0.1 | 5.133 | above | ode | 4 | 0 | 1 |"));
    // The fall heatmap draws it: the boundary's data (slope, K_p) and its plot command.
    if (fs::exists(dir / "out" / "figures" / "figures.gp")) {
      const std::string gp = read_file(dir / "out" / "figures" / "figures.gp");
      CHECK(c_str_contains(gp, "boundary using 1:2 with linespoints"));
      std::ifstream bcsv(dir / "out" / "figures" / "boundary.csv");
      std::string line;
      std::size_t n = 0;
      while (std::getline(bcsv, line)) {
        const auto c = cells(line);
        REQUIRE(c.size() == 2);
        CHECK(std::stod(c[1]) == doctest::Approx(expected).epsilon(1e-5));
        ++n;
      }
      CHECK(n == 9);
      CHECK(fs::exists(dir / "out" / "figures" / "heatmap_fell_ode.png"));
    }
    // report.html: the sweep page of zmpctl view, written through the same code.
    CHECK(fs::exists(dir / "out" / "report.html"));
  }

  TEST_CASE(
      "sweep boundary: a plant not shipped (body 4 kg, K_d = 10, K_f = 2) against its own closed form; a K_d "
      "axis against K_f I K_p / (l (K_p - A L))") {
    const auto dir = temp_dir("sweep-boundary-other");
    const double mass = 4.0, kd = 10.0, kf = 2.0;
    const auto plant = single_link("single_link_l010.json", mass);
    const double kp_star = plant.kp_boundary(kd, kf);
    REQUIRE(kp_star > plant.al);  // (7) binds, not (5)
    CHECK(kp_star == doctest::Approx(12.796).epsilon(1e-3));
    nlohmann::json s = {
        {"scenario", scenario("balance.json")},
        {"backends", {"ode"}},
        {"set",
         {{"run.duration_s", 0.2},
          {"robot.links.1.mass_kg", mass},
          {"phases.balance.laws.ankle.params.kd", kd},
          {"phases.balance.laws.ankle.params.kf", kf},
          {"phases.balance.laws.ankle.params.allow_unstable", true}}},
        {"grid", {{"phases.balance.laws.ankle.params.kp", {10.0, 16.0}}, {"environment.slope_rad", {0.0, 0.2}}}}};
    std::string output;
    const nlohmann::json sj = sweep_json(write_spec(dir, s, "kp.json"), dir / "kp", &output);
    const nlohmann::json& b = sj["analytic_boundary"];
    REQUIRE(b.is_object());
    CHECK(sj["resolved"]["value_columns"][b["gain_axis"].get<std::size_t>()] == "phases.balance.laws.ankle.params.kp");
    REQUIRE(b["rows"].size() == 2);
    for (const auto& r : b["rows"]) {
      CAPTURE(r.dump());
      CHECK(r["analytic"].get<double>() == doctest::Approx(kp_star).epsilon(1e-5));
      CHECK(r["gains"]["kd"].get<double>() == kd);
      CHECK(r["gains"]["kf"].get<double>() == kf);
    }

    // K_d swept (K_p = 10 > A L = 7.848 fixed): stable above K_f I K_p / (l (K_p - A L)) = 17.97.
    const double kp = 10.0, kd_star = plant.kd_boundary(kp, kf);
    s["set"].erase("phases.balance.laws.ankle.params.kd");
    s["set"]["phases.balance.laws.ankle.params.kp"] = kp;
    s["grid"] = {{"environment.slope_rad", {0.1}}, {"phases.balance.laws.ankle.params.kd", {10.0, 40.0}}};
    const nlohmann::json sk = sweep_json(write_spec(dir, s, "kd.json"), dir / "kd", &output);
    const nlohmann::json& bk = sk["analytic_boundary"];
    REQUIRE(bk.is_object());
    CHECK(bk["gain"] == "kd");
    CHECK(bk["stable"] == "above");
    REQUIRE(bk["rows"].size() == 1);
    CHECK(bk["rows"][0]["analytic"].get<double>() == doctest::Approx(kd_star).epsilon(1e-5));
    CHECK(kd_star == doctest::Approx(17.97).epsilon(1e-3));
  }

  TEST_CASE("sweep boundary: a grid without a cop_balance gain axis has none (null in sweep.json, no report section)") {
    const auto dir = temp_dir("sweep-boundary-none");
    nlohmann::json s = {{"scenario", scenario("balance.json")},
                        {"backends", {"ode"}},
                        {"set", {{"run.duration_s", 0.1}}},
                        {"grid", {{"environment.slope_rad", {0.0, 0.1}}, {"environment.friction", {0.8, 1.0}}}}};
    std::string output;
    const nlohmann::json sj = sweep_json(write_spec(dir, s), dir / "out", &output);
    CHECK(sj["analytic_boundary"].is_null());
    CHECK(!c_str_contains(read_file(dir / "out" / "report.md"), "Analytic vs simulated"));
  }
}
