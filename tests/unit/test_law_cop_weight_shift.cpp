// Law "cop_weight_shift" (eq. (26) + (33)–(38)) against independent references:
//  (a) the Jacobian (33)–(36) vs finite differences of the closed 4-bar chain, solved here with
//      plain trigonometry (docs/model.md §2.4), and docs/model.md's worked values;
//  (b) the two torque distributions vs docs/model.md §3.2 at the D1 settled posture, and Jᵀτ = τ_φ;
//  (c) through the real loader on biped5_xf07/xf10: the integrator sign (docs/model.md §3.1), the
//      cop_valid hold, the bumpless start, refusals (joint count, order, angle conventions),
//      no allocation in update();
//  (d) the closed loop on a reduced 1-DoF parallelogram plant written here vs docs/model.md §3.3 D1/D2.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "zmpctl/laws/weight_shift_math.hpp"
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

namespace ws = zmpctl::weight_shift;
using Vec4 = ws::Vec4;
constexpr double kPi = std::numbers::pi;
constexpr double kLB = 0.07, kL = 0.20;  // ℓ_B, L (docs/model.md §2.1)

// ---------------------------------------------------------------------------------------------
// Independent closed-chain solver (docs/model.md §2.2 conventions), written without the plugin's math.
struct P2 {
  double x, y;
};
P2 sub(P2 a, P2 b) { return {a.x - b.x, a.y - b.y}; }
double cross2(P2 a, P2 b) { return a.x * b.y - a.y * b.x; }
double dot2(P2 a, P2 b) { return a.x * b.x + a.y * b.y; }

/// Given the right-leg tilt θ_RA and feet at ±x_f: right hip on the circle about the right ankle,
/// left hip at 2ℓ_B from it and L from the left ankle (the intersection on the CCW side of
/// RH→LA, which is the convex, body-up assembly). Returns θ = [RA, RH, LH, LA].
Vec4 chain_from_theta_ra(double xf, double theta_ra) {
  const P2 ra{-xf, 0.0}, la{xf, 0.0};
  const P2 rh{-xf + kL * std::sin(theta_ra), kL * std::cos(theta_ra)};
  const P2 d = sub(la, rh);
  const double dist = std::hypot(d.x, d.y);
  const double r0 = 2.0 * kLB, r1 = kL;
  const double a = (r0 * r0 - r1 * r1 + dist * dist) / (2.0 * dist);
  const double h = std::sqrt(r0 * r0 - a * a);
  const P2 e{d.x / dist, d.y / dist};
  const P2 lh{rh.x + a * e.x - h * e.y, rh.y + a * e.y + h * e.x};
  const double theta_la = std::atan2(xf - lh.x, lh.y);  // LH = (x_f − L sinθ_LA, L cosθ_LA)
  // Interior angles at the hips between (hip→ankle) and (hip→other hip).
  const P2 u_r = sub(ra, rh), v_r = sub(lh, rh);
  const P2 u_l = sub(la, lh), v_l = sub(rh, lh);
  const double theta_rh = std::atan2(-cross2(v_r, u_r), dot2(v_r, u_r));
  const double theta_lh = std::atan2(cross2(v_l, u_l), dot2(v_l, u_l));
  return {theta_ra, theta_rh, theta_lh, theta_la};
}

/// θ(φ) by bisection on θ_RA of φ = (θ_RA − θ_LA)/2 (eq. (25)).
Vec4 chain_from_phi(double xf, double phi) {
  const double c = std::asin((xf - kLB) / kL);  // θ_RA at φ = 0
  auto f = [&](double t) {
    const Vec4 th = chain_from_theta_ra(xf, t);
    return 0.5 * (th[0] - th[3]) - phi;
  };
  // φ increases with θ_RA; scan out from the guess in small steps (far out the chain cannot close).
  double lo = phi + c, hi = phi + c;
  for (int i = 0; i < 400 && !(f(lo) < 0.0); ++i) lo -= 0.005;
  for (int i = 0; i < 400 && !(f(hi) > 0.0); ++i) hi += 0.005;
  REQUIRE(f(lo) < 0.0);
  REQUIRE(f(hi) > 0.0);
  for (int i = 0; i < 200 && hi - lo > 0.0; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (f(mid) < 0.0 ? lo : hi) = mid;
  }
  return chain_from_theta_ra(xf, 0.5 * (lo + hi));
}

// ---------------------------------------------------------------------------------------------
zmpctl::PluginPtr<zmpctl::ControlLaw> make_law(const nlohmann::json& params) {
  return zmpctl::test::registry().create<zmpctl::ControlLaw>("cop_weight_shift", params, "test", "/law");
}

nlohmann::json robot_json(const char* name) {
  std::ifstream in(zmpctl::test::source_path(std::string("configs/robots/") + name + ".json"));
  return nlohmann::json::parse(in);
}

zmpctl::RobotModel robot(const char* name) {
  return zmpctl::RobotModel::from_json(robot_json(name), std::string(name) + ".json");
}

std::array<std::size_t, 4> chain_joints(const zmpctl::RobotModel& m) {
  return {m.joint_index("right_ankle"), m.joint_index("right_hip"), m.joint_index("left_hip"),
          m.joint_index("left_ankle")};
}

/// A State at posture θ = [RA, RH, LH, LA] with φ, φ' from eq. (25)/(28).
zmpctl::State state_at(const std::array<std::size_t, 4>& j, const Vec4& theta, const Vec4& theta_dot, double cop_m,
                       bool cop_valid = true) {
  zmpctl::State s;
  for (std::size_t k = 0; k < 4; ++k) {
    s.theta_rad[j[k]] = theta[k];
    s.theta_dot_radps[j[k]] = theta_dot[k];
  }
  s.phi_rad = 0.5 * (theta[0] - theta[3]);
  s.phi_dot_radps = 0.5 * (theta_dot[0] - theta_dot[3]);
  s.cop_m = cop_m;
  s.cop_valid = cop_valid;
  s.force_total_n = 49.05;
  return s;
}

Vec4 out4(const zmpctl::JointTorques& out, const std::array<std::size_t, 4>& j) {
  return {out.tau_nm[j[0]], out.tau_nm[j[1]], out.tau_nm[j[2]], out.tau_nm[j[3]]};
}

/// Parallelogram posture at sway φ (x_f = ℓ_B: legs parallel, body level, docs/model.md §2.4).
Vec4 parallelogram(double phi) { return {phi, kPi / 2 + phi, kPi / 2 - phi, -phi}; }

}  // namespace

// =============================================================================================
TEST_CASE("cop_weight_shift: descriptor and schema") {
  const auto& info = zmpctl::test::check_plugin_descriptor("cop_weight_shift", "law");
  const auto& props = info.params_schema["properties"];
  CHECK(props["kd"]["default"] == 5);
  CHECK(props["kp"]["default"] == 10);
  CHECK(props["kf"]["default"] == 100);
  CHECK(props["distribution"]["default"] == "hip_weighted");
  CHECK(props["w_min"]["default"] == 0.02);
}

