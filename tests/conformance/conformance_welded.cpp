// Conformance: welded feet. The load cells of a welded foot come from the weld reaction
// (docs/model.md §2.5); at rest they must agree with statics and with what real contacts measure
// after the weld is released.
#include "conformance_support.hpp"

namespace zc = zmpctl::conformance;
using namespace zmpctl;

namespace {

struct Loads {
  double toe = 0.0, heel = 0.0;
};

Loads average(zc::Rig& rig, double theta_d, double until_s, double from_s) {
  Loads l;
  long n = 0;
  while (rig.frame.t_s < until_s) {
    rig.step_ok(zc::ankle_pd(rig.frame, theta_d));
    if (rig.frame.t_s < from_s) continue;
    l.toe += rig.cell("toe");
    l.heel += rig.cell("heel");
    ++n;
  }
  l.toe /= static_cast<double>(n);
  l.heel /= static_cast<double>(n);
  return l;
}

// single_link_l010 with a heavy foot whose CoM is off the ankle (0.5 kg at (30, 10) mm), so
// that the weld reaction's torque about the foot CoM must be carried to the cells correctly.
RobotModel heavy_foot_model() {
  const auto doc = nlohmann::json::parse(R"({
    "name": "single_link_heavy_foot",
    "links": [
      {"name": "foot", "mass_kg": 0.5, "inertia_kgm2": 2e-3, "com_m": [0.03, 0.01]},
      {"name": "body", "mass_kg": 2.5, "inertia_kgm2": 0.033333333333333333, "com_m": [0.0, 0.2]}
    ],
    "joints": [{"name": "ankle", "parent": "foot", "child": "body", "anchor_m": [0.0, 0.0], "angle_sign": -1}],
    "load_cells": [
      {"name": "toe", "link": "foot", "position_m": [0.10, 0.0]},
      {"name": "heel", "link": "foot", "position_m": [-0.10, 0.0]}
    ],
    "feet": [{"name": "foot", "link": "foot", "inner_cell": "toe", "outer_cell": "heel"}]
  })");
  return RobotModel::from_json(doc, "conformance_welded.cpp");
}

}  // namespace

TEST_CASE("conformance: welded load cells match statics and the released foot's contacts") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"welded", "unilateral"})) continue;
    for (const bool heavy_foot : {false, true}) {
      CAPTURE(heavy_foot);
      zc::Rig rig(name, heavy_foot ? heavy_foot_model() : zc::single_link_model(),
                  zc::environment(ContactMode::welded));
      const double theta_d = 0.12;
      rig.reset(zc::initial(theta_d));
      const Loads welded = average(rig, theta_d, 2.0, 1.5);
      const double theta = rig.frame.theta_rad[0];
      rig.contacts.weld[0] = false;  // release: the foot now rests on its two contact spheres
      const Loads released = average(rig, theta_d, 4.0, 3.5);
      CHECK(rig.frame.theta_rad[0] == doctest::Approx(theta).epsilon(1e-3));  // it stayed put

      const double g = rig.environment.gravity_mps2;
      const double weight = rig.model.total_mass_kg() * g;
      // Statics about the ankle: ℓ (F_T − F_H) = g (M L sin θ + m_f x_f), F_T + F_H = weight.
      const Link& foot = rig.model.links()[0];
      const double moment = g * (2.5 * 0.2 * std::sin(theta) + foot.mass_kg * foot.com_m.x);
      const double toe = 0.5 * (weight + moment / 0.10), heel = 0.5 * (weight - moment / 0.10);
      MESSAGE(name << ": theta " << theta << ": welded toe/heel " << welded.toe << " / " << welded.heel
                   << " N, released " << released.toe << " / " << released.heel << " N, statics " << toe << " / "
                   << heel << " N");
      // 1 % of the weight: both are exact at rest; a weld split about the wrong point (the CoM
      // of the body instead of the foot, or the torque sign) is off by newtons.
      CHECK(std::fabs(welded.toe - toe) < 0.01 * weight);
      CHECK(std::fabs(welded.heel - heel) < 0.01 * weight);
      CHECK(std::fabs(released.toe - toe) < 0.01 * weight);
      CHECK(std::fabs(released.heel - heel) < 0.01 * weight);

      // Welding again fixes the foot where it is; the readings come from the weld once more.
      rig.contacts.weld[0] = true;
      const Loads rewelded = average(rig, theta_d, 4.5, 4.2);
      CHECK(std::fabs(rewelded.toe - toe) < 0.01 * weight);
      CHECK(std::fabs(rewelded.heel - heel) < 0.01 * weight);
    }
  }
}

TEST_CASE("conformance: a welded foot can carry tension (reported as negative cell force)") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"welded"})) continue;
    zc::Rig rig(name, zc::single_link_model(), zc::environment(ContactMode::welded));
    rig.reset(zc::initial(0.0));
    // τ = 5 N m ≫ ℓ·(M + m) g = 2.5 N m: with real contacts the foot would roll onto the heel.
    for (int i = 0; i < 10; ++i) rig.step_ok(5.0);
    MESSAGE(name << ": tau = 5 N m: toe " << rig.cell("toe") << " N, heel " << rig.cell("heel") << " N");
    CHECK(rig.cell("toe") < 0.0);
    CHECK(rig.cell("heel") - rig.cell("toe") == doctest::Approx(5.0 / 0.10).epsilon(0.01));
  }
}
