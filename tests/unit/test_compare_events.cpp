// compare library: phase and support switches side by side, and the model check.
#include <doctest/doctest.h>

#include "zmpctl/compare/compare.hpp"

using namespace zmpctl;
using namespace zmpctl::compare;

TEST_CASE("compare: phase switches of two runs aligned by name, with the time spread of each") {
  const auto a = nlohmann::json::parse(R"({"phases": [{"phase": "shift", "t_s": 0.0}, {"phase": "lift", "t_s": 1.0},
                                                     {"phase": "land", "t_s": 1.5}]})");
  const auto b = nlohmann::json::parse(R"({"phases": [{"phase": "shift", "t_s": 0.0}, {"phase": "lift", "t_s": 1.02},
                                                     {"phase": "fall", "t_s": 1.6}, {"phase": "end", "t_s": 2.0}]})");
  const auto rows = align_events({phase_events(a), phase_events(b)});
  // shift and lift pair up; land (A only), fall and end (B only) get rows of their own, in time order.
  REQUIRE(rows.size() == 5);
  CHECK(rows[0].same);
  CHECK(rows[0].spread_s == doctest::Approx(0.0));
  CHECK(rows[1].same);
  CHECK(rows[1].spread_s == doctest::Approx(0.02));  // 1.02 − 1.0
  CHECK_FALSE(rows[2].same);
  CHECK(rows[2].cells[0]->name == "land");
  CHECK_FALSE(rows[2].cells[1].has_value());
  CHECK(rows[3].cells[1]->name == "fall");
  CHECK_FALSE(rows[3].cells[0].has_value());
  CHECK(rows[4].cells[1]->name == "end");
}

TEST_CASE("compare: one extra brief support in one run does not shift the later rows") {
  // Supports of three runs; B has a 20 ms "left" blip inside its second double support (a foot
  // bouncing at touchdown). By position, every row after the blip would pair double with left
  // and right with double; by name the blip gets its own row and the rest line up.
  const std::vector<Event> a = {{0.0, "double"}, {1.0, "right"}, {2.0, "double"}, {3.0, "left"}, {4.0, "double"}};
  const std::vector<Event> b = {{0.0, "double"},  {1.01, "right"}, {2.01, "double"}, {2.05, "left"},
                                {2.07, "double"}, {3.02, "left"},  {4.02, "double"}};
  const std::vector<Event> c = {{0.0, "double"}, {0.99, "right"}, {1.99, "double"}, {2.98, "left"}, {3.99, "double"}};
  const auto rows = align_events({a, b, c});
  REQUIRE(rows.size() == 7);
  const char* names[] = {"double", "right", "double", "left", "double", "left", "double"};
  const bool all[] = {true, true, true, false, false, true, true};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    CAPTURE(i);
    REQUIRE(rows[i].cells.size() == 3);
    CHECK(rows[i].same == all[i]);
    for (const auto& cell : rows[i].cells)
      if (cell) CHECK(cell->name == names[i]);
  }
  // The blip rows hold only B's events; the last row pairs 4.0, 4.02, 3.99.
  CHECK(rows[3].cells[1]->t_s == doctest::Approx(2.05));
  CHECK(rows[4].cells[1]->t_s == doctest::Approx(2.07));
  CHECK(rows[6].spread_s == doctest::Approx(0.03));
  CHECK(rows[2].cells[1]->t_s == doctest::Approx(2.01));  // B's double at 2.01 pairs with A's 2.0, not 2.07
}

TEST_CASE("compare: support switches read from the log's support column") {
  const LogTable log = LogTable::parse_csv(
      "t,support,cop\n0,none,nan\n0.1,double,0\n0.2,double,0\n0.3,right,0.01\n0.4,right,0.01\n0.5,double,0\n", "l.csv");
  const auto e = support_events(log);
  REQUIRE(e.size() == 4);
  CHECK(e[0].name == "none");
  CHECK(e[1].name == "double");
  CHECK(e[1].t_s == doctest::Approx(0.1));
  CHECK(e[2].name == "right");
  CHECK(e[2].t_s == doctest::Approx(0.3));
  CHECK(e[3].t_s == doctest::Approx(0.5));
}

TEST_CASE("compare: models that differ beyond 1e-9 are listed quantity by quantity") {
  const auto a = nlohmann::json::parse(R"({"total_mass_kg": 2.55, "com_m": [0.01, 0.2],
      "links": [{"name": "foot", "mass_kg": 0.05, "inertia_kgm2": 1e-4, "com_m": [0, 0]},
                {"name": "body", "mass_kg": 2.5, "inertia_kgm2": 0.0333, "com_m": [0.01, 0.2]}],
      "contact_points": [{"name": "toe", "position_m": [0.1, 0]}, {"name": "heel", "position_m": [-0.1, 0]}]})");
  CHECK(compare_models(a, a, 1e-9).empty());
  auto b = a;
  b["links"][1]["mass_kg"] = 2.5 + 5e-10;  // within 1e-9: not a difference
  CHECK(compare_models(a, b, 1e-9).empty());
  b["total_mass_kg"] = 2.5755;  // 1 % heavier
  b["links"][1]["mass_kg"] = 2.525;
  b["contact_points"][0]["position_m"] = {0.101, 0.0};
  b["links"].push_back({{"name", "tail"}, {"mass_kg", 0.1}, {"inertia_kgm2", 1e-4}, {"com_m", {0, 0}}});
  const auto d = compare_models(a, b, 1e-9);
  REQUIRE(d.size() == 4);
  CHECK(d[0].quantity == "total_mass_kg");
  CHECK(d[0].diff == doctest::Approx(0.0255));
  CHECK(d[1].quantity == "links[body].mass_kg");
  CHECK(d[1].a == doctest::Approx(2.5));
  CHECK(d[1].b == doctest::Approx(2.525));
  CHECK(d[2].quantity == "links[tail]");
  CHECK(d[2].note == "missing in A");
  CHECK(d[3].quantity == "contact_points[toe].position_m.x");
  CHECK(d[3].diff == doctest::Approx(0.001));
  const std::string table = model_difference_table("ode", "simbody", d);
  CHECK(table.find("| quantity | ode | simbody | difference (simbody − ode) |") != std::string::npos);
  CHECK(table.find("| links[tail] | — | — | missing in ode |") != std::string::npos);
}