TEST_CASE("cop_weight_shift: Jacobian (33)-(36) vs finite differences of the closed chain") {
  const double h = 1e-5;
  double worst_overall = 0.0;
  for (double xf : {0.07, 0.10}) {
    const ws::Geometry g{kLB, kL, xf};
    double worst = 0.0;
    for (double phi : {0.0, 0.2, -0.3, 0.5}) {
      INFO("x_f = " << xf << ", phi = " << phi);
      const Vec4 th = chain_from_phi(xf, phi);
      // The independent solution satisfies (25) and the angle-sum closure (29).
      CHECK(0.5 * (th[0] - th[3]) == doctest::Approx(phi).epsilon(1e-13));
      CHECK(std::abs(-th[0] + th[1] + th[2] - th[3] - kPi) < 1e-12);
      const Vec4 plus = chain_from_phi(xf, phi + h), minus = chain_from_phi(xf, phi - h);
      const Vec4 jac = ws::jacobian(g, th);
      for (std::size_t k = 0; k < 4; ++k) {
        const double fd = (plus[k] - minus[k]) / (2.0 * h);
        worst = std::max(worst, std::abs(fd - jac[k]));
      }
      // (28): J_RA − J_LA = 2; (30): −J_RA + J_RH + J_LH − J_LA = 0.
      CHECK(jac[0] - jac[3] == doctest::Approx(2.0).epsilon(1e-14));
      CHECK(std::abs(-jac[0] + jac[1] + jac[2] - jac[3]) < 1e-14);
      if (xf == 0.07)
        for (std::size_t k = 0; k < 4; ++k) CHECK(jac[k] == doctest::Approx(k < 2 ? 1.0 : -1.0).epsilon(1e-12));
    }
    MESSAGE("x_f = " << xf << ": max |J - finite difference| over phi in {0, 0.2, -0.3, 0.5} = " << worst
                     << " (docs/model.md 2.4: <= 4e-10)");
    CHECK(worst < 1e-8);
    worst_overall = std::max(worst_overall, worst);
  }
  // docs/model.md §2.4 worked values, x_f = 0.10 at φ = 0.
  const Vec4 th = chain_from_phi(0.10, 0.0);
  CHECK(th[0] == doctest::Approx(0.150568).epsilon(1e-6));
  CHECK(th[1] == doctest::Approx(1.721365).epsilon(1e-6));
  CHECK(th[2] == doctest::Approx(1.721365).epsilon(1e-6));
  CHECK(th[3] == doctest::Approx(0.150568).epsilon(1e-6));
  const Vec4 jac = ws::jacobian(ws::Geometry{kLB, kL, 0.10}, th);
  const Vec4 model_j = {1.0, 1.428571, -1.428571, -1.0};
  for (std::size_t k = 0; k < 4; ++k) CHECK(jac[k] == doctest::Approx(model_j[k]).epsilon(1e-6));
  MESSAGE("x_f = 0.10, phi = 0: J = [" << jac[0] << ", " << jac[1] << ", " << jac[2] << ", " << jac[3] << "]");
}

TEST_CASE("cop_weight_shift: HIPW and the pseudo-inverse vs docs/model.md 3.2 at the D1 posture") {
  const ws::Geometry g{kLB, kL, 0.07};
  const Vec4 th = {0.339837, 1.910633, 1.230959, -0.339837};  // D1 settled posture
  const double tau_phi = -2.4525, p_d = 0.05;
  const Vec4 jac = ws::jacobian(g, th);

  const Vec4 mp = ws::pseudo_inverse(jac, tau_phi);
  for (std::size_t k = 0; k < 4; ++k)
    CHECK(mp[k] == doctest::Approx((k < 2 ? 1.0 : -1.0) * tau_phi / 4.0).epsilon(1e-5));
  CHECK(ws::generalised_force(jac, mp) == doctest::Approx(tau_phi).epsilon(1e-13));

  const auto w = ws::hip_weights(0.07, p_d, 0.02);
  CHECK(w.right == doctest::Approx(0.02 / 0.14).epsilon(1e-14));
  CHECK(w.left == doctest::Approx(0.12 / 0.14).epsilon(1e-14));
  const Vec4 hipw = ws::hip_weighted(jac, tau_phi, w);
  CHECK(hipw[0] == 0.0);
  CHECK(hipw[3] == 0.0);
  CHECK(ws::generalised_force(jac, hipw) == doctest::Approx(tau_phi).epsilon(1e-13));
  // Parallelogram: J_RH = 1, J_LH = −1, so |τ_RH| : |τ_LH| = w_R : w_L = 1 : 6.
  CHECK(std::abs(hipw[1] / hipw[2]) == doctest::Approx(w.right / w.left).epsilon(1e-5));
  CHECK(hipw[1] == doctest::Approx(w.right * tau_phi).epsilon(1e-5));
  CHECK(hipw[2] == doctest::Approx(-w.left * tau_phi).epsilon(1e-5));
  MESSAGE("D1: pseudo-inverse tau = [" << mp[0] << ", " << mp[1] << ", " << mp[2] << ", " << mp[3] << "], HIPW tau = ["
                                       << hipw[0] << ", " << hipw[1] << ", " << hipw[2] << ", " << hipw[3] << "]");

  // The weights clip at w_min beyond the feet, and both solutions satisfy (37) on the trapezoid
  // too; the pseudo-inverse is the minimum-norm one.
  const auto clipped = ws::hip_weights(0.07, 0.10, 0.02);
  CHECK(clipped.right == 0.02);
  CHECK(clipped.left == 1.0);
  const ws::Geometry g10{kLB, kL, 0.10};
  for (double phi : {-0.3, 0.0, 0.344698, 0.5}) {
    const Vec4 t10 = chain_from_phi(0.10, phi);
    const Vec4 j10 = ws::jacobian(g10, t10);
    for (double pd : {-0.05, 0.0, 0.05, 0.2}) {
      const Vec4 a = ws::pseudo_inverse(j10, 1.7);
      const Vec4 b = ws::hip_weighted(j10, 1.7, ws::hip_weights(0.10, pd, 0.02));
      CHECK(ws::generalised_force(j10, a) == doctest::Approx(1.7).epsilon(1e-13));
      CHECK(ws::generalised_force(j10, b) == doctest::Approx(1.7).epsilon(1e-13));
      CHECK(ws::dot(a, a) <= ws::dot(b, b) * (1.0 + 1e-12));
    }
  }
}

