// The Riccati solver (matrix sign function) against closed forms and SciPy's Schur-based
// solve_continuous_are (tests/data/analyze/riccati_scipy.json, made by tools/riccati_reference.py);
// Ackermann pole placement against the requested poles.
#include "analyze_helpers.hpp"
#include "zmpctl/analyze/closed_loop.hpp"
#include "zmpctl/analyze/riccati.hpp"

using namespace zmpctl::analyze;
using zmpctl::test::read_json;

namespace {
Eigen::MatrixXd mat(const nlohmann::json& j) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(j.size()), static_cast<Eigen::Index>(j.at(0).size()));
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      m(r, c) = j.at(static_cast<std::size_t>(r)).at(static_cast<std::size_t>(c)).get<double>();
  return m;
}
}  // namespace

TEST_CASE("Riccati: double integrator, Q = I, R = 1: X = [[sqrt 3, 1], [1, sqrt 3]]") {
  Eigen::MatrixXd a(2, 2), b(2, 1);
  a << 0, 1, 0, 0;
  b << 0, 1;
  const CareResult r = solve_care(a, b, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1));
  REQUIRE(r.ok);
  CHECK(r.x(0, 0) == doctest::Approx(std::sqrt(3.0)).epsilon(1e-12));
  CHECK(r.x(0, 1) == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(r.x(1, 1) == doctest::Approx(std::sqrt(3.0)).epsilon(1e-12));
  CHECK(r.k(0, 0) == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(r.k(0, 1) == doctest::Approx(std::sqrt(3.0)).epsilon(1e-12));
}

TEST_CASE("Riccati: scalar, x = r (a + sqrt(a^2 + b^2 q / r)) / b^2") {
  for (const auto& [a, b, q, r] :
       std::vector<std::array<double, 4>>{{2, 3, 4, 5}, {-1, 0.5, 10, 0.1}, {30, 1, 1, 1e-3}}) {
    const CareResult res = solve_care(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b),
                                      Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, r));
    REQUIRE(res.ok);
    CHECK(res.x(0, 0) == doctest::Approx(r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b)).epsilon(1e-11));
  }
}

TEST_CASE("Riccati: cases solved by scipy.linalg.solve_continuous_are") {
  const nlohmann::json data = read_json("tests/data/analyze/riccati_scipy.json");
  for (const auto& c : data.at("cases")) {
    INFO(c.at("name").get<std::string>());
    const CareResult r = solve_care(mat(c.at("A")), mat(c.at("B")), mat(c.at("Q")), mat(c.at("R")));
    REQUIRE(r.ok);
    const Eigen::MatrixXd want = mat(c.at("X"));
    CHECK((r.x - want).norm() <= 1e-8 * want.norm());
  }
}

TEST_CASE("pole placement: eig(A + b K) are the requested poles, complex pairs included") {
  Eigen::MatrixXd a(3, 3);
  a << 0, 1, 0, 36.8, 0, 0, 0, 0, 0;
  Eigen::VectorXd b(3);
  b << 0, 7.5, 10;
  const std::vector<std::complex<double>> want = {{-2, 0}, {-1, 3}, {-1, -3}};
  const Eigen::RowVectorXd k = place_poles(a, b, want);
  zmpctl::test::check_poles(eigenvalues(a + b * k), want, 1e-9);
  CHECK_THROWS_AS(place_poles(a, Eigen::Vector3d(0, 0, 1), want), std::invalid_argument);  // not controllable
}
