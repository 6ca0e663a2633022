// The sampled whole loop (whole_loop.hpp) on a rigid inertia under joint PD, against hand
// calculations: the exact-ZOH map of a double integrator, the reflected inertia and viscous friction
// of a drive, a sensor delay of whole ticks and of a fraction of a tick, and an independent
// step-by-step simulation for the delay and period searches.
#include <doctest/doctest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "zmpctl/analyze/whole_loop.hpp"

using namespace zmpctl::analyze;

namespace {

/// θ'' = τ / I, y = [θ, θ'] (no load cells), the law u = −K_p θ − K_d θ'.
WholeLoopInputs inertia_pd(double inertia, double kp, double kd) {
  WholeLoopInputs in;
  LinearBlocks& b = in.blocks;
  b.A = Eigen::MatrixXd::Zero(2, 2);
  b.A(0, 1) = 1.0;
  b.B = Eigen::MatrixXd::Zero(2, 1);
  b.B(1, 0) = 1.0 / inertia;
  b.C = Eigen::MatrixXd::Identity(2, 2);
  b.D = Eigen::MatrixXd::Zero(2, 1);
  b.Aw.resize(0, 0);
  b.Bw.resize(0, 2);
  b.Br.resize(0, 0);
  b.Cw.resize(1, 0);
  b.Dw = Eigen::MatrixXd(1, 2);
  b.Dw << -kp, -kd;
  b.Dr.resize(1, 0);
  in.basis = Eigen::MatrixXd::Identity(1, 1);
  in.mass_matrix_reduced = Eigen::MatrixXd::Constant(1, 1, inertia);
  in.driven = {0};
  return in;
}

bool has_eigenvalue(const Eigen::MatrixXd& m, std::complex<double> want, double tol) {
  const auto ev = eigenvalues(m);
  for (const auto& e : ev)
    if (std::abs(e - want) < tol) return true;
  return false;
}

/// Independent simulation of the inertia under PD, exact ZOH per physics step, measurement
/// delayed by @p delay_steps physics steps, the command updated every @p m steps. Returns the
/// ratio of |state| over the last tenth of the run to that over the first tenth.
double simulated_growth(double inertia, double kp, double kd, double h, std::size_t m, std::size_t delay_steps,
                        std::size_t ticks) {
  std::vector<std::array<double, 2>> hist;  // (θ, θ') at every physics step
  double th = 1e-3, v = 0.0, u = 0.0;
  hist.push_back({th, v});
  double first = 0.0, last = 0.0;
  for (std::size_t k = 0; k < ticks; ++k) {
    const std::size_t now = hist.size() - 1;
    const auto& y = hist[now >= delay_steps ? now - delay_steps : 0];
    u = -kp * y[0] - kd * y[1];
    for (std::size_t i = 0; i < m; ++i) {
      th += h * v + 0.5 * h * h * u / inertia;
      v += h * u / inertia;
      hist.push_back({th, v});
    }
    const double amp = std::abs(th) + std::abs(v) * h;
    if (k < ticks / 10) first = std::max(first, amp);
    if (k >= ticks - ticks / 10) last = std::max(last, amp);
  }
  return last / first;
}

}  // namespace

TEST_CASE("whole loop: inertia under D, exact ZOH gives the eigenvalue 1 - Kd T/I, at any number of physics steps") {
  const double inertia = 0.0041, kd = 50.0;
  for (std::size_t m : {1u, 4u}) {
    WholeLoopInputs in = inertia_pd(inertia, 0.0, kd);
    in.spec.physics_step_s = 1e-4 / static_cast<double>(m);
    in.spec.substeps = m;
    const WholeLoop w = in.build(in.spec);
    INFO("substeps " << m);
    CHECK(has_eigenvalue(w.closed(), 1.0 - kd * 1e-4 / inertia, 1e-9));  // −0.2195: |.| < 1
    CHECK(has_eigenvalue(w.closed(), 1.0, 1e-9));                        // θ itself (no K_p)
  }
  // K_d T/I = 2.45 (stepping.json's stance hip at Kd 100 on the 0.0041 kg m^2 body, docs/notes.md).
  WholeLoopInputs in = inertia_pd(inertia, 0.0, 100.0);
  in.spec.physics_step_s = 1e-4;
  CHECK(has_eigenvalue(in.build(in.spec).closed(), 1.0 - 2.4390243902, 1e-8));
}