// =============================================================================================
TEST_CASE("cop_weight_shift: integrator sign, HIPW split and cop_valid hold (biped5_xf07)") {
  const auto model = robot("biped5_xf07");
  const zmpctl::Environment env;
  const auto j = chain_joints(model);
  const double dt = 1e-3;
  auto law = make_law(nlohmann::json::object());
  law->configure(zmpctl::SetupContext{model, env, dt, "test", "/law"}, j);
  REQUIRE(law->reference_names().size() == 1);
  CHECK(law->reference_names()[0] == "cop");

  // Upright, at rest, P = 20 mm left of P_d = 0: τ_f' = P_d − P < 0, so τ_φ = K_f τ_f falls.
  const Vec4 th = parallelogram(0.0), zero{};
  zmpctl::State s = state_at(j, th, zero, 0.02);
  zmpctl::JointTorques previous, out;
  law->start(s, previous);
  const std::array<zmpctl::RefSample, 1> ref{{{0.0, 0.0}}};
  double last = 1.0;
  for (int k = 0; k <= 1000; ++k) {
    out = {};
    REQUIRE(law->update(s, ref, out) == zmpctl::Status::ok);
    const Vec4 tau = out4(out, j);
    const double tau_phi = tau[0] + tau[1] - tau[2] - tau[3];  // Jᵀτ with J = [1, 1, −1, −1]
    CHECK(tau_phi == doctest::Approx(-100.0 * 0.02 * k * dt).epsilon(1e-9));
    if (k > 0) CHECK(tau_phi < last);
    last = tau_phi;
    // HIPW with P_d = 0: w_R = w_L, ankles free, hips split evenly.
    CHECK(tau[0] == 0.0);
    CHECK(tau[3] == 0.0);
    CHECK(tau[1] == doctest::Approx(0.5 * tau_phi).epsilon(1e-12));
    CHECK(tau[2] == doctest::Approx(-0.5 * tau_phi).epsilon(1e-12));
    for (std::size_t i = 0; i < 4; ++i) CHECK(out.driven[j[i]]);
  }
  MESSAGE("P - P_d = +20 mm for 1 s: tau_phi = " << last << " N m (expected -2.0)");
  CHECK(last == doctest::Approx(-2.0).epsilon(1e-9));

  // CoP invalid: the integrator holds.
  s.cop_valid = false;
  for (int k = 0; k < 100; ++k) REQUIRE(law->update(s, ref, out) == zmpctl::Status::ok);
  const Vec4 held = out4(out, j);
  CHECK(held[1] - held[2] == doctest::Approx(last - 100.0 * 0.02 * dt).epsilon(1e-9));
  s.cop_valid = true;

  // P < P_d: the opposite sign.
  auto law2 = make_law({{"distribution", "pseudo_inverse"}});
  law2->configure(zmpctl::SetupContext{model, env, dt, "test", "/law"}, j);
  zmpctl::State s2 = state_at(j, th, zero, -0.01);
  law2->start(s2, previous);
  const std::array<zmpctl::RefSample, 1> ref2{{{0.03, 0.0}}};
  for (int k = 0; k < 500; ++k) REQUIRE(law2->update(s2, ref2, out) == zmpctl::Status::ok);
  const Vec4 tau = out4(out, j);
  const double tau_phi = tau[0] + tau[1] - tau[2] - tau[3];
  CHECK(tau_phi == doctest::Approx(100.0 * 0.04 * 499 * dt).epsilon(1e-9));
  for (std::size_t i = 0; i < 4; ++i) CHECK(tau[i] == doctest::Approx((i < 2 ? 0.25 : -0.25) * tau_phi).epsilon(1e-12));
}

TEST_CASE("cop_weight_shift: geometry from the trapezoid model biped5_xf10") {
  // Reference pose of biped5_xf10 is the φ = 0 posture of docs/model.md §2.4, where
  // J = [1, 1.428571, −1.428571, −1]; x_f = 0.10 enters the HIPW weights.
  const auto model = robot("biped5_xf10");
  const zmpctl::Environment env;
  const auto j = chain_joints(model);
  const Vec4 th = {0.150568272777, 1.721364599572, 1.721364599572, 0.150568272777};
  const Vec4 jm = {1.0, 1.0 / 0.7, -1.0 / 0.7, -1.0};  // 1.428571 = 2·(J1 − J2)/(J1 + J3) here
  const double jj = 1.0 + 2.0 / 0.49 + 1.0;
  zmpctl::JointTorques previous, out;
  const std::array<zmpctl::RefSample, 1> ref{{{0.05, 0.0}}};
  {
    auto law = make_law({{"distribution", "pseudo_inverse"}, {"kd", 0.0}, {"kp", 0.0}, {"kf", 1.0}});
    law->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, j);
    zmpctl::State s = state_at(j, th, Vec4{}, 0.0);
    // previous τ chosen so that Jᵀτ_prev = 0.8: the start latches τ_f = 0.8/K_f.
    previous = {};
    previous.tau_nm[j[0]] = 0.8;
    law->start(s, previous);
    REQUIRE(law->update(s, ref, out) == zmpctl::Status::ok);
    const Vec4 tau = out4(out, j);
    for (std::size_t k = 0; k < 4; ++k) CHECK(tau[k] == doctest::Approx(jm[k] * 0.8 / jj).epsilon(1e-6));
  }
  {
    auto law = make_law({{"kd", 0.0}, {"kp", 0.0}, {"kf", 1.0}});
    law->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, j);
    zmpctl::State s = state_at(j, th, Vec4{}, 0.0);
    law->start(s, previous);
    REQUIRE(law->update(s, ref, out) == zmpctl::Status::ok);
    const Vec4 tau = out4(out, j);
    const double wr = 0.25, wl = 0.75;  // (x_f ∓ P_d)/(2 x_f) with x_f = 0.10, P_d = 0.05
    const double d = wr * jm[1] * jm[1] + wl * jm[2] * jm[2];
    CHECK(tau[0] == 0.0);
    CHECK(tau[3] == 0.0);
    CHECK(tau[1] == doctest::Approx(wr * jm[1] * 0.8 / d).epsilon(1e-6));
    CHECK(tau[2] == doctest::Approx(wl * jm[2] * 0.8 / d).epsilon(1e-6));
  }
}

