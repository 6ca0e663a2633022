// Estimator "cop_estimator" through the real loader, against hand computations: the CoP of
// eq. (18)/(19) on the 5-link lateral model, the single-link eq. (14), contact hysteresis,
// the sway angle of eq. (25), the CoM of eq. (21)–(23), the velocity filter, no allocation.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>

#include "five_link_model.hpp"
#include "plugin_schema_check.hpp"
#include "test_support.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/estimator.hpp"
#include "zmpctl/model.hpp"
#include "zmpctl/sensors.hpp"
#include "zmpctl/setup.hpp"
#include "zmpctl/state.hpp"

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kXf = 0.07, kLf = 0.02;           // ankle offset x_f and foot half-width ℓ_f
constexpr double kM = 2.5, km = 1.25, kmf = 0.02;  // body, leg, foot masses
constexpr double kL = 0.20, kEll = 0.10;           // leg length, leg CoM from the ankle (eq. (23))

struct Rig {
  zmpctl::RobotModel model;
  zmpctl::Environment env;
  zmpctl::PluginPtr<zmpctl::StateEstimator> est;
  std::size_t ra = 0, rh = 0, lh = 0, la = 0;
  std::size_t ro = 0, ri = 0, li = 0, lo = 0;

  explicit Rig(const nlohmann::json& params = nlohmann::json::object(), double period = 1e-3)
      : model(zmpctl::RobotModel::from_json(zmpctl::test::five_link_json(), "five_link_test.json")),
        est(zmpctl::test::registry().create<zmpctl::StateEstimator>("cop_estimator", params, "test.json",
                                                                    "/estimator")) {
    est->configure(zmpctl::SetupContext{model, env, period, "test.json", "/estimator"});
    ra = model.joint_index("right_ankle");
    rh = model.joint_index("right_hip");
    lh = model.joint_index("left_hip");
    la = model.joint_index("left_ankle");
    ro = model.cell_index("RO");
    ri = model.cell_index("RI");
    li = model.cell_index("LI");
    lo = model.cell_index("LO");
  }

  /// Parallelogram posture at sway φ (docs/model.md §2.4: J ≡ [1, 1, −1, −1]).
  zmpctl::SensorFrame frame(double phi, double f_ro, double f_ri, double f_li, double f_lo) const {
    zmpctl::SensorFrame f;
    f.theta_rad[ra] = phi;
    f.theta_rad[rh] = kPi / 2 + phi;
    f.theta_rad[lh] = kPi / 2 - phi;
    f.theta_rad[la] = -phi;
    f.cell_force_n[ro] = f_ro;
    f.cell_force_n[ri] = f_ri;
    f.cell_force_n[li] = f_li;
    f.cell_force_n[lo] = f_lo;
    return f;
  }
};

}  // namespace

TEST_CASE("cop_estimator: descriptor and schema") {
  zmpctl::test::check_plugin_descriptor("cop_estimator", "estimator");
}

TEST_CASE("cop_estimator: CoP of four hand-made cell forces equals eq. (18)") {
  Rig rig;
  const double F_RO = 3.0, F_RI = 7.5, F_LI = 11.0, F_LO = 4.25;
  const auto frame = rig.frame(0.0, F_RO, F_RI, F_LI, F_LO);
  rig.est->reset(frame);
  zmpctl::State s;
  CHECK(rig.est->update(frame, s) == zmpctl::Status::ok);

  const double F_all = F_RO + F_RI + F_LI + F_LO;  // eq. (19)
  const double P = -F_RO / F_all * (kXf + kLf) - F_RI / F_all * (kXf - kLf) + F_LI / F_all * (kXf - kLf) +
                   F_LO / F_all * (kXf + kLf);  // eq. (18)
  CHECK(s.force_total_n == doctest::Approx(F_all));
  CHECK(s.cop_valid);
  CHECK(s.cop_m == doctest::Approx(P).epsilon(1e-14));
  CHECK(s.cell_force_n[rig.ri] == F_RI);

  // Each foot's own CoP and force, by hand.
  CHECK(s.feet[0].force_n == doctest::Approx(F_RO + F_RI));
  CHECK(s.feet[0].cop_m == doctest::Approx((-F_RO * (kXf + kLf) - F_RI * (kXf - kLf)) / (F_RO + F_RI)));
  CHECK(s.feet[1].cop_m == doctest::Approx((F_LI * (kXf - kLf) + F_LO * (kXf + kLf)) / (F_LI + F_LO)));
  CHECK(s.feet[0].loaded);
  CHECK(s.feet[1].loaded);
  CHECK(s.support == zmpctl::Support::double_support);
}