TEST_CASE("whole loop: a drive's reflected inertia N^2 J_r and viscous friction b, exact ZOH") {
  const double inertia = 0.0041, kd = 50.0, h = 1e-4;
  WholeLoopInputs in = inertia_pd(inertia, 0.0, kd);
  in.spec.physics_step_s = h;
  in.spec.drives.resize(1);
  in.spec.drives[0].reflected_inertia_kgm2 = 100.0 * 2e-5;  // N = 10, J_r = 2e-5
  CHECK(has_eigenvalue(in.build(in.spec).closed(), 1.0 - kd * h / (inertia + 0.002), 1e-9));
  in.spec.drives[0].reflected_inertia_kgm2 = 0.0;
  const double b = 0.5;
  in.spec.drives[0].viscous_nms_per_rad = b;
  // v⁺ = e^{−bT/I} v + (1 − e^{−bT/I})/b · u,  u = −K_d v.
  const double e = std::exp(-b * h / inertia);
  CHECK(has_eigenvalue(in.build(in.spec).closed(), e - kd * (1.0 - e) / b, 1e-9));
}

TEST_CASE("whole loop: sensor delay of one tick and of half a tick (inertia under D)") {
  const double inertia = 0.0041, kd = 30.0, period = 1e-4, a = kd * period / inertia;
  // One tick: v_{k+1} = v_k − a v_{k−1}: z² − z + a = 0.
  WholeLoopInputs in = inertia_pd(inertia, 0.0, kd);
  in.spec.physics_step_s = period;
  in.spec.encoder_delay = in.spec.cell_delay = {1, 0};
  const std::complex<double> disc = std::sqrt(std::complex<double>(1.0 - 4.0 * a));
  CHECK(has_eigenvalue(in.build(in.spec).closed(), 0.5 * (1.0 + disc), 1e-9));
  CHECK(has_eigenvalue(in.build(in.spec).closed(), 0.5 * (1.0 - disc), 1e-9));
  // Half a tick (two physics steps per tick, one step of delay): the velocity read in the middle
  // of the previous tick, v_{k−1/2} = v_{k−1} + (T/2I) u_{k−1}: z² − (1 − a/2) z + a/2 = 0.
  in.spec.physics_step_s = period / 2.0;
  in.spec.substeps = 2;
  in.spec.encoder_delay = in.spec.cell_delay = split_delay(period / 2.0, period / 2.0, 2);
  REQUIRE(in.spec.encoder_delay.ticks == 0);
  REQUIRE(in.spec.encoder_delay.substeps == 1);
  const double p1 = 1.0 - a / 2.0, p0 = a / 2.0;
  const std::complex<double> d2 = std::sqrt(std::complex<double>(p1 * p1 - 4.0 * p0));
  CHECK(has_eigenvalue(in.build(in.spec).closed(), 0.5 * (p1 + d2), 1e-9));
  CHECK(has_eigenvalue(in.build(in.spec).closed(), 0.5 * (p1 - d2), 1e-9));
}

TEST_CASE("whole loop: actuator transport delay of one physics step acts as one tick of sensor delay") {
  const double inertia = 0.0041, kd = 30.0, period = 1e-4, a = kd * period / inertia;
  WholeLoopInputs in = inertia_pd(inertia, 0.0, kd);
  in.spec.physics_step_s = period;
  in.spec.drives.resize(1);
  in.spec.drives[0].delay_steps = 1;
  const std::complex<double> disc = std::sqrt(std::complex<double>(1.0 - 4.0 * a));
  CHECK(has_eigenvalue(in.build(in.spec).closed(), 0.5 * (1.0 + disc), 1e-9));
}

TEST_CASE("whole loop: largest stable control period of PD on an inertia is min(2I/Kd, 2Kd/Kp) (Jury)") {
  // M = [[1 − a/2, T(1 − b/2)], [−a/T, 1 − b]], a = Kp T²/I, b = Kd T/I: stable iff a/2 < b < 2.
  const double inertia = 0.00413, kp = 100.0, kd = 50.0, h = 1e-6;
  WholeLoopInputs in = inertia_pd(inertia, kp, kd);
  in.spec.physics_step_s = h;
  in.spec.substeps = 20;
  const LargestPeriod lp = largest_stable_period(in, 100000);
  REQUIRE(lp.found);
  const double t_max = std::min(2.0 * inertia / kd, 2.0 * kd / kp);  // 165.2 µs
  CHECK(static_cast<double>(lp.last_stable_substeps) * h <= t_max);
  CHECK(static_cast<double>(lp.first_unstable_substeps) * h > t_max);
  CHECK(lp.first_unstable_substeps == lp.last_stable_substeps + 1);
  // The other branch: K_p large, T < 2 K_d/K_p binding.
  WholeLoopInputs stiff = inertia_pd(1.0, 1e4, 1.0);  // 2I/Kd = 2 s, 2Kd/Kp = 200 µs
  stiff.spec.physics_step_s = h;
  const LargestPeriod ls = largest_stable_period(stiff, 1000000);
  REQUIRE(ls.found);
  CHECK(static_cast<double>(ls.last_stable_substeps) * h == doctest::Approx(2e-4).epsilon(0.01));
}

