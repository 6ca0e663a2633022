// compare library, triangulation over three engines: hand-made logs in which the outlier is
// built in (an offset switched on at a known time), so the expected verdicts and times are known
// before the code runs. Floor band only (no self-checks): cop floor 1e-4 m, phi floor 1e-4 rad.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "zmpctl/compare/compare.hpp"

using namespace zmpctl;
using namespace zmpctl::compare;

namespace {

/// A log on a 0.1 s grid over 0..10 s: cop = 0.02 sin t + (t >= t_cop ? cop_offset : 0),
/// phi = 0.1 t + (t >= t_phi ? phi_offset : 0).
LogTable make_log(double t_cop, double cop_offset, double t_phi, double phi_offset) {
  std::string csv = "t,phase,support,cop,phi\n";
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.1 * i;
    char row[160];
    std::snprintf(row, sizeof row, "%.1f,stand,double,%.12g,%.12g\n", t,
                  0.02 * std::sin(t) + (t >= t_cop - 1e-9 ? cop_offset : 0.0),
                  0.1 * t + (t >= t_phi - 1e-9 ? phi_offset : 0.0));
    csv += row;
  }
  return LogTable::parse_csv(csv, "made.csv");
}

RunData run(const std::string& name, LogTable log) {
  RunData r;
  r.backend = name;
  r.log = std::move(log);
  r.summary = nlohmann::json::object();
  return r;
}

const Triangulation& find(const Comparison& c, const std::string& signal) {
  for (const auto& t : c.triangulations)
    if (t.signal == signal) return t;
  FAIL("no triangulation for " << signal);
  static Triangulation none;
  return none;
}

}  // namespace

TEST_CASE("compare: triangulation names the outlier and from when; all three differ when every pair splits") {
  // cop: c is 1 mm off from t = 5.0 s (10 x the floor); a and b identical -> outlier c from 5.0.
  // phi: a +1e-3 rad from 3.0 s, c -1e-3 rad from 7.0 s: a-b splits at 3.0, a-c at 3.0
  //      (|a - c| = 1e-3 from 3.0), b-c at 7.0 -> all three differ from 3.0.
  const std::vector<RunData> runs = {run("a", make_log(99, 0, 3.0, 1e-3)), run("b", make_log(99, 0, 99, 0)),
                                     run("c", make_log(5.0, 1e-3, 7.0, -1e-3))};
  const Comparison c = analyse(runs, nullptr, Options{});
  REQUIRE(c.triangulations.size() == 2);
  const Triangulation& cop = find(c, "cop");
  CHECK(cop.verdict == "outlier");
  CHECK(cop.outlier == "c");
  CHECK(cop.from_t_s == doctest::Approx(5.0));
  CHECK(cop.engines.size() == 3);
  const Triangulation& phi = find(c, "phi");
  CHECK(phi.verdict == "all differ");
  CHECK(phi.outlier.empty());
  CHECK(phi.from_t_s == doctest::Approx(3.0));
  // The report names them.
  const std::string md = report_markdown(c, runs, ReportContext{});
  CHECK(md.find("| cop | **outlier: c** | 5.000 s |") != std::string::npos);
  CHECK(md.find("| phi | **all three differ** | 3.000 s |") != std::string::npos);
  const nlohmann::json j = to_json(c, runs, ReportContext{});
  REQUIRE(j["triangulation"].size() == 2);
  CHECK(j["triangulation"][0]["outlier"] == "c");
}

TEST_CASE("compare: triangulation with an engine between the others, and with all in agreement") {
  // cop: b +6e-5 m, c +1.2e-4 m from t = 0: a-b and b-c within the 1e-4 floor, a-c outside
  // -> no single outlier (inconclusive), from 0. phi: all identical -> agree.
  const std::vector<RunData> runs = {run("a", make_log(99, 0, 99, 0)), run("b", make_log(0.0, 6e-5, 99, 0)),
                                     run("c", make_log(0.0, 1.2e-4, 99, 0))};
  const Comparison c = analyse(runs, nullptr, Options{});
  const Triangulation& cop = find(c, "cop");
  CHECK(cop.verdict == "inconclusive");
  CHECK(cop.from_t_s == doctest::Approx(0.0));
  CHECK(cop.detail.find("a vs c") != std::string::npos);
  const Triangulation& phi = find(c, "phi");
  CHECK(phi.verdict == "agree");
  CHECK(std::isnan(phi.from_t_s));
}

TEST_CASE("compare: no triangulation with two engines") {
  const std::vector<RunData> runs = {run("a", make_log(99, 0, 99, 0)), run("b", make_log(5.0, 1e-3, 99, 0))};
  const Comparison c = analyse(runs, nullptr, Options{});
  CHECK(c.triangulations.empty());
  // The pair's difference series is kept for the figures: A - B = -1 mm from 5.0 s, band = floor.
  REQUIRE(!c.pairs.empty());
  const PairResult& p = c.pairs.front();
  REQUIRE(p.signal == "cop");
  REQUIRE(p.t_s.size() == 101);
  CHECK(p.diff[49] == doctest::Approx(0.0));
  CHECK(p.diff[50] == doctest::Approx(-1e-3));
  CHECK(p.band_value[50] == doctest::Approx(1e-4));
}
