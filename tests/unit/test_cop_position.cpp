// CoP positions relative to the feet (core/src/cop_position.hpp): stepping.json's weight-shift
// target and switch threshold resolve, at load time, to the closed form of the robot file's
// geometry (left ankle at +x_f: target x_f - 10 mm, threshold x_f - 15 mm; the mirrored phases
// the negatives), for x_f = 0.07, 0.10 and a robot written here (x_f = 0.085); bad forms are
// errors naming the field.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <optional>

#include "test_support.hpp"
#include "zmpctl/host/scenario.hpp"

using namespace zmpctl;
using nlohmann::json;

namespace {

const std::string kStepping = test::source_path("configs/scenarios/stepping.json").string();

json doc_of(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

/// The 5-link robot of docs/model.md 2.6 with ankle half-spacing @p xf (l_B = 0.07, L = 0.2,
/// l_f = 0.02), written from its geometry: legs tilted by asin((x_f - l_B)/L).
json biped5(double xf) {
  json r = doc_of(test::source_path("configs/robots/biped5_xf07.json").string());
  const double d = xf - 0.07, h = std::sqrt(0.04 - d * d), tilt = std::asin(d / 0.2);
  r["name"] = "biped5_test";
  for (auto& l : r["links"]) {
    const std::string n = l["name"];
    const double s = n.rfind("left", 0) == 0 ? 1.0 : -1.0;
    if (n == "body") l["com_m"] = {0.0, h};
    else if (n.find("leg") != std::string::npos) l["com_m"] = {s * (xf + 0.07) / 2, h / 2};
    else l["com_m"] = {s * xf, 0.0};
  }
  for (auto& j : r["joints"]) {
    const std::string n = j["name"];
    const double s = n.rfind("left", 0) == 0 ? 1.0 : -1.0;
    if (n.find("ankle") != std::string::npos) {
      j["anchor_m"] = {s * xf, 0.0};
      j["angle_offset_rad"] = tilt;
    } else {
      j["anchor_m"] = {s * 0.07, h};
      j["angle_offset_rad"] = M_PI / 2 + tilt;
    }
  }
  for (auto& c : r["load_cells"]) {
    const std::string n = c["name"];
    const double s = n.rfind("left", 0) == 0 ? 1.0 : -1.0;
    c["position_m"] = {s * (xf + (n.find("outer") != std::string::npos ? 0.02 : -0.02)), 0.0};
  }
  return r;
}

/// x_f of a robot document: its left ankle's anchor.
double xf_of(const json& robot) {
  for (const auto& j : robot["joints"])
    if (j["name"] == "left_ankle") return j["anchor_m"][0].get<double>();
  FAIL("no left_ankle");
  return 0.0;
}

struct Resolved {
  double target_left, threshold_left, target_right, threshold_right, settle;
};

Resolved resolve(json doc) {
  const Scenario s = load_scenario_json(std::move(doc), kStepping);
  auto target = [&](const std::string& phase) {
    return s.phase(phase)->laws.at(0).references.at(0).interpolator->params["segments"][0]["to"].get<double>();
  };
  auto threshold = [&](const std::string& phase, GuardSpec::Kind kind) {
    const GuardSpec& g = s.phase(phase)->exits.at(0).when;
    CHECK(g.kind == kind);
    return g.value;
  };
  return {target("shift_left"), threshold("shift_left", GuardSpec::Kind::above), target("shift_right"),
          threshold("shift_right", GuardSpec::Kind::below), target("settle")};
}

void check_closed_form(const Resolved& r, double xf) {
  CHECK(r.target_left == doctest::Approx(xf - 0.010).epsilon(1e-12));
  CHECK(r.threshold_left == doctest::Approx(xf - 0.015).epsilon(1e-12));
  CHECK(r.target_right == -r.target_left);
  CHECK(r.threshold_right == -r.threshold_left);
  CHECK(r.settle == 0.0);  // the override's plain number stays as written
}

std::vector<ConfigIssue> issues_of(json doc, const std::string& file = kStepping) {
  try {
    (void)load_scenario_json(std::move(doc), file);
  } catch (const ConfigError& e) {
    return e.issues();
  }
  return {};
}

/// A copy of the issue at @p pointer (none if absent).
std::optional<ConfigIssue> find(const std::vector<ConfigIssue>& issues, const std::string& pointer) {
  for (const auto& i : issues)
    if (i.pointer == pointer) return i;
  return std::nullopt;
}

const std::string kTo = "/phases/shift_left/laws/shift/references/cop/params/segments/0/to";

}  // namespace

TEST_CASE("stepping.json on biped5_xf07 resolves to exactly the numbers it was written with (60 and 55 mm)") {
  const Resolved r = resolve(doc_of(kStepping));
  // The very doubles of the literals 0.06 and 0.055: the log of the run is byte-identical.
  CHECK(r.target_left == 0.06);
  CHECK(r.threshold_left == 0.055);
  check_closed_form(r, xf_of(doc_of(test::source_path("configs/robots/biped5_xf07.json").string())));
}

TEST_CASE("stepping.json's CoP targets follow the feet: biped5_xf10, biped5_xf085 and x_f = 0.085 written here") {
  for (const char* robot : {"biped5_xf10.json", "biped5_xf085.json"}) {
    CAPTURE(robot);
    json d = doc_of(kStepping);
    d["robot"] = std::string("../robots/") + robot;
    check_closed_form(resolve(d), xf_of(doc_of(test::source_path(std::string("configs/robots/") + robot).string())));
  }
  json d = doc_of(kStepping);
  d["robot"] = biped5(0.085);
  check_closed_form(resolve(d), 0.085);
  // The shipped x_f = 0.085 file is that same geometry.
  const json shipped = doc_of(test::source_path("configs/robots/biped5_xf085.json").string());
  const json written = biped5(0.085);
  for (std::size_t i = 0; i < 4; ++i)
    CHECK(shipped["load_cells"][i]["position_m"][0].get<double>() ==
          doctest::Approx(written["load_cells"][i]["position_m"][0].get<double>()).epsilon(1e-12));
  CHECK(shipped["joints"][0]["angle_offset_rad"].get<double>() ==
        doctest::Approx(written["joints"][0]["angle_offset_rad"].get<double>()).epsilon(1e-11));
}

TEST_CASE("a fraction of the way from the midpoint to a foot's centre, a foot named by name or side") {
  json d = doc_of(kStepping);
  d["robot"] = "../robots/biped5_xf10.json";
  d["phases"]["shift_left"]["laws"]["shift"]["references"]["cop"]["params"]["segments"][0]["to"] = {
      {"foot", "left_foot"}, {"fraction", 0.8}};
  d["phases"]["shift_left"]["exits"][0]["when"]["above"] = {{"foot", "left"}, {"fraction", 0.75}};
  d["success"][2] = {{"signal", "cop"}, {"below", {{"foot", "right"}, {"offset_m", 0.12}}}};
  d["initial"]["cop_m"] = {{"foot", "right"}, {"fraction", 0.1}};
  const Scenario s = load_scenario_json(d, kStepping);
  const Resolved r = resolve(d);
  CHECK(r.target_left == 0.08);  // 0.8 of the way to the left foot's centre at +0.10
  CHECK(r.threshold_left == 0.075);
  CHECK(r.target_right == -0.08);  // the mirror: the right foot, the same fraction
  CHECK(r.threshold_right == -0.075);
  CHECK(s.success.at(2).value == doctest::Approx(0.02).epsilon(1e-12));  // -0.10 + 0.12
  CHECK(s.initial.cop_m == doctest::Approx(-0.01).epsilon(1e-12));
  // The resolved config keeps the form as written (its inline robot resolves it again).
  CHECK(s.resolved["initial"]["cop_m"]["fraction"] == 0.1);
}

TEST_CASE("bad foot-relative CoP positions are errors naming the field and the fix") {
  SUBCASE("an unknown foot, with did-you-mean") {
    json d = doc_of(kStepping);
    d["phases"]["shift_left"]["laws"]["shift"]["references"]["cop"]["params"]["segments"][0]["to"] = {
        {"foot", "lefft"}, {"offset_m", -0.01}};
    std::optional<ConfigIssue> i = find(issues_of(d), kTo + "/foot");
    REQUIRE(i.has_value());
    CHECK(i->message == "robot \"biped5_xf07\" has no such foot");
    CHECK(i->expected.find("left_foot (left)") != std::string::npos);
    CHECK(i->hint == "did you mean \"left\"?");
    // The mirrored phase names the right foot's counterpart.
    CHECK(find(issues_of(d), "/phases/shift_right/laws/shift/references/cop/params/segments/0/to/foot").has_value());
  }
  SUBCASE("both offset_m and fraction, and neither") {
    json d = doc_of(kStepping);
    d["phases"]["shift_left"]["exits"][0]["when"]["above"] = {{"foot", "left"}, {"offset_m", 0.0}, {"fraction", 1}};
    const auto issues = issues_of(d);
    std::optional<ConfigIssue> i = find(issues, "/phases/shift_left/exits/0/when/above/fraction");
    REQUIRE(i.has_value());
    CHECK(i->message == "both offset_m and fraction");
    d["phases"]["shift_left"]["exits"][0]["when"]["above"] = {{"foot", "left"}};
    i = find(issues_of(d), "/phases/shift_left/exits/0/when/above");
    REQUIRE(i.has_value());
    CHECK(i->message == "neither offset_m nor fraction");
  }
  SUBCASE("an unknown key and a wrong type") {
    json d = doc_of(kStepping);
    d["phases"]["shift_left"]["exits"][0]["when"]["above"] = {{"foot", "left"}, {"offset", -0.01}};
    std::optional<ConfigIssue> i = find(issues_of(d), "/phases/shift_left/exits/0/when/above/offset");
    REQUIRE(i.has_value());
    CHECK(i->message == "unknown key");
    CHECK(i->hint == "did you mean \"offset_m\"?");
    d["phases"]["shift_left"]["exits"][0]["when"]["above"] = {{"foot", 3}, {"offset_m", -0.01}};
    CHECK(find(issues_of(d), "/phases/shift_left/exits/0/when/above/foot").has_value());
  }
  SUBCASE("a position outside the support polygon") {
    json d = doc_of(kStepping);
    d["phases"]["shift_left"]["laws"]["shift"]["references"]["cop"]["params"]["segments"][0]["to"] = {
        {"foot", "left"}, {"offset_m", 0.025}};  // 0.095 beyond the outer cell at 0.09
    std::optional<ConfigIssue> i = find(issues_of(d), kTo + "/offset_m");
    REQUIRE(i.has_value());
    CHECK(i->message == "outside the support polygon");
    CHECK(i->found.find("0.095") != std::string::npos);
    d["phases"]["shift_left"]["laws"]["shift"]["references"]["cop"]["params"]["segments"][0]["to"] = {
        {"foot", "left"}, {"fraction", 1.3}};  // 0.091
    CHECK(find(issues_of(d), kTo + "/fraction").has_value());
  }
  SUBCASE("a robot with no such foot (one foot, side center)") {
    const std::string balance = test::source_path("configs/scenarios/balance.json").string();
    json d = doc_of(balance);
    d["initial"]["cop_m"] = {{"foot", "left"}, {"offset_m", 0.0}};
    std::optional<ConfigIssue> i = find(issues_of(d, balance), "/initial/cop_m/foot");
    REQUIRE(i.has_value());
    CHECK(i->message == "robot \"single_link_l010\" has no such foot");
    CHECK(i->expected == "one of its feet: foot");
    d["initial"]["cop_m"] = {{"foot", "foot"}, {"fraction", 0.5}};
    i = find(issues_of(d, balance), "/initial/cop_m/fraction");
    REQUIRE(i.has_value());
    CHECK(i->message == "a fraction needs a robot with two feet");
    d["initial"]["cop_m"] = {{"foot", "foot"}, {"offset_m", 0.02}};
    CHECK(issues_of(d, balance).empty());
  }
}
