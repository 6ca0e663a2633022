// Conformance: the drives of a robot file's "actuator" block (core/include/zmpctl/model.hpp,
// docs/model.md §6) against closed forms, on every backend that declares "actuators". A welded
// foot lifted off the ground carries a pendulum, as in conformance_pendulum.cpp; the host's
// signal chain (lag, delay, limits, efficiency) and the engine's mechanics (armature, friction,
// the two-mass transmission with backlash) are each checked on their own.
#include <cmath>
#include <string>
#include <vector>

#include "conformance_support.hpp"

namespace zc = zmpctl::conformance;
// Every doctest::Approx below has .scale(0): doctest compares |a − b| < ε·(scale + max(|a|, |b|))
// with scale 1 by default, an absolute ±ε for values far below 1 (the 8.7 mrad of the backlash case).
using namespace zmpctl;

namespace {

constexpr double kG = 9.81;

struct Bob {
  double mass_kg, dist_m, inertia_com_kgm2;
  double pivot_inertia() const { return inertia_com_kgm2 + mass_kg * dist_m * dist_m; }
  double mgd() const { return mass_kg * kG * dist_m; }
};
// A light bob (uniform rod of 0.4 m, 1 kg, CoM 0.2 m below the pivot) for the inertial cases,
// and a heavy one (0.6 m rod, 5 kg) whose gravity torque is large against the friction torques.
constexpr Bob kLight{1.0, 0.2, 1.0 * 0.4 * 0.4 / 12.0};
constexpr Bob kHeavy{5.0, 0.3, 5.0 * 0.6 * 0.6 / 12.0};

/// The pendulum robot with @p actuator as the pivot's "actuator" block (no "motor_class": values
/// outside the catalogued motor classes, checked only for physical consistency).
RobotModel pendulum(const Bob& bob, nlohmann::json actuator) {
  return test::actuated_pendulum(bob.mass_kg, bob.dist_m, bob.inertia_com_kgm2, std::move(actuator),
                                 "conformance_actuators.cpp");
}

Environment env_with_gravity(double g) {
  Environment env = zc::environment(ContactMode::welded);
  env.gravity_mps2 = g;
  return env;
}

/// The link's paper angle from ground truth (the frame's θ is the motor's: the encoder).
double link_theta(const zc::Rig& rig) {
  LinkPoses poses{};
  REQUIRE(rig.backend->ground_truth(poses));
  const Joint& j = rig.model.joints()[0];
  return j.theta_from_q(poses[j.child].angle_rad - poses[j.parent].angle_rad);
}

/// Times of the upward zero crossings of θ (linear interpolation between physics steps) over
/// @p duration_s with zero command.
std::vector<double> upward_crossings(zc::Rig& rig, double duration_s) {
  std::vector<double> out;
  double t_prev = rig.frame.t_s, th_prev = rig.frame.theta_rad[0];
  const auto steps = static_cast<long>(duration_s / rig.h);
  for (long i = 0; i < steps; ++i) {
    rig.step_ok(0.0);
    const double t = rig.frame.t_s, th = rig.frame.theta_rad[0];
    if (th_prev < 0.0 && th >= 0.0) out.push_back(t_prev + (t - t_prev) * (-th_prev) / (th - th_prev));
    t_prev = t;
    th_prev = th;
  }
  return out;
}

double mean_period(const std::vector<double>& crossings) {
  REQUIRE(crossings.size() >= 3);
  return (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

bool skip(const std::string& name) { return !zc::has_capabilities(name, {"welded", "actuators", "ground_truth"}); }

}  // namespace

TEST_CASE("conformance: actuator armature: pendulum period 2 pi sqrt((I_pivot + N^2 J_r) / (m g d))") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (skip(name)) continue;
    const double n = 100.0, j_r = 3e-6;  // N^2 J_r = 0.03 kg m^2, 56 % of the bob's pivot inertia
    zc::Rig rig(name, pendulum(kLight, {{"gear_ratio", n}, {"rotor_inertia_kgm2", j_r}}), env_with_gravity(kG));
    const double theta0 = 0.02;
    rig.reset(zc::initial(theta0, {0.0, 1.0}));
    const double i_total = kLight.pivot_inertia() + n * n * j_r;
    const double period = 2.0 * M_PI * std::sqrt(i_total / kLight.mgd()) * (1.0 + theta0 * theta0 / 16.0);
    const double bare = 2.0 * M_PI * std::sqrt(kLight.pivot_inertia() / kLight.mgd());
    const double measured = mean_period(upward_crossings(rig, 6.0 * period));
    MESSAGE(name << ": period " << measured << " s, closed form " << period << " s (no armature: " << bare << " s)");
    CHECK(std::fabs(measured - period) / period < 5e-3);
    CHECK(std::fabs(measured - bare) / bare > 0.1);  // the armature is really there
  }
}

