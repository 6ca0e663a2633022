// Conformance 1: small-amplitude pendulum period against the closed form.
#include <vector>

#include "conformance_support.hpp"

namespace zc = zmpctl::conformance;
using namespace zmpctl;

namespace {

// A bob of mass m hanging at d below a pivot on a welded foot (lifted to y = 1 m so that
// nothing touches the ground). Uniform-rod inertia about its CoM, as single_link_l010.
constexpr double kMass = 2.5, kDist = 0.2, kInertiaCom = 0.033333333333333333, kG = 9.81;

RobotModel pendulum_model() {
  const auto doc = nlohmann::json::parse(R"({
    "name": "pendulum",
    "links": [
      {"name": "foot", "mass_kg": 0.05, "inertia_kgm2": 1.6667e-4, "com_m": [0.0, 0.0]},
      {"name": "bob", "mass_kg": 2.5, "inertia_kgm2": 0.033333333333333333, "com_m": [0.0, -0.2]}
    ],
    "joints": [
      {"name": "pivot", "parent": "foot", "child": "bob", "anchor_m": [0.0, 0.0], "angle_sign": -1}
    ],
    "load_cells": [
      {"name": "toe", "link": "foot", "position_m": [0.1, 0.0]},
      {"name": "heel", "link": "foot", "position_m": [-0.1, 0.0]}
    ],
    "feet": [{"name": "foot", "link": "foot", "inner_cell": "toe", "outer_cell": "heel"}]
  })");
  return RobotModel::from_json(doc, "conformance_pendulum.cpp");
}

}  // namespace

TEST_CASE("conformance: pendulum period matches 2 pi sqrt(I_pivot / (m g d))") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"welded"})) continue;
    Environment env = zc::environment(ContactMode::welded);
    env.gravity_mps2 = kG;
    zc::Rig rig(name, pendulum_model(), env);
    const double theta0 = 0.02;
    rig.reset(zc::initial(theta0, {0.0, 1.0}));
    CHECK(rig.frame.theta_rad[0] == doctest::Approx(theta0).epsilon(1e-9));

    // Closed form, with the amplitude term of the exact period (θ0²/16 = 2.5e-5, kept so that
    // the comparison measures the engine, not the small-angle approximation).
    const double i_pivot = kInertiaCom + kMass * kDist * kDist;
    const double period = 2.0 * M_PI * std::sqrt(i_pivot / (kMass * kG * kDist)) * (1.0 + theta0 * theta0 / 16.0);

    // Upward zero crossings of θ, linearly interpolated between physics steps.
    std::vector<double> crossings;
    double t_prev = 0.0, th_prev = rig.frame.theta_rad[0];
    const auto steps = static_cast<long>(6.0 * period / rig.h);
    for (long i = 0; i < steps; ++i) {
      rig.step_ok(0.0);
      const double t = rig.frame.t_s, th = rig.frame.theta_rad[0];
      if (th_prev < 0.0 && th >= 0.0) crossings.push_back(t_prev + (t - t_prev) * (-th_prev) / (th - th_prev));
      t_prev = t;
      th_prev = th;
    }
    REQUIRE(crossings.size() >= 5);
    const double measured = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
    const double rel_error = std::fabs(measured - period) / period;
    MESSAGE(name << ": pendulum period " << measured << " s, closed form " << period << " s, relative error "
                 << rel_error);
    // 0.5 %: the closed form is exact to O(θ0⁴) ≈ 1e-8; an engine that integrates a rigid
    // pendulum correctly at h = 0.1 ms is far inside this (phase error ~ (ω h)² ≈ 4e-7), while
    // a wrong inertia (I_c or m d² missing: −25 % / +73 %) or a wrong mass placement fails.
    CHECK(rel_error < 5e-3);
  }
}
