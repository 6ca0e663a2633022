// Law "cop_balance" (eq. (4)) against independent references: the Routh–Hurwitz conditions
// (5)–(7) for the docs/model.md §1.3 table; the closed loop on a linearised plant, simulated here
// through the real plugin, against the docs/model.md poles and against eigenvalues computed here;
// the bumpless start; the stability refusal; no allocation in update().
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "zmpctl/laws/cop_balance_math.hpp"
#include "five_link_model.hpp"
#include "plugin_schema_check.hpp"
#include "test_support.hpp"
#include "zmpctl/command.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/law.hpp"
#include "zmpctl/model.hpp"
#include "zmpctl/setup.hpp"
#include "zmpctl/state.hpp"

namespace {

namespace cb = zmpctl::cop_balance;

constexpr double kM = 2.5, kL = 0.2, kG = 9.81;
constexpr double kI = 4.0 / 3.0 * kM * kL * kL;  // uniform rod about its end, docs/model.md §1.5
constexpr double kAL = kM * kG * kL;             // 4.905 N·m
const cb::Gains kPaperGains{30.0, 500.0, 1.0};   // Sec. IV-E

/// Eigenvalues of the 3×3 closed-loop state matrix built here from the linearised equations
/// (x = Δθ, v = x', z = Δτ_f):  I v' = AL x + τ,  z' = τ/ℓ,  τ = −K_p x − K_d v + K_f z.
std::vector<std::complex<double>> state_matrix_poles(const cb::Gains& g, double I, double AL, double ell) {
  Eigen::Matrix3d A;
  // τ row: [−K_p, −K_d, K_f]
  A << 0.0, 1.0, 0.0, (AL - g.kp) / I, -g.kd / I, g.kf / I, -g.kp / ell, -g.kd / ell, g.kf / ell;
  Eigen::EigenSolver<Eigen::Matrix3d> es(A);
  std::vector<std::complex<double>> p(es.eigenvalues().data(), es.eigenvalues().data() + 3);
  std::sort(p.begin(), p.end(), [](auto a, auto b) { return a.real() < b.real(); });
  return p;
}

/// Roots of a3 s³ + a2 s² + a1 s + a0 from the eigenvalues of its companion matrix.
std::vector<std::complex<double>> companion_roots(const std::array<double, 4>& a) {
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  C(0, 0) = -a[1] / a[0];
  C(0, 1) = -a[2] / a[0];
  C(0, 2) = -a[3] / a[0];
  C(1, 0) = 1.0;
  C(2, 1) = 1.0;
  Eigen::EigenSolver<Eigen::Matrix3d> es(C);
  std::vector<std::complex<double>> p(es.eigenvalues().data(), es.eigenvalues().data() + 3);
  std::sort(p.begin(), p.end(), [](auto x, auto y) { return x.real() < y.real(); });
  return p;
}

zmpctl::RobotModel single_link(double ell) {
  const char* file = ell < 0.05 ? "configs/robots/single_link_l002.json" : "configs/robots/single_link_l010.json";
  return zmpctl::RobotModel::from_file(zmpctl::test::source_path(file).string());
}

zmpctl::PluginPtr<zmpctl::ControlLaw> make_law(const nlohmann::json& params) {
  return zmpctl::test::registry().create<zmpctl::ControlLaw>("cop_balance", params, "test", "/law");
}

/// Closed loop of the plugin's update() with the linearised plant I x'' = AL·x + τ and the
/// foot forces of eq. (10)–(11): F_H − F_T = τ/ℓ (τ the torque applied over the last tick).
/// Returns x at the requested times.
struct LinearLoop {
  double I, AL, ell, dt;
  std::vector<double> run(zmpctl::ControlLaw& law, double x0, const std::vector<double>& times, std::size_t toe,
                          std::size_t heel) const {
    const double W = kM * kG;  // F_T + F_H (eq. (10)+(11)); it cancels in F_H − F_T
    zmpctl::State s;
    zmpctl::JointTorques out, previous;
    double x = x0, v = 0.0, tau_applied = 0.0, t = 0.0;
    auto fill = [&] {
      s.t_s = t;
      s.theta_rad[0] = x;
      s.theta_dot_radps[0] = v;
      s.cell_force_n[toe] = 0.5 * W - tau_applied / (2.0 * ell);   // eq. (10)
      s.cell_force_n[heel] = 0.5 * W + tau_applied / (2.0 * ell);  // eq. (11)
    };
    fill();
    law.start(s, previous);  // previous τ = 0: τ_f(0) = 0, θ_d = x0
    std::vector<double> xs;
    std::size_t next = 0, not_ok = 0;
    while (next < times.size()) {
      fill();
      if (law.update(s, {}, out) != zmpctl::Status::ok) ++not_ok;
      const double tau = out.tau_nm[0];
      // RK4 on x'' = (AL x + τ)/I with τ held over the tick.
      auto acc = [&](double xx) { return (AL * xx + tau) / I; };
      const double k1x = v, k1v = acc(x);
      const double k2x = v + 0.5 * dt * k1v, k2v = acc(x + 0.5 * dt * k1x);
      const double k3x = v + 0.5 * dt * k2v, k3v = acc(x + 0.5 * dt * k2x);
      const double k4x = v + dt * k3v, k4v = acc(x + dt * k3x);
      x += dt / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
      v += dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
      tau_applied = tau;
      t += dt;
      if (t >= times[next] - 0.5 * dt) {
        xs.push_back(x);
        ++next;
      }
    }
    CHECK(not_ok == 0);
    return xs;
  }
};

}  // namespace