TEST_CASE("whole loop: the critical added delay against a step-by-step simulation") {
  const double inertia = 0.0041, kp = 20.0, kd = 2.0, h = 1e-4;
  const std::size_t m = 3;  // control at 0.3 ms, delays resolved to physics steps
  WholeLoopInputs in = inertia_pd(inertia, kp, kd);
  in.spec.physics_step_s = h;
  in.spec.substeps = m;
  const CriticalDelay cd = critical_delay(in, 2000);
  REQUIRE(cd.nominal_stable);
  REQUIRE(cd.found);
  CHECK(cd.first_unstable_steps == cd.last_stable_steps + 1);
  INFO("critical added delay " << cd.first_unstable_steps << " physics steps");
  CHECK(simulated_growth(inertia, kp, kd, h, m, cd.last_stable_steps, 20000) < 1.0);
  CHECK(simulated_growth(inertia, kp, kd, h, m, cd.first_unstable_steps, 20000) > 1.0);
}

TEST_CASE("whole loop: margins at the actuator of PD on an inertia (discrete L on the unit circle)") {
  const double inertia = 0.0041, kp = 20.0, kd = 2.0, h = 1e-4;
  WholeLoopInputs in = inertia_pd(inertia, kp, kd);
  in.spec.physics_step_s = h;
  const WholeLoop w = in.build(in.spec);
  const DiscreteMargins dm = discrete_margins(w, 0);
  // Scaling the actuator by the gain margin puts the loop on its boundary (eigenvalues).
  REQUIRE_FALSE(dm.high_unbounded);
  WholeLoop scaled = w;
  scaled.k *= dm.gain_high;
  CHECK(spectral_radius(scaled.closed()) == doctest::Approx(1.0).epsilon(1e-6));
  // ... and the phase crossover of L says the same: 1/|L| there is the gain margin.
  bool matched = false;
  for (const auto& pc : dm.phase_crossovers) matched = matched || std::abs(pc[1] - dm.gain_high) < 1e-4 * dm.gain_high;
  CHECK(matched);
  // Phase margin: |L(e^{iωcT})| = 1 and the angle from −1.
  REQUIRE(dm.has_crossover);
  const auto l = loop_transfer(w, 0, std::polar(1.0, dm.crossover_radps * h));
  CHECK(std::abs(l) == doctest::Approx(1.0).epsilon(1e-6));
  // Continuous-time check with the ZOH's half-period delay: PD on 1/(I s²), L = (K_d s + K_p)/(I s²).
  const double wc = dm.crossover_radps;
  const double pm_cont = 180.0 - 180.0 + std::atan2(kd * wc, kp) * 180.0 / 3.14159265358979;
  const double pm_zoh = pm_cont - wc * h / 2.0 * 180.0 / 3.14159265358979;
  CHECK(dm.phase_margin_deg == doctest::Approx(pm_zoh).epsilon(0.02));
  CHECK(dm.delay_margin_s == doctest::Approx(dm.phase_margin_deg * 3.14159265358979 / 180.0 / wc));
}

TEST_CASE("whole loop: a drive's first-order torque lag, exact over the physics step (inertia under D)") {
  // a' = (u − a)/τ, v' = a/I with u held over h: a⁺ = e a + (1 − e) u,
  // v⁺ = v + (u h + (a − u) τ (1 − e))/I, e = e^{−h/τ}; u = −K_d v.
  const double inertia = 0.0041, kd = 20.0, h = 1e-4, lag = 3e-4;
  WholeLoopInputs in = inertia_pd(inertia, 0.0, kd);
  in.spec.physics_step_s = h;
  in.spec.drives.resize(1);
  in.spec.drives[0].lag_s = lag;
  const double e = std::exp(-h / lag), g = lag * (1.0 - e);
  Eigen::Matrix2d m;
  m << 1.0 - kd * (h - g) / inertia, g / inertia, -kd * (1.0 - e), e;
  const Eigen::Vector2cd want = m.eigenvalues();
  const WholeLoop w = in.build(in.spec);
  CHECK(has_eigenvalue(w.closed(), want[0], 1e-9));
  CHECK(has_eigenvalue(w.closed(), want[1], 1e-9));
}