TEST_CASE("cop_weight_shift: bumpless start keeps tau_phi continuous") {
  const auto model = robot("biped5_xf10");
  const zmpctl::Environment env;
  const auto j = chain_joints(model);
  const double dt = 1e-3;
  const ws::Geometry g{kLB, kL, 0.10};
  const Vec4 th = chain_from_phi(0.10, 0.31);
  const Vec4 jac = ws::jacobian(g, th);
  const double phi_dot = 0.12;
  Vec4 th_dot;
  for (std::size_t k = 0; k < 4; ++k) th_dot[k] = jac[k] * phi_dot;  // eq. (27)
  const zmpctl::State s = state_at(j, th, th_dot, 0.031);
  zmpctl::JointTorques previous;
  const Vec4 prev = {0.3, -0.7, 1.1, 0.2};
  for (std::size_t k = 0; k < 4; ++k) previous.tau_nm[j[k]] = prev[k];
  const double tau_phi_prev = ws::generalised_force(jac, prev);
  const std::array<zmpctl::RefSample, 1> ref{{{0.04, 0.008}}};

  for (const char* dist : {"hip_weighted", "pseudo_inverse", "gravity_loaded"}) {
    INFO(std::string(dist));
    auto law = make_law({{"distribution", dist}});
    law->configure(zmpctl::SetupContext{model, env, dt, "test", "/law"}, j);
    law->start(s, previous);
    zmpctl::JointTorques out;
    REQUIRE(law->update(s, ref, out) == zmpctl::Status::ok);
    const double tau_phi0 = ws::generalised_force(jac, out4(out, j));
    CHECK(tau_phi0 == doctest::Approx(tau_phi_prev).epsilon(1e-12));
    // Next tick, same state: only the integrator moved, by (P_d − P)·dt.
    REQUIRE(law->update(s, ref, out) == zmpctl::Status::ok);
    const double tau_phi1 = ws::generalised_force(jac, out4(out, j));
    CHECK(tau_phi1 - tau_phi0 == doctest::Approx(100.0 * (0.04 - 0.031) * dt).epsilon(1e-9));
    MESSAGE(std::string(dist) << ": tau_phi before the switch " << tau_phi_prev << ", first tick " << tau_phi0);
  }
  // K_f = 0 (no integrator): continuity through φ_d instead.
  auto law = make_law({{"kf", 0.0}});
  law->configure(zmpctl::SetupContext{model, env, dt, "test", "/law"}, j);
  law->start(s, previous);
  zmpctl::JointTorques out;
  REQUIRE(law->update(s, ref, out) == zmpctl::Status::ok);
  CHECK(ws::generalised_force(jac, out4(out, j)) == doctest::Approx(tau_phi_prev).epsilon(1e-12));
  // Update before start is refused.
  auto fresh = make_law(nlohmann::json::object());
  fresh->configure(zmpctl::SetupContext{model, env, dt, "test", "/law"}, j);
  CHECK(fresh->update(s, ref, out) == zmpctl::Status::not_configured);
}

TEST_CASE("cop_weight_shift: refusals name the file and pointer") {
  const auto model = robot("biped5_xf07");
  const zmpctl::Environment env;
  const zmpctl::SetupContext ctx{model, env, 1e-3, "scenario.json", "/phases/ds/laws/0"};
  const auto j = chain_joints(model);
  auto expect_issue = [&](const zmpctl::RobotModel& m, std::span<const std::size_t> joints, const std::string& pointer,
                          const std::string& text) {
    auto law = make_law(nlohmann::json::object());
    const zmpctl::SetupContext c{m, env, 1e-3, "scenario.json", "/phases/ds/laws/0"};
    try {
      law->configure(c, joints);
      FAIL("expected a ConfigError");
    } catch (const zmpctl::ConfigError& e) {
      REQUIRE(!e.issues().empty());
      const auto& i = e.issues()[0];
      CHECK(i.file == "scenario.json");
      CHECK(i.pointer == pointer);
      const std::string all = e.what();
      CHECK(all.find(text) != std::string::npos);
      MESSAGE(all);
    }
  };
  const std::array<std::size_t, 3> three{j[0], j[1], j[2]};
  expect_issue(model, three, "/phases/ds/laws/0/joints", "exactly four joints");
  const std::array<std::size_t, 4> mixed{j[3], j[1], j[2], j[0]};
  expect_issue(model, mixed, "/phases/ds/laws/0/joints", "share no link");
  const std::array<std::size_t, 4> shuffled{j[0], j[2], j[1], j[3]};
  expect_issue(model, shuffled, "/phases/ds/laws/0/joints", "share no link");

  // A robot file whose right hip has the wrong angle_sign: the closure check names it.
  auto doc = robot_json("biped5_xf07");
  for (auto& jt : doc["joints"])
    if (jt["name"] == "right_hip") jt["angle_sign"] = -1;
  const auto flipped = zmpctl::RobotModel::from_json(doc, "flipped.json");
  expect_issue(flipped, chain_joints(flipped), "/phases/ds/laws/0/joints", "\"right_hip\" looks inverted");
  // ... and one whose left ankle offset is not the paper's angle.
  auto doc2 = robot_json("biped5_xf10");
  for (auto& jt : doc2["joints"])
    if (jt["name"] == "left_ankle") jt["angle_offset_rad"] = 0.0;
  const auto offset = zmpctl::RobotModel::from_json(doc2, "offset.json");
  expect_issue(offset, chain_joints(offset), "/phases/ds/laws/0/joints/3", "angle_offset_rad");

  // The paper-convention models are accepted; so is the test model rooted at the body.
  auto ok = make_law(nlohmann::json::object());
  CHECK_NOTHROW(ok->configure(ctx, j));
  const auto xf10 = robot("biped5_xf10");
  CHECK_NOTHROW(ok->configure(zmpctl::SetupContext{xf10, env, 1e-3, "s", "/l"}, chain_joints(xf10)));
  // Other parent/child directions (rooted at the body, docs/model.md 2.2 hinge table, other column).
  const auto body_rooted = zmpctl::RobotModel::from_json(zmpctl::test::five_link_json(), "five_link_test.json");
  CHECK_NOTHROW(ok->configure(zmpctl::SetupContext{body_rooted, env, 1e-3, "s", "/l"}, chain_joints(body_rooted)));
  // Parameters outside the schema are refused by the loader.
  CHECK_THROWS_AS(make_law({{"distribution", "pinv"}}), zmpctl::ConfigError);
  CHECK_THROWS_AS(make_law({{"w_min", 0.0}}), zmpctl::ConfigError);
  CHECK_THROWS_AS(make_law({{"kpp", 1.0}}), zmpctl::ConfigError);
}

TEST_CASE("cop_weight_shift: update() allocates nothing") {
  const auto model = robot("biped5_xf10");
  const zmpctl::Environment env;
  const auto j = chain_joints(model);
  for (const char* dist : {"hip_weighted", "pseudo_inverse", "gravity_loaded"}) {
    auto law = make_law({{"distribution", dist}});
    law->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, j);
    zmpctl::State s = state_at(j, chain_from_phi(0.10, 0.1), Vec4{}, 0.01);
    zmpctl::JointTorques out, previous;
    law->start(s, previous);
    std::array<zmpctl::RefSample, 1> ref{};
    double sum = 0.0;
    zmpctl::test::AllocationCounter alloc;
    for (int k = 0; k < 10000; ++k) {
      ref[0].value = 0.05 * std::min(k * 1e-3 / 5.0, 1.0);
      s.theta_rad[j[1]] = 1.8 + 1e-3 * std::sin(1e-3 * k);
      s.cop_valid = (k % 7) != 0;
      (void)law->update(s, ref, out);
      sum += out.tau_nm[j[1]];
    }
    CHECK(alloc.count() == 0);
    CHECK(std::isfinite(sum));
  }
}

