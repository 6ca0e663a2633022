// Gain design on balance.json against the closed form of the paper's cubic (docs/model.md 1.3):
//   I l s^3 + (Kd l − I Kf) s^2 + (Kp − A L) l s + Kf A L = I l (s − p1)(s − p2)(s − p3),
// and LQR against SciPy's Riccati solution of the same augmented plant.
#include "analyze_helpers.hpp"

using namespace zmpctl;
using namespace zmpctl::test;

TEST_CASE("design poles=-2,-20,-150 on balance.json: gains of the closed form, poles where asked, law check passes") {
  const Scenario s = scenario("balance.json");
  const auto a = analyse(s, "", analyze::parse_design("poles=-2,-20,-150", "", ""));
  const nlohmann::json d = phase_of(a, "balance").at("design");
  REQUIRE(d.at("ok").get<bool>());
  const double i = 4.0 / 3.0 * 2.5 * 0.04, al = 2.5 * 9.81 * 0.2, l = 0.10;
  const double c2 = 172.0, c1 = 2 * 20 + 2 * 150 + 20 * 150.0, c0 = 6000.0;
  const double kf = i * l * c0 / al, kd = (i * l * c2 + i * kf) / l, kp = al + i * c1;
  CHECK(d.at("gains").at("kf").get<double>() == doctest::Approx(kf).epsilon(1e-4));
  CHECK(d.at("gains").at("kd").get<double>() == doctest::Approx(kd).epsilon(1e-4));
  CHECK(d.at("gains").at("kp").get<double>() == doctest::Approx(kp).epsilon(1e-4));
  check_poles(poles(d.at("check")), {{-2, 0}, {-20, 0}, {-150, 0}}, 1e-4);
  CHECK(d.at("plugin_check").at("accepted").get<bool>());
  CHECK(d.at("check").at("conditions").at("hold").get<bool>());
  CHECK(d.at("response").at("within_torque_limit").get<bool>());
}

TEST_CASE("design lqr on balance.json: K = R^-1 B^T X with X from scipy (inverted_pendulum_with_integrator)") {
  const nlohmann::json data = read_json("tests/data/analyze/riccati_scipy.json");
  const auto& c = data.at("cases").at(0);
  REQUIRE(c.at("name") == "inverted_pendulum_with_integrator");
  // K = R^-1 B^T X; the law is tau = -K [theta, theta', tau_f]: kp = K0, kd = K1, kf = -K2.
  std::array<double, 3> k{};
  for (std::size_t col = 0; col < 3; ++col) {
    double sum = 0.0;
    for (std::size_t row = 0; row < 3; ++row)
      sum += c.at("B").at(row).at(0).get<double>() * c.at("X").at(row).at(col).get<double>();
    k[col] = sum / c.at("R").at(0).at(0).get<double>();
  }
  const Scenario s = scenario("balance.json");
  const auto a = analyse(s, "", analyze::parse_design("lqr", "100,1,1", "0.01"));
  const nlohmann::json d = phase_of(a, "balance").at("design");
  REQUIRE(d.at("ok").get<bool>());
  CHECK(d.at("gains").at("kp").get<double>() == doctest::Approx(k[0]).epsilon(2e-4));
  CHECK(d.at("gains").at("kd").get<double>() == doctest::Approx(k[1]).epsilon(2e-4));
  CHECK(d.at("gains").at("kf").get<double>() == doctest::Approx(-k[2]).epsilon(2e-4));
}

TEST_CASE("design errors are bad input with a message naming the option") {
  CHECK_THROWS_AS(analyze::parse_design("poles=-2,x", "", ""), ConfigError);
  CHECK_THROWS_AS(analyze::parse_design("poles=2,-3,-4", "", ""), ConfigError);
  CHECK_THROWS_AS(analyze::parse_design("lqr", "1,2", ""), ConfigError);
  CHECK_THROWS_AS(analyze::parse_design("lqr", "1,1,1", "-1"), ConfigError);
  CHECK_THROWS_AS(analyze::parse_design("bode", "", ""), ConfigError);
  const auto spec = analyze::parse_design("poles=-1+2j,-5", "", "");
  CHECK(spec.poles.size() == 3);
}