TEST_CASE("cop_balance: descriptor and schema") { zmpctl::test::check_plugin_descriptor("cop_balance", "law"); }

TEST_CASE("cop_balance: conditions (5)-(7) for the docs/model.md 1.3 table") {
  for (double ell : {0.02, 0.10}) {
    INFO("l = " << ell);
    const cb::Plant plant{kI, kAL, ell};
    const auto c = cb::stability_conditions(kPaperGains, plant);
    CHECK(c.eq5);
    CHECK(c.eq6);
    CHECK(c.eq7);
    CHECK(cb::cubic_is_hurwitz(cb::characteristic_polynomial(kPaperGains, plant)));
    // Point-mass inertia row of the table too.
    CHECK(cb::stability_conditions(kPaperGains, cb::Plant{kM * kL * kL, kAL, ell}).all());
    // K_p < A L violates (5), and the polynomial is then not Hurwitz.
    const cb::Gains weak{30.0, 4.0, 1.0};
    CHECK_FALSE(cb::stability_conditions(weak, plant).eq5);
    CHECK_FALSE(cb::stability_conditions(weak, plant).all());
    CHECK_FALSE(cb::cubic_is_hurwitz(cb::characteristic_polynomial(weak, plant)));
    // K_f above (ℓ/I) K_d violates (6).
    const cb::Gains fast_f{30.0, 500.0, 1.01 * ell / kI * 30.0};
    CHECK_FALSE(cb::stability_conditions(fast_f, plant).eq6);
  }
  // The plugin's polynomial equals the one written here from docs/model.md §1.3.
  const cb::Plant p{kI, kAL, 0.02};
  const auto a = cb::characteristic_polynomial(kPaperGains, p);
  CHECK(a[0] == doctest::Approx(kI * 0.02));
  CHECK(a[1] == doctest::Approx(30.0 * 0.02 - kI * 1.0));
  CHECK(a[2] == doctest::Approx((500.0 - kAL) * 0.02));
  CHECK(a[3] == doctest::Approx(1.0 * kAL));
}

