#pragma once
// The stability boundary of the ankle law (4) on the single-link robot in closed form, from the
// numbers of the robot file and the scenario alone (docs/model.md 1.3): the body a rigid link on
// the ankle, the foot held. I = I_com + m |c|² about the ankle, A L = m g |c| (under tilted gravity
// the same on every slope), ℓ = the toe cell's distance from the ankle; then (5)–(7) give
//   K_p* = max(A L, K_d ℓ A L / (K_d ℓ − K_f I)),   K_d* = K_f I K_p / (ℓ (K_p − A L)).
// Nothing here calls the code under test (core/analyze, core/sweep).
#include <cmath>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace zmpctl::test::closed_form {

struct SingleLink {
  double inertia = 0.0, al = 0.0, l = 0.0;
  double kp_boundary(double kd, double kf) const { return std::max(al, kd * l * al / (kd * l - kf * inertia)); }
  double kd_boundary(double kp, double kf) const { return kf * inertia * kp / (l * (kp - al)); }
};

/// From configs/robots/@p robot_file with the body's mass replaced by @p body_mass (< 0: the file's).
inline SingleLink single_link(const std::string& robot_file, double body_mass = -1.0, double g = 9.81) {
  std::ifstream in(source_path("configs/robots/" + robot_file));
  const nlohmann::json r = nlohmann::json::parse(in);
  const nlohmann::json& body = r["links"][1];
  const nlohmann::json& ankle = r["joints"][0];
  const double m = body_mass > 0.0 ? body_mass : body["mass_kg"].get<double>();
  const double cx = body["com_m"][0].get<double>() - ankle["anchor_m"][0].get<double>();
  const double cy = body["com_m"][1].get<double>() - ankle["anchor_m"][1].get<double>();
  SingleLink s;
  s.inertia = body["inertia_kgm2"].get<double>() + m * (cx * cx + cy * cy);
  s.al = m * g * std::hypot(cx, cy);
  for (const auto& c : r["load_cells"])
    if (c["name"] == "toe") s.l = std::abs(c["position_m"][0].get<double>() - ankle["anchor_m"][0].get<double>());
  return s;
}

}  // namespace zmpctl::test::closed_form