TEST_CASE("cop_estimator: single-link CoP equals eq. (14), support is single, phi = theta") {
  const auto model =
      zmpctl::RobotModel::from_file(zmpctl::test::source_path("configs/robots/single_link_l010.json").string());
  const zmpctl::Environment env;
  auto est = zmpctl::test::registry().create<zmpctl::StateEstimator>("cop_estimator", {{"sway", {{"plus", {"ankle"}}}}},
                                                                     "test.json", "/estimator");
  est->configure(zmpctl::SetupContext{model, env, 1e-3, "test.json", "/estimator"});
  const std::size_t toe = model.cell_index("toe"), heel = model.cell_index("heel");
  const double ell = 0.10;
  zmpctl::SensorFrame f;
  f.theta_rad[0] = 0.123;
  f.theta_dot_radps[0] = -0.4;
  f.cell_force_n[toe] = 15.0;
  f.cell_force_n[heel] = 9.525;
  est->reset(f);
  zmpctl::State s;
  CHECK(est->update(f, s) == zmpctl::Status::ok);
  const double F_T = 15.0, F_H = 9.525;
  CHECK(s.cop_m == doctest::Approx(ell * (F_T - F_H) / (F_T + F_H)).epsilon(1e-14));     // eq. (14)
  CHECK(s.cop_m == doctest::Approx(-(ell / (F_T + F_H)) * (F_H - F_T)).epsilon(1e-14));  // eq. (16)
  CHECK(s.support == zmpctl::Support::single);
  CHECK(s.phi_rad == doctest::Approx(0.123));
  CHECK(s.phi_dot_radps == doctest::Approx(-0.4));
  // CoM of the tilted rod (M = 2.5 at L = 0.2) and the foot at the ankle: θ > 0 leans toward T (+x).
  const double m_foot = model.links()[model.link_index("foot")].mass_kg;
  CHECK(s.com_x_m == doctest::Approx(2.5 * 0.2 * std::sin(0.123) / (2.5 + m_foot)).epsilon(1e-12));
  CHECK(s.com_y_m == doctest::Approx(2.5 * 0.2 * std::cos(0.123) / (2.5 + m_foot)).epsilon(1e-12));
  CHECK(s.feet[0].height_m == doctest::Approx(0.0));

  // Default sway (no "sway" given): the only foot's ankle.
  auto est2 = zmpctl::test::registry().create<zmpctl::StateEstimator>("cop_estimator", nlohmann::json::object(),
                                                                      "test.json", "/estimator");
  est2->configure(zmpctl::SetupContext{model, env, 1e-3, "test.json", "/estimator"});
  zmpctl::State s2;
  CHECK(est2->update(f, s2) == zmpctl::Status::ok);
  CHECK(s2.phi_rad == doctest::Approx(0.123));
}

TEST_CASE("cop_estimator: static CoP = the CoM projected along gravity; 0 for the rod balanced on a slope") {
  // Single-link robot (rod M = 2.5 at L = 0.2 above the ankle plus the foot): on a slope α the
  // rod balances with θ = α (Sec. II), and then its line of gravity passes through the ankle,
  // so the static CoP is 0; at θ = 0 it lies L_c tan(α) downhill, L_c the CoM height.
  const auto model =
      zmpctl::RobotModel::from_file(zmpctl::test::source_path("configs/robots/single_link_l010.json").string());
  for (const double alpha : {0.0, 0.1, 0.2}) {
    CAPTURE(alpha);
    zmpctl::Environment env;
    env.slope_rad = alpha;
    auto est = zmpctl::test::registry().create<zmpctl::StateEstimator>(
        "cop_estimator", {{"sway", {{"plus", {"ankle"}}}}}, "test.json", "/estimator");
    est->configure(zmpctl::SetupContext{model, env, 1e-3, "test.json", "/estimator"});
    zmpctl::SensorFrame f;
    f.cell_force_n[model.cell_index("toe")] = 12.0;
    f.cell_force_n[model.cell_index("heel")] = 12.0;
    f.theta_rad[0] = alpha;
    est->reset(f);
    zmpctl::State s;
    REQUIRE(est->update(f, s) == zmpctl::Status::ok);
    CHECK(s.cop_static_m == doctest::Approx(0.0).scale(1.0).epsilon(1e-12));
    f.theta_rad[0] = 0.0;
    REQUIRE(est->update(f, s) == zmpctl::Status::ok);
    // Upright rod: CoM height y_c = M·0.2 m / (M + m_foot) (rod CoM 0.2 m above the ankle, foot CoM
    // on the sole, as in the eq. (14) case above), so the gravity line meets the ground y_c·tan α downhill.
    const double m_foot = model.links()[model.link_index("foot")].mass_kg;
    const double y_c = 2.5 * 0.2 / (2.5 + m_foot);
    CHECK(s.cop_static_m == doctest::Approx(-y_c * std::tan(alpha)).scale(1.0).epsilon(1e-12));
  }
}