// =============================================================================================
namespace {

/// Reduced 1-DoF model of the welded parallelogram (x_f = ℓ_B) in φ, written here from the
/// mechanics (docs/model.md §2.1, §3.1, §3.3): legs of mass m, CoM at ℓ, I_c = mL²/12; body M translating
/// on a circle of radius L; massless feet; tilted gravity g·(−sin α, −cos α).
///   M_φ φ'' = K sin(φ − α) + τ_φ,   M_φ = M L² + 2(I_c + mℓ²),   K = (2mℓ + M L) g
///   P·F_all = −τ_φ (angular momentum about the ankle midpoint),
///   F_all = (2m + M) g cos α − (K/g)(sin φ φ'' + cos φ φ'²).
struct ParallelogramPlant {
  double alpha = 0.0;
  static constexpr double m = 1.25, M = 2.5, ell = 0.10, g = 9.81;
  static constexpr double Ic = m * kL * kL / 12.0;
  static constexpr double Mphi = M * kL * kL + 2.0 * (Ic + m * ell * ell);
  static constexpr double K = (2.0 * m * ell + M * kL) * g;
  double accel(double phi, double tau_phi) const { return (K * std::sin(phi - alpha) + tau_phi) / Mphi; }
  double cop(double phi, double phi_dot, double tau_phi) const {
    const double f_all = (2.0 * m + M) * g * std::cos(alpha) -
                         (K / g) * (std::sin(phi) * accel(phi, tau_phi) + std::cos(phi) * phi_dot * phi_dot);
    return -tau_phi / f_all;
  }
};

struct Sample {
  double t, phi, p_mm;
};

struct LoopResult {
  std::vector<Sample> samples;
  double t_lift = -1.0;  // first time P >= 38 mm
  double p_max_mm = -1e9, t_p_max = 0.0;
  double tau_phi_end = 0.0;
};

LoopResult run_ds_loop(double alpha, double dt, const std::vector<double>& times, double t_end) {
  const auto model = robot("biped5_xf07");
  zmpctl::Environment env;
  env.slope_rad = alpha;
  const auto j = chain_joints(model);
  auto law = make_law(nlohmann::json::object());  // paper gains, HIPW
  law->configure(zmpctl::SetupContext{model, env, dt, "test", "/law"}, j);
  const ParallelogramPlant plant{alpha};
  // Start at rest, balanced: φ0 = α, P = 0, τ_f0 = 0 (docs/model.md §3.3).
  double phi = alpha, phi_dot = 0.0, tau_phi_applied = 0.0, t = 0.0;
  auto state = [&] {
    zmpctl::State s;
    const Vec4 th = parallelogram(phi);
    const Vec4 th_dot = {phi_dot, phi_dot, -phi_dot, -phi_dot};
    s = state_at(j, th, th_dot, plant.cop(phi, phi_dot, tau_phi_applied));
    s.t_s = t;
    return s;
  };
  zmpctl::JointTorques previous, out;
  law->start(state(), previous);
  LoopResult r;
  std::size_t next = 0;
  const int substeps = 10;
  while (t < t_end - 0.5 * dt) {
    const zmpctl::State s = state();
    const double p_mm = 1e3 * s.cop_m;
    if (r.t_lift < 0.0 && p_mm >= 38.0) r.t_lift = t;
    if (p_mm > r.p_max_mm) {
      r.p_max_mm = p_mm;
      r.t_p_max = t;
    }
    if (next < times.size() && t >= times[next] - 0.5 * dt) {
      r.samples.push_back({t, phi, p_mm});
      ++next;
    }
    const std::array<zmpctl::RefSample, 1> ref{{{0.05 * std::min(t / 5.0, 1.0), t < 5.0 ? 0.01 : 0.0}}};
    out = {};
    REQUIRE(law->update(s, ref, out) == zmpctl::Status::ok);
    const Vec4 tau = out4(out, j);
    tau_phi_applied = tau[0] + tau[1] - tau[2] - tau[3];  // Jᵀτ, J ≡ [1, 1, −1, −1]
    // RK4 with the torque held over the control period.
    const double h = dt / substeps;
    for (int k = 0; k < substeps; ++k) {
      auto f = [&](double x, double v) { return std::array<double, 2>{v, plant.accel(x, tau_phi_applied)}; };
      const auto k1 = f(phi, phi_dot);
      const auto k2 = f(phi + 0.5 * h * k1[0], phi_dot + 0.5 * h * k1[1]);
      const auto k3 = f(phi + 0.5 * h * k2[0], phi_dot + 0.5 * h * k2[1]);
      const auto k4 = f(phi + h * k3[0], phi_dot + h * k3[1]);
      phi += h / 6.0 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
      phi_dot += h / 6.0 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
    }
    t += dt;
  }
  r.samples.push_back({t, phi, 1e3 * plant.cop(phi, phi_dot, tau_phi_applied)});
  r.tau_phi_end = tau_phi_applied;
  return r;
}

}  // namespace

TEST_CASE("cop_weight_shift: closed loop on the reduced parallelogram plant vs docs/model.md D1/D2") {
  struct Case {
    const char* name;
    double alpha, phi_end, tau_phi_end, t_lift, p_max, t_p_max;
    std::vector<std::array<double, 2>> ref;  // (φ, P mm) at t = 1, 2.5, 4, 5, 6, 7.5, 10, 15, 20 s
  };
  const std::vector<double> times = {1, 2.5, 4, 5, 6, 7.5, 10, 15, 20};
  const std::vector<Case> cases = {{"D1",
                                    0.0,
                                    0.339837,
                                    -2.4525,
                                    4.150,
                                    55.35,
                                    6.10,
                                    {{0.0254, 3.55},
                                     {0.1722, 25.87},
                                     {0.2496, 36.97},
                                     {0.3159, 46.55},
                                     {0.3754, 55.27},
                                     {0.3252, 47.77},
                                     {0.3517, 51.74},
                                     {0.3375, 49.65},
                                     {0.3399, 50.01}}},
                                   {"D2",
                                    0.2,
                                    0.532798,
                                    -2.4036,
                                    4.160,
                                    55.40,
                                    6.08,
                                    {{0.2253, 3.62},
                                     {0.3694, 25.97},
                                     {0.4439, 36.88},
                                     {0.5104, 46.72},
                                     {0.5682, 55.35},
                                     {0.5170, 47.55},
                                     {0.5442, 51.71},
                                     {0.5301, 49.59},
                                     {0.5331, 50.04}}}};
  for (const Case& c : cases) {
    INFO(std::string(c.name));
    const LoopResult r = run_ds_loop(c.alpha, 1e-3, times, 40.0);
    REQUIRE(r.samples.size() == times.size() + 1);
    double worst_phi = 0.0, worst_p = 0.0;
    for (std::size_t k = 0; k < times.size(); ++k) {
      worst_phi = std::max(worst_phi, std::abs(r.samples[k].phi - c.ref[k][0]));
      worst_p = std::max(worst_p, std::abs(r.samples[k].p_mm - c.ref[k][1]));
    }
    const Sample& end = r.samples.back();
    MESSAGE(std::string(c.name) << " (control period 1 ms): max |phi - MODEL| = " << worst_phi
                                << " rad, max |P - MODEL| = " << worst_p
                                << " mm over the 9 samples; phi(40 s) = " << end.phi << " (MODEL " << c.phi_end
                                << "), P(40 s) = " << end.p_mm << " mm, tau_phi(40 s) = " << r.tau_phi_end << " (MODEL "
                                << c.tau_phi_end << "), P >= 38 mm at " << r.t_lift << " s (MODEL " << c.t_lift
                                << "), P_max = " << r.p_max_mm << " mm at " << r.t_p_max << " s (MODEL " << c.p_max
                                << " at " << c.t_p_max << ")");
    CHECK(worst_phi < 2e-3);
    CHECK(worst_p < 0.3);
    CHECK(end.phi == doctest::Approx(c.phi_end).epsilon(1e-5));
    CHECK(end.p_mm == doctest::Approx(50.0).epsilon(1e-5));
    CHECK(r.tau_phi_end == doctest::Approx(c.tau_phi_end).epsilon(2e-4));
    CHECK(std::abs(r.t_lift - c.t_lift) < 0.02);
    CHECK(std::abs(r.p_max_mm - c.p_max) < 0.3);
    CHECK(std::abs(r.t_p_max - c.t_p_max) < 0.05);
  }
}