TEST_CASE("cop_balance: closed-loop poles and the observed slow decay vs docs/model.md") {
  struct Case {
    double ell;
    std::array<double, 3> model_poles;  // docs/model.md §1.3, rod inertia
    double t1, t2;                      // window for the observed decay rate
  };
  for (const Case& c :
       {Case{0.02, {-150.39, -24.10, -0.5075}, 2.0, 8.0}, Case{0.10, {-196.07, -18.83, -0.0996}, 3.0, 30.0}}) {
    INFO("l = " << c.ell);
    // (1) Eigenvalues of the state matrix built here, (2) companion roots of the polynomial
    // written here (independent of the plugin), (3) companion roots of the plugin's polynomial.
    const auto sm = state_matrix_poles(kPaperGains, kI, kAL, c.ell);
    const std::array<double, 4> poly{kI * c.ell, 30.0 * c.ell - kI * 1.0, (500.0 - kAL) * c.ell, 1.0 * kAL};
    const auto cr = companion_roots(poly);
    const auto pr = companion_roots(cb::characteristic_polynomial(kPaperGains, cb::Plant{kI, kAL, c.ell}));
    for (std::size_t k = 0; k < 3; ++k) {
      CHECK(std::abs(sm[k].imag()) < 1e-9);
      CHECK(sm[k].real() == doctest::Approx(c.model_poles[k]).epsilon(5e-4));
      CHECK(cr[k].real() == doctest::Approx(sm[k].real()).epsilon(1e-9));
      CHECK(pr[k].real() == doctest::Approx(sm[k].real()).epsilon(1e-9));
    }
    MESSAGE("l = " << c.ell << ": state-matrix poles " << sm[0].real() << ", " << sm[1].real() << ", " << sm[2].real()
                   << "; slow-pole estimate " << cb::slow_pole_estimate(kPaperGains, cb::Plant{kI, kAL, c.ell}));

    // (4) Simulate the plugin on the linearised plant and read the slow decay rate off x(t).
    const auto model = single_link(c.ell);
    const zmpctl::Environment env;
    const double dt = 1e-4;
    auto law = make_law({{"kd", 30.0}, {"kp", 500.0}, {"kf", 1.0}});
    const std::size_t ankle = model.joint_index("ankle");
    REQUIRE(ankle == 0);
    const std::array<std::size_t, 1> joints{ankle};
    law->configure(zmpctl::SetupContext{model, env, dt, "test", "/law"}, joints);
    const LinearLoop loop{kI, kAL, c.ell, dt};
    const auto xs = loop.run(*law, 0.05, {c.t1, c.t2}, model.cell_index("toe"), model.cell_index("heel"));
    REQUIRE(xs.size() == 2);
    REQUIRE(xs[0] > 0.0);
    REQUIRE(xs[1] > 0.0);
    const double observed = std::log(xs[1] / xs[0]) / (c.t2 - c.t1);
    MESSAGE("l = " << c.ell << ": observed slow decay " << observed << " 1/s (docs/model.md " << c.model_poles[2]
                   << ", eigenvalue " << sm[2].real() << ")");
    CHECK(observed == doctest::Approx(c.model_poles[2]).epsilon(2e-3));
    CHECK(observed == doctest::Approx(sm[2].real()).epsilon(1e-3));
  }
}

TEST_CASE("cop_balance: the closed loop follows the docs/model.md test S samples") {
  // Reference test S samples (docs/model.md §1.5, l = 0.02, alpha = 0, theta0 = 0.05, nonlinear
  // plant): theta(1 s) = 0.03117, theta(5 s) = 0.00409, theta(20 s) = 0.00000.
  const auto model = single_link(0.02);
  const zmpctl::Environment env;
  auto law = make_law(nlohmann::json::object());  // defaults are the paper's gains
  const std::array<std::size_t, 1> joints{0};
  law->configure(zmpctl::SetupContext{model, env, 1e-4, "test", "/law"}, joints);
  const LinearLoop loop{kI, kAL, 0.02, 1e-4};
  const auto xs = loop.run(*law, 0.05, {1.0, 5.0, 20.0}, model.cell_index("toe"), model.cell_index("heel"));
  // The nonlinear reference (sin θ) and this linear plant differ by O(θ³) ≈ 1e-4 relative.
  MESSAGE("test S samples: theta(1 s) = " << xs[0] << " (docs/model.md 0.03117), theta(5 s) = " << xs[1]
                                          << " (0.00409), theta(20 s) = " << xs[2] << " (0.00000)");
  CHECK(xs[0] == doctest::Approx(0.03117).epsilon(2e-3));
  CHECK(xs[1] == doctest::Approx(0.00409).epsilon(5e-3));
  CHECK(std::abs(xs[2]) < 1e-4);
}