TEST_CASE("conformance: actuator viscous friction: amplitude decays as exp(-b t / (2 I))") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (skip(name)) continue;
    const double n = 100.0, j_r = 3e-6, b = 0.05;
    zc::Rig rig(name, pendulum(kLight, {{"gear_ratio", n}, {"rotor_inertia_kgm2", j_r}, {"viscous_nms_per_rad", b}}),
                env_with_gravity(kG));
    rig.reset(zc::initial(0.05, {0.0, 1.0}));
    const double i_total = kLight.pivot_inertia() + n * n * j_r;
    const double sigma = b / (2.0 * i_total);  // 0.3 1/s
    // Peaks of θ over 9 s (the period is 1.295 s: 6 peaks), then a least-squares line through (t, ln peak).
    std::vector<double> tp, lp;
    double prev2 = rig.frame.theta_rad[0], prev1 = prev2, t1 = 0.0;
    const auto steps = static_cast<long>(9.0 / rig.h);
    for (long i = 0; i < steps; ++i) {
      rig.step_ok(0.0);
      const double th = rig.frame.theta_rad[0];
      if (prev1 > prev2 && prev1 >= th && prev1 > 0.0) {
        tp.push_back(t1);
        lp.push_back(std::log(prev1));
      }
      prev2 = prev1;
      prev1 = th;
      t1 = rig.frame.t_s;
    }
    REQUIRE(tp.size() >= 5);
    double st = 0, sl = 0, stt = 0, stl = 0;
    const double k = static_cast<double>(tp.size());
    for (std::size_t i = 0; i < tp.size(); ++i) {
      st += tp[i];
      sl += lp[i];
      stt += tp[i] * tp[i];
      stl += tp[i] * lp[i];
    }
    const double slope = (k * stl - st * sl) / (k * stt - st * st);
    MESSAGE(name << ": decay rate " << -slope << " 1/s, closed form " << sigma << " 1/s");
    CHECK(-slope == doctest::Approx(sigma).epsilon(0.03).scale(0.0));
  }
}

TEST_CASE("conformance: actuator Coulomb friction: each half swing loses (a + b) tau_c of energy") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (skip(name)) continue;
    const double tau_c = 0.4;  // linear decrement 2 tau_c / (m g d) = 0.054 rad per half period
    zc::Rig rig(name, pendulum(kHeavy, {{"coulomb_nm", tau_c}, {"stiction_nm", tau_c}}), env_with_gravity(kG));
    const double a0 = 0.25;
    rig.reset(zc::initial(a0, {0.0, 1.0}));
    // Successive extremes |θ| (one side, then the other), from the start.
    std::vector<double> extremes{a0};
    double prev = rig.frame.theta_rad[0], dprev = 0.0;
    const auto steps = static_cast<long>(5.0 / rig.h);
    for (long i = 0; i < steps && extremes.size() < 5; ++i) {
      rig.step_ok(0.0);
      const double th = rig.frame.theta_rad[0], d = th - prev;
      if (i > 10 && dprev != 0.0 && ((dprev > 0.0) != (d > 0.0)) && std::fabs(prev) > 0.02)
        extremes.push_back(std::fabs(prev));
      if (d != 0.0) dprev = d;
      prev = th;
    }
    REQUIRE(extremes.size() >= 4);
    // Energy: m g d (cos b − cos a) = τ_c (a + b) between an extreme a and the next one b.
    double a = a0;
    const double decrement = 2.0 * tau_c / kHeavy.mgd();
    for (std::size_t k = 1; k < 4; ++k) {
      double b = a - decrement;
      for (int it = 0; it < 50; ++it) {  // Newton on f(b) = mgd (cos b − cos a) − τ_c (a + b)
        const double f = kHeavy.mgd() * (std::cos(b) - std::cos(a)) - tau_c * (a + b);
        const double df = -kHeavy.mgd() * std::sin(b) - tau_c;
        b -= f / df;
      }
      MESSAGE(name << ": extreme " << k << " measured " << extremes[k] << " rad, closed form " << b << " rad");
      CHECK(std::fabs(extremes[k] - b) < 0.05 * decrement);
      a = b;
    }
  }
}

