// compare library: mapping an external reference (tests/data/reference/ds_timeseries_*.csv) onto log
// signals, and analyse() over hand-made runs with a reference.
#include <doctest/doctest.h>

#include "test_support.hpp"
#include "zmpctl/compare/compare.hpp"

using namespace zmpctl;
using namespace zmpctl::compare;

namespace {

const RobotModel& biped() {
  static const RobotModel m = RobotModel::from_file(test::source_path("configs/robots/biped5_xf07.json").string());
  return m;
}

std::string signal_of(const std::vector<ReferenceColumn>& cols, const std::string& column) {
  for (const auto& c : cols)
    if (c.column == column) return c.signal;
  return "<absent>";
}

}  // namespace

TEST_CASE("compare: the reference tool's columns map to the 5-link robot's joints and cells") {
  const std::vector<std::string> header = {"t",     "phi",   "P",     "tauf",  "thRA", "thRH", "thLH", "thLA",
                                           "tauRA", "tauRH", "tauLH", "tauLA", "FRO",  "FRI",  "FLI",  "FLO"};
  const auto cols = map_reference(header, "", biped(), "ds.csv");
  CHECK(signal_of(cols, "P") == "cop");
  CHECK(signal_of(cols, "phi") == "phi");
  CHECK(signal_of(cols, "thRA") == "q.right_ankle");
  CHECK(signal_of(cols, "thRH") == "q.right_hip");
  CHECK(signal_of(cols, "thLH") == "q.left_hip");
  CHECK(signal_of(cols, "thLA") == "q.left_ankle");
  CHECK(signal_of(cols, "tauLH") == "tau.left_hip");
  CHECK(signal_of(cols, "FRO") == "f.right_outer");
  CHECK(signal_of(cols, "FRI") == "f.right_inner");
  CHECK(signal_of(cols, "FLI") == "f.left_inner");
  CHECK(signal_of(cols, "FLO") == "f.left_outer");
  CHECK(signal_of(cols, "tauf") == "");  // not logged: ignored, with the reason
  // The header above is the one of the reference tool's time series (tools/reference/weight_shift.py);
  // the committed file must exist and carry it.
  const std::filesystem::path real = test::source_path("tests/data/reference/ds_timeseries_D1.csv");
  REQUIRE(std::filesystem::exists(real));
  CHECK(LogTable::read_csv(real).names() == header);
}

TEST_CASE("compare: unknown reference columns and bad map entries are errors naming the file, column and fix") {
  const std::vector<std::string> header = {"t", "P", "xyz"};
  CHECK_THROWS_WITH(map_reference(header, "", biped(), "ref.csv"),
                    doctest::Contains("ref.csv: column xyz: unknown column"));
  CHECK_THROWS_WITH(map_reference(header, "", biped(), "ref.csv"), doctest::Contains("--reference-map"));
  // Explicitly ignored, or mapped, it is fine.
  CHECK(signal_of(map_reference(header, "xyz=-", biped(), "ref.csv"), "xyz") == "");
  CHECK(signal_of(map_reference(header, "xyz=com_x", biped(), "ref.csv"), "xyz") == "com_x");
  CHECK_THROWS_WITH(map_reference(header, "xyz=q.right_ankel", biped(), "ref.csv"),
                    doctest::Contains("did you mean \"q.right_ankle\"?"));
  CHECK_THROWS_WITH(map_reference(header, "nope=cop", biped(), "ref.csv"),
                    doctest::Contains("ref.csv: column nope: --reference-map names a column the file does not have"));
  CHECK_THROWS_WITH(map_reference(header, "xyz", biped(), "ref.csv"), doctest::Contains("malformed entry"));
  CHECK_THROWS_WITH(map_reference({"time", "P"}, "", biped(), "ref.csv"), doctest::Contains("no time column"));
  CHECK_THROWS_WITH(map_reference({"t", "P", "cop"}, "", biped(), "ref.csv"), doctest::Contains("maps to cop"));
  // The single-link robot has no right ankle: thRA cannot be resolved.
  const RobotModel single = RobotModel::from_file(test::source_path("configs/robots/single_link_l010.json").string());
  CHECK_THROWS_WITH(
      map_reference({"t", "thRA"}, "", single, "ref.csv"),
      doctest::Contains("a docs/model.md §3.3 name that robot \"single_link_l010\" has no joint or cell for"));
}