TEST_CASE("cop_weight_shift: the mirrored joint list [LA, LH, RH, RA] drives the same chain") {
  // A mirrored phase template swaps "left" and "right" in the joint list; the law works in the
  // ground frame, so both listings must give identical torques per joint.
  const auto model = robot("biped5_xf10");
  const zmpctl::Environment env;
  const auto j = chain_joints(model);
  const std::array<std::size_t, 4> mirrored{j[3], j[2], j[1], j[0]};
  const Vec4 th = chain_from_phi(0.10, -0.2);
  const zmpctl::State s = state_at(j, th, Vec4{0.01, 0.02, -0.03, -0.01}, -0.012);
  zmpctl::JointTorques previous;
  for (std::size_t k = 0; k < 4; ++k) previous.tau_nm[j[k]] = 0.1 * static_cast<double>(k + 1);
  const std::array<zmpctl::RefSample, 1> ref{{{-0.05, -0.01}}};
  for (const char* dist : {"hip_weighted", "pseudo_inverse", "gravity_loaded"}) {
    INFO(std::string(dist));
    auto a = make_law({{"distribution", dist}});
    auto b = make_law({{"distribution", dist}});
    a->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, j);
    b->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, mirrored);
    a->start(s, previous);
    b->start(s, previous);
    for (int tick = 0; tick < 3; ++tick) {
      zmpctl::JointTorques oa, ob;
      REQUIRE(a->update(s, ref, oa) == zmpctl::Status::ok);
      REQUIRE(b->update(s, ref, ob) == zmpctl::Status::ok);
      for (std::size_t k = 0; k < zmpctl::kMaxJoints; ++k) {
        CHECK(oa.tau_nm[k] == ob.tau_nm[k]);
        CHECK(oa.driven[k] == ob.driven[k]);
      }
    }
  }
}

TEST_CASE(
    "cop_weight_shift: a run starts from the generalised force that holds the robot at rest (docs/model.md 3.3 D4)") {
  // D4 (x_f = 0.10, α = 0.2) at t = 0: φ0 = α, the balanced posture of ds_timeseries_xf10_a2.csv
  // row 0, and τ_f0 = −Q_φ(φ0)/K_f = −5.256272e-4 with K_f = 100, i.e. τ_φ0 = −0.05256272 N·m.
  // With nothing applied before (zero previous torques, no joint driven), the law's first τ_φ
  // (K_p = K_d = 0 so that τ_φ = K_f τ_f) must be that holding value, by eq. (37) Jᵀτ = τ_φ.
  // The robot's 20 g feet do not change it: the welded left foot does not move along J.
  const auto model = robot("biped5_xf10");
  zmpctl::Environment env;
  env.slope_rad = 0.2;
  const auto j = chain_joints(model);
  const Vec4 th = {0.3550458970765825, 2.013610865701998, 1.438073582040960, -0.04495410292341742};
  auto law = make_law({{"kd", 0.0}, {"kp", 0.0}, {"kf", 100.0}});
  law->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, j);
  zmpctl::State s = state_at(j, th, Vec4{}, 0.0);
  zmpctl::JointTorques previous{}, out{};
  law->start(s, previous);
  const std::array<zmpctl::RefSample, 1> ref{{{0.0, 0.0}}};
  REQUIRE(law->update(s, ref, out) == zmpctl::Status::ok);
  const Vec4 tau = out4(out, j);
  const Vec4 jac = ws::jacobian(ws::Geometry{kLB, kL, 0.10}, th);
  double tau_phi = 0.0;
  for (std::size_t k = 0; k < 4; ++k) tau_phi += jac[k] * tau[k];
  MESSAGE("tau_phi at the start: " << tau_phi << " N m (docs/model.md: " << 100.0 * -5.256272024242117e-4 << ")");
  CHECK(tau_phi == doctest::Approx(100.0 * -5.256272024242117e-4).epsilon(1e-4));
  // And a later phase entry (something applied before) continues from what was applied.
  zmpctl::JointTorques applied{};
  applied.tau_nm[j[0]] = 0.3;
  applied.driven[j[0]] = true;
  law->start(s, applied);
  REQUIRE(law->update(s, ref, out) == zmpctl::Status::ok);
  CHECK(out4(out, j)[0] * jac[0] + out4(out, j)[1] * jac[1] + out4(out, j)[2] * jac[2] + out4(out, j)[3] * jac[3] ==
        doctest::Approx(jac[0] * 0.3).epsilon(1e-9));
}