TEST_CASE("conformance: actuator stiction holds a load below it and releases one above it") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (skip(name)) continue;
    const double tau_c = 0.4, tau_s = 0.5;
    for (const double theta0 : {0.02, 0.05}) {  // gravity torque 0.294 N m (holds) / 0.735 N m (slips)
      CAPTURE(theta0);
      zc::Rig rig(name, pendulum(kHeavy, {{"coulomb_nm", tau_c}, {"stiction_nm", tau_s}}), env_with_gravity(kG));
      rig.reset(zc::initial(theta0, {0.0, 1.0}));
      for (long i = 0; i < static_cast<long>(2.0 / rig.h); ++i) rig.step_ok(0.0);
      const double moved = std::fabs(rig.frame.theta_rad[0] - theta0);
      const bool holds = kHeavy.mgd() * std::sin(theta0) < tau_s;
      MESSAGE(name << ": from " << theta0 << " rad the joint moved " << moved << " rad in 2 s");
      // A holding joint may creep by at most 1 mrad/s (each backend's README states its own creep).
      if (holds) CHECK(moved < 2e-3);
      else CHECK(moved > 0.02);
    }
  }
}

TEST_CASE("conformance: actuator two-mass transmission rings at sqrt(k (1/I_r + 1/I_l))") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (skip(name)) continue;
    const double n = 100.0, j_r = 1e-6, k = 100.0;  // rotor N^2 J_r = 0.01 kg m^2
    zc::Rig rig(name, pendulum(kLight, {{"gear_ratio", n}, {"rotor_inertia_kgm2", j_r}, {"stiffness_nm_per_rad", k}}),
                env_with_gravity(0.0));
    rig.reset(zc::initial(0.0, {0.0, 1.0}));
    const double i_r = n * n * j_r, i_l = kLight.pivot_inertia();
    const double omega = std::sqrt(k * (1.0 / i_r + 1.0 / i_l));  // 109 rad/s: 57.7 ms
    // A 2 ms torque pulse on the rotor, then the relative angle rotor − link rings.
    for (long i = 0; i < static_cast<long>(2e-3 / rig.h); ++i) rig.step_ok(0.5);
    std::vector<double> crossings;
    double t_prev = rig.frame.t_s, rel_prev = rig.frame.theta_rad[0] - link_theta(rig);
    double max_rel = 0.0;
    for (long i = 0; i < static_cast<long>(0.4 / rig.h); ++i) {
      rig.step_ok(0.0);
      const double t = rig.frame.t_s, rel = rig.frame.theta_rad[0] - link_theta(rig);
      max_rel = std::max(max_rel, std::fabs(rel));
      if (rel_prev < 0.0 && rel >= 0.0) crossings.push_back(t_prev + (t - t_prev) * (-rel_prev) / (rel - rel_prev));
      t_prev = t;
      rel_prev = rel;
    }
    const double period = 2.0 * M_PI / omega;
    const double measured = mean_period(crossings);
    MESSAGE(name << ": transmission period " << measured << " s, closed form " << period << " s; |rotor - link| up to "
                 << max_rel << " rad");
    CHECK(max_rel > 1e-4);  // the encoder reads the motor, not the link
    CHECK(std::fabs(measured - period) / period < 0.01);
  }
}