TEST_CASE("cop_estimator: contact hysteresis per foot and the support flag") {
  Rig rig(nlohmann::json{{"contact_on_n", 2.0}, {"contact_off_n", 1.0}});
  zmpctl::State s;
  auto step = [&](double right_total, double left_total) {
    const auto f = rig.frame(0.0, 0.5 * right_total, 0.5 * right_total, 0.5 * left_total, 0.5 * left_total);
    return rig.est->update(f, s);
  };
  rig.est->reset(rig.frame(0.0, 5.0, 5.0, 5.0, 5.0));
  CHECK(step(10.0, 10.0) == zmpctl::Status::ok);
  CHECK(s.support == zmpctl::Support::double_support);
  CHECK(step(1.5, 20.0) == zmpctl::Status::ok);  // between the thresholds: still loaded
  CHECK(s.feet[0].loaded);
  CHECK(s.support == zmpctl::Support::double_support);
  CHECK(step(0.9, 20.0) == zmpctl::Status::ok);  // below off: unloaded
  CHECK_FALSE(s.feet[0].loaded);
  CHECK(s.feet[0].cop_m == 0.0);
  CHECK(s.support == zmpctl::Support::left);
  CHECK(step(1.9, 20.0) == zmpctl::Status::ok);  // below on: still unloaded
  CHECK_FALSE(s.feet[0].loaded);
  CHECK(s.support == zmpctl::Support::left);
  CHECK(step(2.0, 20.0) == zmpctl::Status::ok);  // reaches on: loaded again
  CHECK(s.feet[0].loaded);
  CHECK(s.support == zmpctl::Support::double_support);
  CHECK(step(20.0, 0.5) == zmpctl::Status::ok);
  CHECK(s.support == zmpctl::Support::right);

  // No load at all: the CoP is held at its last value and marked invalid.
  CHECK(step(20.0, 0.0) == zmpctl::Status::ok);
  const double last = s.cop_m;
  CHECK(s.cop_m == doctest::Approx(-kXf));              // both right cells equally loaded
  CHECK(step(0.4, 0.4) == zmpctl::Status::no_contact);  // F_all = 0.8 N < contact_off_n
  CHECK_FALSE(s.cop_valid);
  CHECK(s.cop_m == last);
  CHECK(s.support == zmpctl::Support::none);
}

TEST_CASE("cop_estimator: sway angle eq. (25) and CoM eq. (21)-(23) on the 5-link model") {
  Rig rig;
  // A general (not parallelogram) set of angles: only RA and LA enter φ.
  zmpctl::SensorFrame f = rig.frame(0.0, 5, 5, 5, 5);
  f.theta_rad[rig.ra] = 0.3;
  f.theta_rad[rig.la] = -0.1;
  f.theta_dot_radps[rig.ra] = 0.2;
  f.theta_dot_radps[rig.la] = 0.6;
  rig.est->reset(f);
  zmpctl::State s;
  CHECK(rig.est->update(f, s) == zmpctl::Status::ok);
  CHECK(s.phi_rad == doctest::Approx((0.3 - (-0.1)) / 2.0));     // eq. (25)
  CHECK(s.phi_dot_radps == doctest::Approx((0.2 - 0.6) / 2.0));  // eq. (28)

  // Parallelogram at φ = 0.339837 (test D1): x_G = 2ρ sin φ, y_G = 2ρ cos φ, eq. (21)–(23)
  // with σ = 0; with foot masses only the denominator of ρ changes (docs/model.md §2.3).
  const double phi = 0.339837;
  const auto g = rig.frame(phi, 5, 5, 5, 5);
  CHECK(rig.est->update(g, s) == zmpctl::Status::ok);
  const double two_rho = (2 * km * kEll + kM * kL) / (2 * km + kM + 2 * kmf);
  CHECK(s.phi_rad == doctest::Approx(phi));
  CHECK(s.com_x_m == doctest::Approx(two_rho * std::sin(phi)).epsilon(1e-12));
  CHECK(s.com_y_m == doctest::Approx(two_rho * std::cos(phi)).epsilon(1e-12));
  // The closed chain keeps the left foot flat on the ground: both soles at height 0.
  CHECK(std::abs(s.feet[0].height_m) < 1e-12);
  CHECK(std::abs(s.feet[1].height_m) < 1e-12);

  // Explicit sway lists give the same φ; a lifted foot shows its height.
  Rig explicit_rig(nlohmann::json{{"sway", {{"plus", {"right_ankle"}}, {"minus", {"left_ankle"}}}},
                                  {"kinematic_base", "left_foot"}});
  auto h = explicit_rig.frame(0.2, 0, 0, 10, 10);
  h.theta_rad[explicit_rig.lh] = kPi / 2 - 0.2 + 0.3;  // hip hike on the left stance hip
  explicit_rig.est->reset(h);
  CHECK(explicit_rig.est->update(h, s) == zmpctl::Status::ok);
  CHECK(s.phi_rad == doctest::Approx(0.2));
  CHECK(s.support == zmpctl::Support::left);
  CHECK(std::abs(s.feet[1].height_m) < 1e-12);  // the base foot stays on the ground
  CHECK(s.feet[0].height_m > 0.01);             // the swing foot rose
}

