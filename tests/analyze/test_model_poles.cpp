// Closed-loop poles from the planar dynamics of the robot files against docs/model.md's independent
// numbers (computed there from the paper's linearised equations; copied into
// tests/data/analyze/model_reference.json with their source).
#include "analyze_helpers.hpp"

using namespace zmpctl;
using namespace zmpctl::test;

namespace {
const nlohmann::json& ref() {
  static const nlohmann::json j = read_json("tests/data/analyze/model_reference.json");
  return j;
}
std::vector<std::complex<double>> ref_poles(const nlohmann::json& list) {
  std::vector<std::complex<double>> out;
  for (const auto& p : list) out.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
  return out;
}
}  // namespace

TEST_CASE("single link: poles of docs/model.md 1.3 for l = 0.02 and 0.10, rod and point mass") {
  for (const auto& c : ref().at("single_link")) {
    const std::string robot = c.at("robot");
    const bool point = c.at("inertia") == "point";
    INFO(robot << (point ? " point mass" : " rod"));
    const Scenario s = scenario("balance.json", {}, [&](nlohmann::json& r) {
      r = read_json("configs/robots/" + robot + ".json");
      if (point)
        for (auto& l : r.at("links"))
          if (l.at("name") == "body") l["inertia_kgm2"] = 1e-12;  // the schema wants > 0
    });
    const auto a = analyse(s);
    const nlohmann::json ph = phase_of(a, "balance");
    REQUIRE(ph.at("linearised").get<bool>());
    const nlohmann::json op = op_of(ph, "rest");
    check_poles(poles(op), ref_poles(c.at("poles")), 6e-4);  // 4 significant digits
    CHECK(op.at("conditions").at("plant").at("inertia_kgm2").get<double>() ==
          doctest::Approx(c.at("inertia_kgm2").get<double>()).epsilon(1e-5));
    CHECK(op.at("conditions").at("plant").at("al_nm").get<double>() == doctest::Approx(4.905).epsilon(1e-5));
    CHECK(op.at("conditions").at("hold").get<bool>());
    CHECK(op.at("stable_discrete").get<bool>());
  }
}

TEST_CASE("single link on a 0.2 rad slope: same poles (A = M g), equilibrium theta = slope (docs/model.md 1.4)") {
  const Scenario s = scenario("balance.json", {"environment.slope_rad=0.2"});
  const nlohmann::json op = op_of(phase_of(analyse(s), "balance"), "rest");
  CHECK(op.at("theta_rad").at("ankle").get<double>() == doctest::Approx(0.2).epsilon(1e-9));
  check_poles(poles(op), {{-196.07, 0}, {-18.83, 0}, {-0.0996, 0}}, 6e-4);
}

TEST_CASE("stepping robot on one foot at lift-off: I, A L and poles of docs/model.md 1.3") {
  const auto& c = ref().at("stepping_one_foot");
  const Scenario s = scenario("stepping_paper.json", {"robot=../robots/biped5_xf07_light_feet.json"});
  const nlohmann::json ph = phase_of(analyse(s, "stance_left"), "stance_left");
  REQUIRE(ph.at("linearised").get<bool>());
  const nlohmann::json op = op_of(ph, "rest");
  CHECK(op.at("conditions").at("plant").at("inertia_kgm2").get<double>() ==
        doctest::Approx(c.at("inertia_kgm2").get<double>()).epsilon(2e-4));
  CHECK(op.at("conditions").at("plant").at("al_nm").get<double>() ==
        doctest::Approx(c.at("al_nm").get<double>()).epsilon(2e-4));
  check_poles(poles(op), ref_poles(c.at("poles")), 2e-3);  // given to 3-4 digits
  CHECK(op.at("conditions").at("hold").get<bool>());
}

TEST_CASE("parallelogram weight shift: M_phi, k_g and poles of docs/model.md 3.1 at P = 0 and P = 50 mm") {
  const auto& c = ref().at("weight_shift");
  const Scenario s = scenario("weight_shift.json", {"robot=../robots/biped5_xf07_light_feet.json"});
  const nlohmann::json ph = phase_of(analyse(s), "shift");
  REQUIRE(ph.at("linearised").get<bool>());
  const nlohmann::json start = op_of(ph, "start");
  const nlohmann::json end = op_of(ph, "end");
  CHECK(start.at("cop_m").get<double>() == doctest::Approx(0.0).epsilon(1e-9));
  CHECK(end.at("cop_m").get<double>() == doctest::Approx(0.05).epsilon(1e-9));
  check_poles(poles(start), ref_poles(c.at("poles_p0")), 6e-4);
  check_poles(poles(end), ref_poles(c.at("poles_p50mm")), 2e-3);
  const auto& cond = start.at("conditions");
  CHECK(cond.at("plant").at("m_phi_kgm2").get<double>() ==
        doctest::Approx(c.at("m_phi_kgm2").get<double>()).epsilon(1e-4));
  CHECK(cond.at("plant").at("k_g_nm").get<double>() == doctest::Approx(c.at("k_g_nm").get<double>()).epsilon(1e-4));
  CHECK(cond.at("kp_gt_kg").at("bound").get<double>() == doctest::Approx(7.3575).epsilon(1e-4));
  CHECK(cond.at("hold").get<bool>());
  CHECK(end.at("phi_rad").get<double>() ==
        doctest::Approx(0.339837).epsilon(1e-5));  // docs/model.md 3.3 D1 (asin(1/3))
}
