// The expansion of a sweep spec (core/sweep/expand.hpp), in-process: grid counts, order and
// from/to/n endpoints; random draws against the closed-form mean and variance of each
// distribution; relative ("scale") perturbations of every link mass against the robot file;
// draws that depend on (seed, point) only.
#include <doctest/doctest.h>

#include <cmath>
#include <set>

#include "sweep_test_helpers.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/sweep/expand.hpp"

namespace {

namespace fs = std::filesystem;
using namespace zmpctl::sweep;
using zmpctl::test::sweep::write_spec;

Plan plan_of(const nlohmann::json& spec_json, const std::string& name) {
  const auto dir = zmpctl::test::temp_dir(name);
  const auto p = write_spec(dir, spec_json);
  const Spec spec = load_spec(p.string(), {});
  return expand(spec, scenario_document(spec.scenario));
}

nlohmann::json base_spec() {
  return {{"scenario", zmpctl::test::sweep::scenario("balance.json")}, {"backends", {"ode", "simbody"}}};
}

}  // namespace

TEST_SUITE("sweep") {
  TEST_CASE("grid: the Cartesian product, last axis fastest, from/to/n with exact endpoints, once per backend") {
    auto s = base_spec();
    s["grid"] = {{"environment.slope_rad", {{"from", -0.4}, {"to", 0.4}, {"n", 5}}},
                 {"phases.balance.laws.ankle.params.kp", {100, 500, 900}}};
    const Plan plan = plan_of(s, "sweep-grid");
    REQUIRE(plan.runs.size() == 5 * 3 * 2);
    REQUIRE(plan.value_columns ==
            std::vector<std::string>{"environment.slope_rad", "phases.balance.laws.ankle.params.kp"});
    // Endpoints exactly as written, interior points evenly spaced: -0.4, -0.2, 0, 0.2, 0.4.
    const double expected[] = {-0.4, -0.2, 0.0, 0.2, 0.4};
    for (std::size_t i = 0; i < 5; ++i) {
      const RunPoint& r = plan.runs[i * 3 * 2];  // first kp, first backend
      CHECK(r.values[0].get<double>() == doctest::Approx(expected[i]).epsilon(1e-15));
    }
    CHECK(plan.runs.front().values[0].get<double>() == -0.4);
    CHECK(plan.runs.back().values[0].get<double>() == 0.4);
    // Order: point (slope, kp) then backend; kp varies fastest.
    CHECK(plan.runs[0].backend == "ode");
    CHECK(plan.runs[1].backend == "simbody");
    CHECK(plan.runs[0].values == plan.runs[1].values);
    CHECK(plan.runs[2].values[1] == 500);
    CHECK(plan.runs[6].values[1] == 100);
    // The --set arguments carry the values; every run id is distinct.
    CHECK(plan.runs[2].set.back() == "phases.balance.laws.ankle.params.kp=500");
    std::set<std::string> ids;
    for (const auto& r : plan.runs) ids.insert(r.id);
    CHECK(ids.size() == plan.runs.size());
  }

  TEST_CASE("grid: the axes in the order the spec file writes them, not sorted by key") {
    const auto dir = zmpctl::test::temp_dir("sweep-grid-order");
    const fs::path p = dir / "spec.json";
    zmpctl::test::write_text(p, R"({"scenario": ")" + zmpctl::test::sweep::scenario("balance.json") +
                                    R"(", "backends": ["ode"],
      "grid": {"run.duration_s": [0.5, 1.0], "phases.balance.laws.ankle.params.kp": [100, 500, 900],
               "environment.slope_rad": [-0.1, 0.1]}})");
    const Spec spec = load_spec(p.string(), {});
    const Plan plan = expand(spec, scenario_document(spec.scenario));
    REQUIRE(plan.runs.size() == 2 * 3 * 2);
    CHECK(plan.value_columns ==
          std::vector<std::string>{"run.duration_s", "phases.balance.laws.ankle.params.kp", "environment.slope_rad"});
    // The last written axis (the slope) varies fastest, the first (the duration) slowest.
    CHECK(plan.runs[0].values == std::vector<nlohmann::json>{0.5, 100, -0.1});
    CHECK(plan.runs[1].values == std::vector<nlohmann::json>{0.5, 100, 0.1});
    CHECK(plan.runs[2].values == std::vector<nlohmann::json>{0.5, 500, -0.1});
    CHECK(plan.runs[6].values == std::vector<nlohmann::json>{1.0, 100, -0.1});
  }

  TEST_CASE("grid: n = 1 gives the 'from' value; a single-value list is one point") {
    auto s = base_spec();
    s["backends"] = {"ode"};
    s["grid"] = {{"environment.slope_rad", {{"from", 0.1}, {"to", 0.3}, {"n", 1}}}, {"run.duration_s", {0.5}}};
    const Plan plan = plan_of(s, "sweep-grid1");
    REQUIRE(plan.runs.size() == 1);
    CHECK(plan.runs[0].values[0].get<double>() == 0.1);
  }

  TEST_CASE("random: uniform, normal and log-uniform draws match their closed-form mean and variance") {
    // 200000 draws: the sample mean is within 5 standard errors of the closed form, the sample
    // variance within 2 %. Closed forms: uniform (a+b)/2, (b-a)^2/12; normal m, s^2; log-uniform on
    // [a, b]: (b-a)/ln(b/a), (b^2-a^2)/(2 ln(b/a)) - mean^2.
    struct Case {
      Distribution d;
      double mean, var;
    };
    const double la = std::log(10.0 / 0.1);
    const double lu_mean = (10.0 - 0.1) / la;
    const Case cases[] = {
        {{Distribution::Kind::uniform, 0.9, 1.1}, 1.0, 0.04 / 12.0},
        {{Distribution::Kind::normal, 2.0, 0.5}, 2.0, 0.25},
        {{Distribution::Kind::log_uniform, 0.1, 10.0}, lu_mean, (100.0 - 0.01) / (2.0 * la) - lu_mean * lu_mean},
    };
    for (const auto& c : cases) {
      CAPTURE(static_cast<int>(c.d.kind));
      CHECK(c.d.mean() == doctest::Approx(c.mean).epsilon(1e-12));
      CHECK(c.d.variance() == doctest::Approx(c.var).epsilon(1e-12));
      Rng rng(12345);
      const int n = 200000;
      double sum = 0.0, sum2 = 0.0, lo = INFINITY, hi = -INFINITY;
      for (int i = 0; i < n; ++i) {
        const double x = draw(c.d, rng);
        sum += x;
        sum2 += x * x;
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
      const double mean = sum / n, var = sum2 / n - mean * mean;
      CHECK(std::abs(mean - c.mean) < 5.0 * std::sqrt(c.var / n));
      CHECK(var == doctest::Approx(c.var).epsilon(0.02));
      if (c.d.kind != Distribution::Kind::normal) {
        CHECK(lo >= c.d.a);
        CHECK(hi <= c.d.b);
      }
    }
  }

  TEST_CASE("random: 'scale' multiplies each link's own mass from the robot file, one draw per link") {
    auto s = base_spec();
    s["backends"] = {"ode"};
    s["scenario"] = zmpctl::test::sweep::scenario("stepping.json");
    s["seed"] = 7;
    s["random"] = {{"samples", 50},
                   {"params",
                    {{"robot.links.*.mass_kg", {{"uniform", {0.9, 1.1}}, {"scale", true}}},
                     {"environment.friction", {{"uniform", {0.4, 1.0}}}}}}};
    const Plan plan = plan_of(s, "sweep-scale");
    REQUIRE(plan.runs.size() == 50);
    // Keys in alphabetical order (a JSON object's); biped5_xf07.json: masses 0.02, 1.25, 2.5, 1.25, 0.02 kg.
    const std::vector<std::string> cols = {"environment.friction",  "robot.links.0.mass_kg", "robot.links.1.mass_kg",
                                           "robot.links.2.mass_kg", "robot.links.3.mass_kg", "robot.links.4.mass_kg"};
    REQUIRE(plan.value_columns == cols);
    const double base[] = {0.02, 1.25, 2.5, 1.25, 0.02};
    bool links_differ = false;
    for (const auto& r : plan.runs) {
      for (std::size_t k = 0; k < 5; ++k) {
        const double ratio = r.values[k + 1].get<double>() / base[k];
        CHECK(ratio >= 0.9);
        CHECK(ratio <= 1.1);
      }
      links_differ =
          links_differ || std::abs(r.values[2].get<double>() / 1.25 - r.values[4].get<double>() / 1.25) > 1e-6;
      CHECK(r.values[0].get<double>() >= 0.4);
      CHECK(r.values[0].get<double>() <= 1.0);
      // The robot file is inlined first, then each value set on it.
      REQUIRE(r.set.size() == 7);
      CHECK(r.set[0].rfind("robot={", 0) == 0);
      CHECK(r.set[1].rfind("environment.friction=", 0) == 0);
      CHECK(r.set[2].rfind("robot.links.0.mass_kg=", 0) == 0);
    }
    CHECK(links_differ);
  }

  TEST_CASE("random: the draws of a point depend on the seed and the point index only") {
    auto s = base_spec();
    s["backends"] = {"ode"};
    s["random"] = {{"samples", 20}, {"params", {{"environment.friction", {{"normal", {0.7, 0.1}}}}}}};
    s["seed"] = 3;
    const Plan a = plan_of(s, "sweep-seed-a");
    const Plan b = plan_of(s, "sweep-seed-b");
    s["seed"] = 4;
    const Plan c = plan_of(s, "sweep-seed-c");
    REQUIRE(a.runs.size() == 20);
    std::size_t same_as_c = 0;
    for (std::size_t i = 0; i < a.runs.size(); ++i) {
      CHECK(a.runs[i].values == b.runs[i].values);
      CHECK(a.runs[i].id == b.runs[i].id);
      same_as_c += a.runs[i].values == c.runs[i].values ? 1 : 0;
    }
    CHECK(same_as_c == 0);
    // A point's generator is a function of (seed, index): the same sequence wherever it is made.
    Rng r1 = point_rng(3, 17), r2 = point_rng(3, 17), r3 = point_rng(3, 18);
    const auto x1 = r1.next();
    CHECK(x1 == r2.next());
    CHECK(x1 != r3.next());
  }

  TEST_CASE("spec errors name the spec file and the JSON pointer, all at once, with did-you-mean") {
    const auto dir = zmpctl::test::temp_dir("sweep-spec-errors");
    auto s = base_spec();
    s["gird"] = nlohmann::json::object();
    s["backends"] = "ode";
    s["grid"] = {{"environment.slope_rad", nlohmann::json::array()}};
    s["random"] = {{"samples", 2.5}, {"params", {{"environment.friction", {{"uniform", {1.0, 0.4}}}}}}};
    s["limits"] = {{"wall_time_s", -1}};
    const auto p = write_spec(dir, s);
    try {
      (void)load_spec(p.string(), {});
      FAIL("no error");
    } catch (const zmpctl::ConfigError& e) {
      std::string all;
      for (const auto& i : e.issues()) all += i.format() + "\n";
      CAPTURE(all);
      CHECK(all.find(p.string() + ": /gird: unknown key") != std::string::npos);
      CHECK(all.find("did you mean \"grid\"") != std::string::npos);
      CHECK(all.find("/backends: wrong type") != std::string::npos);
      CHECK(all.find("/grid/environment.slope_rad: empty axis") != std::string::npos);
      CHECK(all.find("/random/samples: not an integer") != std::string::npos);
      CHECK(all.find("/random/params/environment.friction/uniform: out of range") != std::string::npos);
      CHECK(all.find("/limits/wall_time_s") != std::string::npos);
    }
  }

}  // TEST_SUITE