TEST_CASE("cop_estimator: first-order velocity filter matches 1 - exp(-2 pi fc t)") {
  const double fc = 10.0, dt = 1e-3;
  Rig rig(nlohmann::json{{"velocity_filter_hz", fc}}, dt);
  zmpctl::SensorFrame f = rig.frame(0.0, 5, 5, 5, 5);
  rig.est->reset(f);                // at rest
  f.theta_dot_radps[rig.rh] = 1.0;  // unit step in the measured rate
  zmpctl::State s;
  for (int k = 1; k <= 50; ++k) {
    f.t_s = k * dt;
    CHECK(rig.est->update(f, s) == zmpctl::Status::ok);
  }
  CHECK(s.theta_dot_radps[rig.rh] == doctest::Approx(1.0 - std::exp(-2.0 * kPi * fc * 0.05)).epsilon(1e-12));
  Rig unfiltered;
  unfiltered.est->reset(rig.frame(0.0, 5, 5, 5, 5));
  CHECK(unfiltered.est->update(f, s) == zmpctl::Status::ok);
  CHECK(s.theta_dot_radps[unfiltered.rh] == 1.0);
}

TEST_CASE("cop_estimator: configuration errors name the pointer") {
  const auto model = zmpctl::RobotModel::from_json(zmpctl::test::five_link_json(), "five_link_test.json");
  const zmpctl::Environment env;
  auto est = zmpctl::test::registry().create<zmpctl::StateEstimator>(
      "cop_estimator", {{"sway", {{"plus", {"right_ankel"}}}}}, "test.json", "/estimator");
  try {
    est->configure(zmpctl::SetupContext{model, env, 1e-3, "test.json", "/estimator"});
    FAIL("expected a ConfigError");
  } catch (const zmpctl::ConfigError& e) {
    REQUIRE(e.issues().size() == 1);
    CHECK(e.issues()[0].file == "test.json");
    CHECK(e.issues()[0].pointer == "/estimator/params/sway/plus/0");
    CHECK(e.issues()[0].hint.find("right_ankle") != std::string::npos);
  }
  CHECK_THROWS_AS(zmpctl::test::registry().create<zmpctl::StateEstimator>(
                      "cop_estimator", {{"contact_on_n", 1.0}, {"contact_off_n", 2.0}}, "test.json", "/estimator"),
                  zmpctl::PluginError);
}

TEST_CASE("cop_estimator: update() allocates nothing") {
  Rig rig(nlohmann::json{{"velocity_filter_hz", 20.0}});
  auto f = rig.frame(0.1, 3, 4, 5, 6);
  rig.est->reset(f);
  zmpctl::State s;
  double sum = 0.0;
  zmpctl::test::AllocationCounter alloc;
  for (int k = 0; k < 5000; ++k) {
    f.t_s = k * 1e-3;
    f.cell_force_n[rig.ro] = (k % 7 == 0) ? 0.0 : 3.0;
    (void)rig.est->update(f, s);
    sum += s.cop_m + s.com_x_m + s.phi_rad;
  }
  CHECK(alloc.count() == 0);
  CHECK(std::isfinite(sum));
}