// =============================================================================================
// Closed-chain statics of the 5-link chain standing still, written here from the free-body
// diagrams of the three moving links (docs/model.md §2.1, §2.2 sign conventions), independent of
// the plugin's forward kinematics and of weight_shift_math.hpp's statics: the test's own
// geometry (chain_from_phi), masses of docs/model.md §2.1 (legs 1.25 kg with the CoM at mid-leg,
// body 2.5 kg at mid-hips, feet 0.02 kg at the ankles).
namespace {

struct Statics {
  P2 ground_r, ground_l;              ///< ground reaction on each foot, N
  double body_moment_nm;              ///< residual of the left leg's moment balance (0 when τ can hold the chain)
  double cop_foot_r_m, cop_foot_l_m;  ///< each foot's own CoP, x in m
};

struct Chain {
  P2 ra, rh, lh, la, cr, cl, cb;
};

Chain chain_points(double xf, const Vec4& th) {
  Chain c;
  c.ra = {-xf, 0.0};
  c.la = {xf, 0.0};
  c.rh = {-xf + kL * std::sin(th[0]), kL * std::cos(th[0])};
  c.lh = {xf - kL * std::sin(th[3]), kL * std::cos(th[3])};
  c.cr = {0.5 * (c.ra.x + c.rh.x), 0.5 * (c.ra.y + c.rh.y)};
  c.cl = {0.5 * (c.la.x + c.lh.x), 0.5 * (c.la.y + c.lh.y)};
  c.cb = {0.5 * (c.rh.x + c.lh.x), 0.5 * (c.rh.y + c.lh.y)};
  return c;
}

constexpr double kMLeg = 1.25, kMBody = 2.5, kMFoot = 0.02;

P2 scale(double s, P2 a) { return {s * a.x, s * a.y}; }

/// Potential energy −Σ m g_vec·r at sway φ (feet do not move).
double potential_at(double xf, double phi, P2 g) {
  const Chain c = chain_points(xf, chain_from_phi(xf, phi));
  return -(kMLeg * (dot2(g, c.cr) + dot2(g, c.cl)) + kMBody * dot2(g, c.cb));
}

/// τ_φ that holds the chain at φ: dV/dφ (virtual work, eq. (37)), 4th-order central difference.
double holding_force(double xf, double phi, P2 g) {
  const double h = 1e-3;
  return (8.0 * (potential_at(xf, phi + h, g) - potential_at(xf, phi - h, g)) -
          (potential_at(xf, phi + 2 * h, g) - potential_at(xf, phi - 2 * h, g))) /
         (12.0 * h);
}

/// Static CoP x_G − y_G tan α of the whole robot, feet included (docs/model.md §2.5).
double static_cop(double xf, double phi, double alpha) {
  const Chain c = chain_points(xf, chain_from_phi(xf, phi));
  const double m_all = 2 * kMLeg + kMBody + 2 * kMFoot;
  const double xg = (kMLeg * (c.cr.x + c.cl.x) + kMBody * c.cb.x + kMFoot * (c.ra.x + c.la.x)) / m_all;
  const double yg = (kMLeg * (c.cr.y + c.cl.y) + kMBody * c.cb.y) / m_all;
  return xg - yg * std::tan(alpha);
}

/// The pin forces that the joint torques τ imply, unknowns x = (H_R, H_L), the forces of the body
/// on the legs: the right leg's moment balance about RA, the body's force and moment balances
/// (4 equations, by Gaussian elimination); the left leg's moment balance about LA is then the
/// residual, zero exactly when Jᵀτ is the holding force (the chain has one DoF).
/// CCW torques from the joints (docs/model.md §2.2): right leg −τ_RA − τ_RH, body τ_RH − τ_LH,
/// left leg τ_LA + τ_LH, right foot +τ_RA, left foot −τ_LA.
Statics solve_statics(double xf, const Vec4& th, const Vec4& tau, P2 g) {
  const Chain c = chain_points(xf, th);
  const P2 wl = scale(kMLeg, g), wb = scale(kMBody, g), wf = scale(kMFoot, g);
  const P2 dr = sub(c.rh, c.ra), dl = sub(c.lh, c.la), e = sub(c.lh, c.rh);
  // cross(d, H) = −d.y H.x + d.x H.y.
  double a[4][5] = {
      // right leg about RA: dr × H_R + (C_R − RA) × m g − τ_RA − τ_RH = 0
      {-dr.y, dr.x, 0.0, 0.0, -cross2(sub(c.cr, c.ra), wl) + tau[0] + tau[1]},
      // body forces −H_R − H_L + M g = 0
      {1.0, 0.0, 1.0, 0.0, wb.x},
      {0.0, 1.0, 0.0, 1.0, wb.y},
      // body about RH: (LH − RH) × (−H_L) + (C_B − RH) × M g + τ_RH − τ_LH = 0
      {0.0, 0.0, e.y, -e.x, -cross2(sub(c.cb, c.rh), wb) - tau[1] + tau[2]},
  };
  for (int col = 0; col < 4; ++col) {
    int piv = col;
    for (int r = col + 1; r < 4; ++r)
      if (std::abs(a[r][col]) > std::abs(a[piv][col])) piv = r;
    for (int k = 0; k < 5; ++k) std::swap(a[col][k], a[piv][k]);
    for (int r = 0; r < 4; ++r) {
      if (r == col) continue;
      const double f = a[r][col] / a[col][col];
      for (int k = 0; k < 5; ++k) a[r][k] -= f * a[col][k];
    }
  }
  const P2 hr{a[0][4] / a[0][0], a[1][4] / a[1][1]};
  const P2 hl{a[2][4] / a[2][2], a[3][4] / a[3][3]};
  Statics s;
  // left leg about LA: dl × H_L + (C_L − LA) × m g + τ_LA + τ_LH = 0
  s.body_moment_nm = cross2(dl, hl) + cross2(sub(c.cl, c.la), wl) + tau[3] + tau[2];
  // Foot on leg F = −H − m g; the foot: ground R − F + m_f g = 0 and moment ground + (±τ_A) = 0.
  const P2 fr = scale(-1.0, P2{hr.x + wl.x, hr.y + wl.y});
  const P2 fl = scale(-1.0, P2{hl.x + wl.x, hl.y + wl.y});
  s.ground_r = sub(fr, wf);
  s.ground_l = sub(fl, wf);
  // Ground moment about the ankle (contact at height 0): d N = −τ_RA (right), +τ_LA (left).
  s.cop_foot_r_m = c.ra.x - tau[0] / s.ground_r.y;
  s.cop_foot_l_m = c.la.x + tau[3] / s.ground_l.y;
  return s;
}

/// The law's output when it holds τ_φ = τ_hold (K_d = K_p = 0, K_f = 1, τ_φ from the previous
/// torques at start) at posture θ with CoP reference P_d.
Vec4 law_output(const zmpctl::RobotModel& model, const zmpctl::Environment& env, const char* dist, const Vec4& th,
                double tau_hold, double p_d) {
  const auto j = chain_joints(model);
  auto law = make_law({{"distribution", dist}, {"kd", 0.0}, {"kp", 0.0}, {"kf", 1.0}});
  law->configure(zmpctl::SetupContext{model, env, 1e-3, "test", "/law"}, j);
  const zmpctl::State s = state_at(j, th, Vec4{}, p_d);
  zmpctl::JointTorques previous, out;
  previous.tau_nm[j[0]] = tau_hold / ws::jacobian(ws::Geometry{}, th)[0];  // Jᵀτ_prev = τ_hold
  previous.driven[j[0]] = true;  // applied (also when 0): the start takes τ_φ from it
  law->start(s, previous);
  const std::array<zmpctl::RefSample, 1> ref{{{p_d, 0.0}}};
  REQUIRE(law->update(s, ref, out) == zmpctl::Status::ok);
  return out4(out, j);
}

}  // namespace