TEST_CASE("cop_balance: bumpless start keeps tau continuous") {
  const auto model = single_link(0.10);
  const zmpctl::Environment env;
  auto law = make_law({{"kd", 30.0}, {"kp", 500.0}, {"kf", 1.0}});
  const std::array<std::size_t, 1> joints{0};
  law->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, joints);
  CHECK(law->reference_names().empty());

  zmpctl::State s;
  s.theta_rad[0] = 0.12;
  s.theta_dot_radps[0] = -0.3;
  s.cell_force_n[model.cell_index("toe")] = 10.0;
  s.cell_force_n[model.cell_index("heel")] = 14.0;
  zmpctl::JointTorques previous, out;
  previous.tau_nm[0] = 0.7;
  law->start(s, previous);
  REQUIRE(law->update(s, {}, out) == zmpctl::Status::ok);
  CHECK(out.driven[0]);
  CHECK(out.tau_nm[0] == doctest::Approx(0.7).epsilon(1e-12));
  // Next tick: the integrator moved by (F_H − F_T)·dt = 4 N · 1 ms, the state by a little.
  s.theta_rad[0] = 0.12 - 0.3e-3;
  REQUIRE(law->update(s, {}, out) == zmpctl::Status::ok);
  const double expect = -30.0 * -0.3 + 500.0 * 0.3e-3 + 1.0 * ((0.7 + 30.0 * -0.3) / 1.0 + 4.0 * 1e-3);
  CHECK(out.tau_nm[0] == doctest::Approx(expect).epsilon(1e-12));
  // Re-entry with a different previous torque: continuous again.
  previous.tau_nm[0] = -1.25;
  law->start(s, previous);
  REQUIRE(law->update(s, {}, out) == zmpctl::Status::ok);
  CHECK(out.tau_nm[0] == doctest::Approx(-1.25).epsilon(1e-12));
}

TEST_CASE("cop_balance: gains violating (5)-(7) are refused with a pointer and a hint") {
  const auto model = single_link(0.10);
  const zmpctl::Environment env;
  const std::array<std::size_t, 1> joints{0};
  const zmpctl::SetupContext ctx{model, env, 1e-3, "scenario.json", "/phases/ss/law"};
  {
    auto law = make_law({{"kp", 3.0}});  // K_p < A L = 4.905
    try {
      law->configure(ctx, joints);
      FAIL("expected a ConfigError");
    } catch (const zmpctl::ConfigError& e) {
      REQUIRE(!e.issues().empty());
      const auto& issue = e.issues()[0];
      CHECK(issue.file == "scenario.json");
      CHECK(issue.pointer == "/phases/ss/law/params/kp");
      CHECK(issue.message.find("(5)") != std::string::npos);
      CHECK(issue.expected.find("4.905") != std::string::npos);
      CHECK(issue.found == "kp = 3");
      CHECK(issue.hint == "set allow_unstable: true to run anyway");
      MESSAGE(std::string(e.what()));
    }
  }
  {
    auto law = make_law({{"kf", 100.0}});  // (ℓ/I) K_d = 22.5 < K_f
    try {
      law->configure(ctx, joints);
      FAIL("expected a ConfigError");
    } catch (const zmpctl::ConfigError& e) {
      bool kf = false;
      for (const auto& i : e.issues()) kf = kf || i.pointer == "/phases/ss/law/params/kf";
      CHECK(kf);
    }
  }
  auto anyway = make_law({{"kp", 3.0}, {"allow_unstable", true}});
  CHECK_NOTHROW(anyway->configure(ctx, joints));

  // Plant numbers from the params override the model's.
  auto override_plant = make_law({{"kp", 100.0}, {"plant", {{"al_nm", 150.0}}}});
  CHECK_THROWS_AS(override_plant->configure(ctx, joints), zmpctl::ConfigError);

  // Binding: exactly one joint; unknown cells get a did-you-mean.
  auto law = make_law(nlohmann::json::object());
  CHECK_THROWS_AS(law->configure(ctx, std::span<const std::size_t>{}), zmpctl::ConfigError);
  auto bad_cell = make_law({{"toe_cell", "toee"}});
  try {
    bad_cell->configure(ctx, joints);
    FAIL("expected a ConfigError");
  } catch (const zmpctl::ConfigError& e) {
    CHECK(e.issues()[0].pointer == "/phases/ss/law/params/toe_cell");
    CHECK(e.issues()[0].hint.find("toe") != std::string::npos);
  }
}