TEST_CASE("compare: analyse() judges each pair against the engines' self-checks; the reference adds a column") {
  // Two backends, 0.1 s grid. q.j: A = t, B = t + 0.001 (offset 1 mrad); A's run at h/2 differs by
  // 0.0005 at t = 0.1 on, so band(A vs B) = max(1e-4, 4·0.0005) = 2 mrad from t = 0.1 and 1e-4 at t = 0.
  // |A − B| = 1 mrad: outside only at t = 0 → disagree, first exit 0.
  // The reference (every 0.2 s, q.j = t) is sparser and sets the stamps 0, 0.2, 0.4:
  // A − ref = 0 → agree; B − ref = 1 mrad, B has no self-check (realtime) → floor only → disagree at 0.
  RunData a, b;
  a.backend = "ode";
  a.log = LogTable::parse_csv(
      "t,support,q.j\n0,double,0\n0.1,double,0.1\n0.2,right,0.2\n0.3,right,0.3\n0.4,right,0.4\n", "a");
  a.half_log = LogTable::parse_csv("t,q.j\n0,0\n0.1,0.1005\n0.2,0.2005\n0.3,0.3005\n0.4,0.4005\n", "ah");
  a.summary = nlohmann::json::parse(R"({"phases": [{"phase": "p", "t_s": 0}]})");
  b.backend = "robot";
  b.realtime = true;
  b.log = LogTable::parse_csv(
      "t,support,q.j\n0,double,0.001\n0.1,double,0.101\n0.2,double,0.201\n0.3,right,0.301\n0.4,right,0.401\n", "b");
  b.summary = nlohmann::json::parse(R"({"phases": [{"phase": "p", "t_s": 0}]})");
  Reference ref;
  ref.file = "ref.csv";
  ref.table = LogTable::parse_csv("t,thing\n0,0\n0.2,0.2\n0.4,0.4\n", "ref.csv");
  ref.columns = {{"thing", "q.j", "test"}};
  Options opt;
  opt.fail_above = 0.01;  // nrms(A vs B) = 0.001 / 0.4 = 0.0025; nrms(B vs ref) = 0.001/0.4 = 0.0025
  const Comparison c = analyse({a, b}, &ref, opt);
  REQUIRE(c.signals == std::vector<std::string>{"q.j"});
  REQUIRE(c.pairs.size() == 3);
  CHECK(c.pairs[0].a == "ode");
  CHECK(c.pairs[0].b == "robot");
  CHECK(c.pairs[0].stats.rms == doctest::Approx(0.001).epsilon(1e-6));
  CHECK(c.pairs[0].stats.nrms == doctest::Approx(0.0025).epsilon(1e-6));
  CHECK(c.pairs[0].band.outside == 1);
  CHECK(c.pairs[0].band.first_exit_t_s == doctest::Approx(0.0));
  CHECK(c.pairs[0].band.band_at_end == doctest::Approx(0.002).epsilon(1e-6));
  CHECK(c.pairs[1].b == "reference");
  CHECK(c.pairs[1].stats.compared == 3);
  CHECK(c.pairs[1].stats.rms == doctest::Approx(0.0).scale(1.0));
  CHECK(c.pairs[1].band.agree());
  CHECK(c.pairs[2].a == "robot");
  CHECK_FALSE(c.pairs[2].band.agree());
  CHECK(c.above.empty());
  REQUIRE(c.self.size() == 1);
  CHECK(c.self[0].stats.max_abs == doctest::Approx(0.0005).epsilon(1e-6));
  CHECK(c.self[0].stats.rms == doctest::Approx(std::sqrt(4 * 0.0005 * 0.0005 / 5)).epsilon(1e-6));
  // The robot's supports switch at 0.3 s, ode's at 0.2 s: spread 0.1 s.
  REQUIRE(c.supports.size() == 2);
  CHECK(c.supports[1].spread_s == doctest::Approx(0.1));
  CHECK(c.notes.size() == 1);  // the robot has no self-check
  opt.fail_above = 0.002;
  CHECK(analyse({a, b}, &ref, opt).above.size() == 2);
  // The report and the JSON carry the verdicts.
  const std::string md = report_markdown(c, {a, b}, ReportContext{});
  CHECK(md.find("| q.j | **disagree** @ 0.000 s | agree | **disagree** @ 0.000 s |") != std::string::npos);
  const auto j = to_json(c, {a, b}, ReportContext{});
  CHECK(j["pairs"][1]["verdict"] == "agree");
  CHECK(j["self_consistency"][0]["backend"] == "ode");
}