TEST_CASE("cop_weight_shift: gravity_loaded and HIPW vs the closed-chain statics of the standing robot") {
  struct Case {
    const char* robot;
    double xf;
    double alpha;
  };
  for (const Case rc :
       {Case{"biped5_xf07", 0.07, 0.0}, Case{"biped5_xf10", 0.10, 0.0}, Case{"biped5_xf10", 0.10, 0.2}}) {
    const auto model = robot(rc.robot);
    zmpctl::Environment env;
    env.slope_rad = rc.alpha;
    const P2 g{-9.81 * std::sin(rc.alpha), -9.81 * std::cos(rc.alpha)};
    const double m_all = 2 * kMLeg + kMBody + 2 * kMFoot;
    const P2 w_total = scale(m_all, g);
    for (const double phi : {rc.alpha - 0.25, rc.alpha - 0.1, rc.alpha, rc.alpha + 0.12, rc.alpha + 0.3}) {
      const std::string name = rc.robot;
      CAPTURE(name);
      CAPTURE(rc.alpha);
      CAPTURE(phi);
      const Vec4 th = chain_from_phi(rc.xf, phi);
      const double tau_hold = holding_force(rc.xf, phi, g);
      const Vec4 jac = ws::jacobian(ws::Geometry{0.07, 0.2, rc.xf}, th);
      const double p_static = static_cop(rc.xf, phi, rc.alpha);
      // P_d equal to the static CoP (the law's steady state, P = P_d), and two others.
      for (const double p_d : {p_static, p_static + 0.03, p_static - 0.05}) {
        CAPTURE(p_d);
        const bool at_rest = p_d == p_static;
        // Expected foot loads of P_d (the robot's feet carry W, split about the ankles at ±x_f).
        const double w_l = std::clamp((rc.xf + p_d) / (2 * rc.xf), 0.0, 1.0), w_r = 1.0 - w_l;
        const double w_l_static = (rc.xf + p_static) / (2 * rc.xf);
        for (const char* dist : {"gravity_loaded", "hip_weighted"}) {
          CAPTURE(dist);
          const Vec4 tau = law_output(model, env, dist, th, tau_hold, p_d);
          // Jᵀτ = τ_φ (eq. (37)), ankle torques 0 in both.
          CHECK(ws::dot(jac, tau) == doctest::Approx(tau_hold).epsilon(1e-12).scale(1.0));
          CHECK(tau[0] == 0.0);
          CHECK(tau[3] == 0.0);
          const Statics s = solve_statics(rc.xf, th, tau, g);
          // τ holds the chain: the last moment balance closes (so the reactions are the statics').
          CHECK(std::abs(s.body_moment_nm) < 1e-9);
          // Whole-robot balance: the reactions carry W.
          CHECK(s.ground_r.x + s.ground_l.x == doctest::Approx(-w_total.x).epsilon(1e-9).scale(1.0));
          CHECK(s.ground_r.y + s.ground_l.y == doctest::Approx(-w_total.y).epsilon(1e-9));
          // Zero ankle torque: each foot's CoP at its ankle, so the vertical split is the one the
          // static CoP sets (P_d can only set it where it equals the static CoP, docs/model.md §3.4).
          CHECK(s.cop_foot_r_m == doctest::Approx(-rc.xf).epsilon(1e-12));
          CHECK(s.ground_l.y == doctest::Approx(-w_l_static * w_total.y).epsilon(1e-9));
          if (std::string(dist) == "gravity_loaded" && at_rest) {
            // The statically consistent reactions: each foot carries the share P_d gives it, and
            // along the total load (same friction ratio on both feet: no squeeze on flat ground).
            CHECK(s.ground_l.y == doctest::Approx(-w_l * w_total.y).epsilon(1e-9));
            CHECK(s.ground_r.y == doctest::Approx(-w_r * w_total.y).epsilon(1e-9));
            CHECK(std::abs(s.ground_r.x + w_r * w_total.x) < 1e-9 * std::abs(w_total.y));
            CHECK(std::abs(s.ground_l.x + w_l * w_total.x) < 1e-9 * std::abs(w_total.y));
          }
          if (std::string(dist) == "hip_weighted" && at_rest)
            MESSAGE(name << " alpha " << rc.alpha << " phi " << phi << ": HIPW tau " << tau[1] << ", " << tau[2]
                         << " N m, ground R " << s.ground_r.x << ", " << s.ground_r.y << "  L " << s.ground_l.x << ", "
                         << s.ground_l.y << " N (squeeze beyond the load share " << s.ground_l.x + w_l * w_total.x
                         << " N)");
        }
      }
    }
  }
}

TEST_CASE("cop_weight_shift: gravity_loaded hip torques by hand on the upright parallelogram") {
  // biped5_xf07 (parallelogram), flat, at φ = 0.1: both legs tilted by φ toward +x, so for each
  // leg A − H = −L(sin φ, cos φ), C − H = (A − H)/2, and the foot pushes on the leg with
  // F_a = −w W + m_f g = (0, (w m_all − m_f) g) (eq. (S2)). By hand, eq. (S3):
  //   M = −L sin φ (w m_all − m_f) g + ½ L sin φ m g,   τ_RH = M_R, τ_LH = −M_L (eq. (S4)).
  // Given τ_φ = Jᵀτ_s the HIPW rest vanishes and the law must return τ_s itself.
  const auto model = robot("biped5_xf07");
  const zmpctl::Environment env;
  const double g = 9.81, m_all = 2 * kMLeg + kMBody + 2 * kMFoot;
  for (const double p_d : {0.0, 0.035, 0.07}) {
    const double phi = 0.1, w_r = (0.07 - p_d) / 0.14, w_l = 1.0 - w_r;
    const Vec4 th = parallelogram(phi);
    // τ_φ = Jᵀτ_s: τ = τ_s exactly (the HIPW rest is zero).
    const double m_r = -kL * std::sin(phi) * (w_r * m_all - kMFoot) * g + 0.5 * kL * std::sin(phi) * kMLeg * g;
    const double m_l = -kL * std::sin(phi) * (w_l * m_all - kMFoot) * g + 0.5 * kL * std::sin(phi) * kMLeg * g;
    const double tau_rh = m_r, tau_lh = -m_l;
    const Vec4 tau = law_output(model, env, "gravity_loaded", th, tau_rh - tau_lh, p_d);  // J = [1, 1, −1, −1]
    CAPTURE(p_d);
    CHECK(tau[1] == doctest::Approx(tau_rh).epsilon(1e-12));
    CHECK(tau[2] == doctest::Approx(tau_lh).epsilon(1e-12));
  }
}