TEST_CASE("cop_balance: on a stance ankle of the 5-link model the check uses the whole robot") {
  // Left ankle (leg→foot): the part the ankle moves is everything but the left foot. Plant by
  // hand in the reference pose, about the left ankle (0.07, 0): I = Σ (I_c + m r²),
  // A L = m_sub g · |CoM_sub − ankle|; T/H default to the stance foot's inner/outer cells.
  const auto model = zmpctl::RobotModel::from_json(zmpctl::test::five_link_json(), "five_link_test.json");
  const zmpctl::Environment env;
  const std::size_t la = model.joint_index("left_ankle");
  const zmpctl::Vec2 ankle{0.07, 0.0};
  double m = 0.0, I = 0.0, cx = 0.0, cy = 0.0;
  for (const auto& link : model.links()) {
    if (link.name == "left_foot") continue;
    const double rx = link.com_m.x - ankle.x, ry = link.com_m.y - ankle.y;
    m += link.mass_kg;
    I += link.inertia_kgm2 + link.mass_kg * (rx * rx + ry * ry);
    cx += link.mass_kg * link.com_m.x;
    cy += link.mass_kg * link.com_m.y;
  }
  cx /= m;
  cy /= m;
  const double AL = m * 9.81 * std::hypot(cx - ankle.x, cy - ankle.y);
  const double ell = 0.02;  // LI at 0.05, LO at 0.09
  const std::array<std::size_t, 1> joints{la};
  const zmpctl::SetupContext ctx{model, env, 1e-3, "scenario.json", "/phases/ss/law"};
  auto number_after_eq = [](const std::string& text) { return std::stod(text.substr(text.find("= ") + 2)); };
  {
    auto law = make_law({{"kp", 0.99 * AL}});
    try {
      law->configure(ctx, joints);
      FAIL("expected a ConfigError");
    } catch (const zmpctl::ConfigError& e) {
      REQUIRE(e.issues()[0].pointer == "/phases/ss/law/params/kp");
      MESSAGE("left stance ankle: hand A L = " << AL << " N m, plugin: " << e.issues()[0].expected);
      CHECK(number_after_eq(e.issues()[0].expected) == doctest::Approx(AL).epsilon(1e-5));
    }
  }
  {
    const double kf_max = ell / I * 30.0;  // (6)
    auto law = make_law({{"kf", 1.5 * kf_max}, {"allow_unstable", false}});
    try {
      law->configure(ctx, joints);
      FAIL("expected a ConfigError");
    } catch (const zmpctl::ConfigError& e) {
      const zmpctl::ConfigIssue* eq6 = nullptr;
      for (const auto& i : e.issues())
        if (i.pointer == "/phases/ss/law/params/kf") eq6 = &i;
      REQUIRE(eq6);
      MESSAGE("left stance ankle: hand I = " << I << " kg m^2, (l/I) kd = " << kf_max << ", plugin: " << eq6->expected);
      CHECK(number_after_eq(eq6->expected) == doctest::Approx(kf_max).epsilon(1e-5));
    }
  }
  // The paper's gains are stable for this plant (docs/model.md §1.3 gives the lift-off posture).
  auto paper = make_law(nlohmann::json::object());
  CHECK_NOTHROW(paper->configure(ctx, joints));
}

TEST_CASE("cop_balance: update() allocates nothing") {
  const auto model = single_link(0.02);
  const zmpctl::Environment env;
  auto law = make_law(nlohmann::json::object());
  const std::array<std::size_t, 1> joints{0};
  law->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, joints);
  zmpctl::State s;
  zmpctl::JointTorques out, previous;
  law->start(s, previous);
  double sum = 0.0;
  zmpctl::test::AllocationCounter alloc;
  for (int k = 0; k < 10000; ++k) {
    s.theta_rad[0] = 1e-3 * std::sin(1e-3 * k);
    s.cell_force_n[0] = 12.0 + 0.1 * k;
    (void)law->update(s, {}, out);
    sum += out.tau_nm[0];
  }
  CHECK(alloc.count() == 0);
  CHECK(std::isfinite(sum));
}
