// Conformance 3: static standing on real (unilateral) contacts: total load and the toe/heel
// split against statics, with the single-link robot held by an ankle PD.
#include "conformance_support.hpp"

namespace zc = zmpctl::conformance;
using namespace zmpctl;

namespace {

struct Averages {
  double theta = 0.0, toe = 0.0, heel = 0.0, x_toe = 0.0, x_heel = 0.0;
};

// Hold θ at theta_d for settle_s, then average over average_s. The PD's closed-loop poles,
// I s² + K_d s + (K_p − A L) = 0 with I = 0.133, are −18 and −207 1/s: 2 s leave e^-36.
Averages stand(zc::Rig& rig, double theta_d, double settle_s, double average_s) {
  rig.reset(zc::initial(theta_d));
  while (rig.frame.t_s < settle_s) rig.step_ok(zc::ankle_pd(rig.frame, theta_d));
  Averages a;
  long n = 0;
  while (rig.frame.t_s < settle_s + average_s) {
    rig.step_ok(zc::ankle_pd(rig.frame, theta_d));
    a.theta += rig.frame.theta_rad[0];
    a.toe += rig.cell("toe");
    a.heel += rig.cell("heel");
    a.x_toe += rig.cell_position("toe").x;
    a.x_heel += rig.cell_position("heel").x;
    ++n;
  }
  const double k = 1.0 / static_cast<double>(n);
  a.theta *= k;
  a.toe *= k;
  a.heel *= k;
  a.x_toe *= k;
  a.x_heel *= k;
  return a;
}

// Static moment of gravity about the ground origin per unit g: Σ m_j x_j (links at angle θ).
double mass_moment_x(const RobotModel& model, double theta) {
  LinkPoses poses{};
  std::array<double, kMaxJoints> th{};
  th[0] = theta;
  forward_kinematics(model, 0, Pose2{}, std::span<const double>(th.data(), model.joints().size()), poses);
  double sum = 0.0;
  for (std::size_t i = 0; i < model.links().size(); ++i)
    sum += model.links()[i].mass_kg * poses[i].apply(model.links()[i].com_m).x;
  return sum;
}

}  // namespace

TEST_CASE("conformance: standing upright on two contacts carries the total weight") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"unilateral"})) continue;
    zc::Rig rig(name, zc::single_link_model(), Environment{});
    const Averages a = stand(rig, 0.0, 2.0, 0.5);
    const double weight = rig.model.total_mass_kg() * rig.environment.gravity_mps2;
    const double rel = std::fabs(a.toe + a.heel - weight) / weight;
    MESSAGE(name << ": upright load " << a.toe + a.heel << " N (toe " << a.toe << ", heel " << a.heel
                 << "), M g = " << weight << " N, relative error " << rel);
    // 0.5 %: at rest the vertical force balance is exact; what remains is the decayed PD
    // transient and contact chatter, both far below 0.1 %. A missing link mass (the foot is
    // 2 % of the total) fails.
    CHECK(rel < 5e-3);
    // Upright and symmetric: each cell carries half (to 1 % of the weight).
    CHECK(std::fabs(a.toe - a.heel) < 0.01 * weight);
  }
}

TEST_CASE("conformance: leaning, the toe/heel split balances the moment of the tilted CoM") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"unilateral", "ground_truth"})) continue;
    for (const double theta_d : {0.15, -0.1}) {
      CAPTURE(theta_d);
      zc::Rig rig(name, zc::single_link_model(), Environment{});
      const Averages a = stand(rig, theta_d, 2.0, 0.5);
      const double g = rig.environment.gravity_mps2;
      const double weight = rig.model.total_mass_kg() * g;
      // Moment balance about the ankle at rest: the friction acts at y = 0 and has no arm.
      const double lhs = a.toe * a.x_toe + a.heel * a.x_heel;
      const double rhs = g * mass_moment_x(rig.model, a.theta);
      const double rel = std::fabs(lhs - rhs) / std::fabs(rhs);
      MESSAGE(name << ": lean " << a.theta << " rad: F_toe " << a.toe << " N, F_heel " << a.heel
                   << " N, sum F x = " << lhs << " N m, M g x_com = " << rhs << " N m, relative error " << rel);
      // 1 %: exact statics, the cell x from ground truth; the measured θ (PD sag ~1 mrad) is
      // used for x_com. A toe/heel swap flips the sign (error 200 %); a CoM height error of
      // 1 cm shows as 5 %.
      CHECK(rel < 0.01);
      CHECK(std::fabs(a.toe + a.heel - weight) / weight < 5e-3);
      if (theta_d > 0.0) CHECK(a.toe > a.heel);  // leaning toward T loads T
      else CHECK(a.heel > a.toe);
    }
  }
}

TEST_CASE("conformance: the 5-link robot balanced at phi = alpha loads all four cells equally") {
  // docs/model.md §2.5: in static equilibrium P = r_G sin(φ − α)/cos α, so at φ = α the CoP is at
  // the ankle midpoint; with zero ankle torques each foot's inner and outer cell share equally
  // (F_RI = F_RO, eq. (18)), and by symmetry of the parallelogram so do the feet.
  const RobotModel model = RobotModel::from_file(test::source_path("configs/robots/biped5_xf07.json").string());
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"unilateral", "welded", "slope"})) continue;
    for (const ContactMode mode : {ContactMode::unilateral, ContactMode::welded}) {
      for (const double alpha : {0.0, 0.2}) {
        const std::string mode_name = zc::str(mode);
        CAPTURE(mode_name);
        CAPTURE(alpha);
        Environment env = zc::environment(mode);
        env.slope_rad = alpha;
        zc::Rig rig(name, model, env);
        // φ = α in the parallelogram: θ_RA = α, θ_LA = −α, hips π/2 ± α (docs/model.md §2.2).
        const std::array<double, 4> theta0 = {alpha, M_PI / 2 + alpha, M_PI / 2 - alpha, -alpha};
        InitialState init;
        init.base_link = model.link_index("right_foot");
        for (std::size_t j = 0; j < 4; ++j) init.theta_rad[j] = theta0[j];
        rig.reset(init);
        std::array<double, 4> mean{};
        long n = 0;
        while (rig.frame.t_s < 1.0) {
          // Hips held by a PD, ankles free (zero torque).
          for (std::size_t j = 1; j <= 2; ++j)
            rig.command.tau_nm[j] = 100.0 * (theta0[j] - rig.frame.theta_rad[j]) - 2.0 * rig.frame.theta_dot_radps[j];
          rig.step_ok(0.0);
          if (rig.frame.t_s < 0.5) continue;
          for (std::size_t c = 0; c < 4; ++c) mean[c] += rig.frame.cell_force_n[c];
          ++n;
        }
        double load = 0.0;
        for (double& f : mean) load += (f /= static_cast<double>(n));
        const double expected = model.total_mass_kg() * env.gravity_mps2 * std::cos(alpha);
        MESSAGE(name << " " << mode_name << " alpha " << alpha << ": cells " << mean[0] << ", " << mean[1] << ", "
                     << mean[2] << ", " << mean[3] << " N; load " << load << " N, M g cos(alpha) " << expected);
        CHECK(std::fabs(load - expected) / expected < 5e-3);  // as for the single link
        for (const double f : mean) CHECK(std::fabs(f - 0.25 * expected) < 0.01 * expected);
        CHECK(std::fabs(rig.frame.theta_rad[0] - alpha) < 1e-3);  // it stayed balanced
      }
    }
  }
}