TEST_CASE("conformance: actuator backlash: the rotor turns through the free play before the link moves") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (skip(name)) continue;
    const double backlash = 1.0 * M_PI / 180.0;
    std::vector<double> engaged;
    for (const double tau : {0.01, -0.01}) {
      zc::Rig rig(name,
                  pendulum(kLight, {{"gear_ratio", 100.0},
                                    {"rotor_inertia_kgm2", 1e-6},
                                    {"viscous_nms_per_rad", 0.05},
                                    {"stiffness_nm_per_rad", 100.0},
                                    {"backlash_rad", backlash}}),
                  env_with_gravity(0.0));
      rig.reset(zc::initial(0.0, {0.0, 1.0}));
      double rel = 0.0;
      bool moved = false;
      for (long i = 0; i < static_cast<long>(1.0 / rig.h) && !moved; ++i) {
        rig.step_ok(tau);
        const double link = link_theta(rig);
        moved = std::fabs(link) > 1e-9;
        rel = rig.frame.theta_rad[0] - link;
      }
      REQUIRE(moved);
      engaged.push_back(rel);
    }
    MESSAGE(name << ": engaged at " << engaged[0] << " and " << engaged[1] << " rad; backlash " << backlash << " rad");
    CHECK(engaged[0] == doctest::Approx(backlash / 2.0).epsilon(0.02).scale(0.0));
    CHECK(engaged[1] == doctest::Approx(-backlash / 2.0).epsilon(0.02).scale(0.0));
    CHECK(engaged[0] - engaged[1] == doctest::Approx(backlash).epsilon(0.02).scale(0.0));
  }
}

TEST_CASE("conformance: actuator torque lag: a torque step delivers tau0 (1 - exp(-t / T))") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (skip(name)) continue;
    const double lag = 5e-3, tau0 = 0.1;  // 50 physics steps of 0.1 ms
    zc::Rig rig(name, pendulum(kLight, {{"lag_s", lag}}), env_with_gravity(0.0));
    rig.reset(zc::initial(0.0, {0.0, 1.0}));
    const double i = kLight.pivot_inertia();
    // θ(t) = τ0/I (t²/2 − T t + T² (1 − e^{−t/T})) for a free link driven through the lag.
    auto theta = [&](double t) { return tau0 / i * (t * t / 2.0 - lag * t + lag * lag * (1.0 - std::exp(-t / lag))); };
    std::vector<double> th{rig.frame.theta_rad[0]};
    const auto steps = static_cast<long>(std::lround(5.0 * lag / rig.h));
    for (long k = 0; k < steps; ++k) {
      rig.step_ok(tau0);
      th.push_back(rig.frame.theta_rad[0]);
    }
    const auto at = static_cast<std::size_t>(std::lround(lag / rig.h));  // t = T
    // The acceleration at t = T (second difference) is 63.2 % of the step's τ0/I.
    const double accel = (th[at + 1] - 2.0 * th[at] + th[at - 1]) / (rig.h * rig.h);
    MESSAGE(name << ": theta(5T) " << th.back() << " rad, closed form " << theta(5.0 * lag) << "; acceleration at T "
                 << accel * i / tau0 << " of tau0/I");
    // 2 %: a drive torque held over each physics step is off the continuous lag by h/(2T) = 1 %.
    CHECK(th.back() == doctest::Approx(theta(5.0 * lag)).epsilon(0.02).scale(0.0));
    CHECK(accel * i / tau0 == doctest::Approx(1.0 - std::exp(-1.0)).epsilon(0.02).scale(0.0));
  }
}

TEST_CASE("conformance: actuator delay, peak limit and efficiency: nothing for d steps, then eta * peak / I") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (skip(name)) continue;
    zc::Rig probe(name, pendulum(kLight, {}), env_with_gravity(0.0));  // for its physics step
    const long d = 5;
    const double peak = 8.0, eta = 0.8;
    zc::Rig rig(
        name,
        pendulum(kLight,
                 {{"delay_s", static_cast<double>(d) * probe.h}, {"peak_torque_nm", peak}, {"efficiency", eta}}),
        env_with_gravity(0.0));
    rig.reset(zc::initial(0.0, {0.0, 1.0}));
    std::vector<double> th{rig.frame.theta_rad[0]};
    for (long k = 0; k < d + 4; ++k) {
      rig.step_ok(20.0);  // above the peak: the drive delivers η · peak
      th.push_back(rig.frame.theta_rad[0]);
    }
    for (long k = 1; k <= d; ++k) CHECK(th[static_cast<std::size_t>(k)] == 0.0);
    CHECK(th[static_cast<std::size_t>(d + 1)] > 0.0);
    const auto m = static_cast<std::size_t>(d + 2);
    const double accel = (th[m + 1] - 2.0 * th[m] + th[m - 1]) / (rig.h * rig.h);
    MESSAGE(name << ": acceleration " << accel << " rad/s^2, closed form " << eta * peak / kLight.pivot_inertia());
    CHECK(accel == doctest::Approx(eta * peak / kLight.pivot_inertia()).epsilon(0.01).scale(0.0));
  }
}
