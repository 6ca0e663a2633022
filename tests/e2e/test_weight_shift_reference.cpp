// End-to-end: the Sec. III double-support weight shift (configs/scenarios/weight_shift.json,
// law (26) with K_d = 5, K_p = 10, K_f = 100, HIPW distribution, real unilateral contacts on
// ODE, control and physics at 0.1 ms), run through the real loader, plugins and backend, against
// reference test D of docs/model.md §3.3 (DOP853 rtol 1e-10, welded massless feet).
//
// Differences between the reference and this run, and what they do to the numbers:
// * Foot mass. docs/model.md's feet are massless; the robot files have m_f = 0.02 kg feet at the ankles
//   (y = 0). The feet do not move, so they add nothing to the numerator of x_G and nothing to the
//   gravity torque Q_φ, but they add 2·m_f to the total mass: with ρ' = (2mℓ + ML)/(2(2m+M+2m_f))
//   = 0.0744048 m instead of ρ = 0.075 m (docs/model.md §2.3), a static CoP of 50 mm needs the CoG of
//   the moving links at 50·5.04/5 = 50.4 mm. That moves φ(∞) by +2.83 mrad (D1), +2.77 (D2),
//   +2.89 (D3), +2.87 (D4) — computed below by static_equilibrium(). So φ is compared against the
//   equilibrium *with* the robot's foot mass, which this file derives independently (its own
//   four-bar closure and CoG, checked against docs/model.md's massless numbers to 1e-5), never against
//   docs/model.md's massless φ with a tolerance wide enough to hide 2.8 mrad.
//   P, by contrast, is what the loop regulates: the feet change P·F_all's numerator by nothing
//   and F_all by 0.8 %, and the integrator drives P to P_d whatever the mass, so the time course
//   of P is nearly unchanged (≤ 0.8 % of the 5 mm tracking error ≈ 0.04 mm).
// * Contact compliance. Real unilateral ODE contacts (soft, ERP/CFM) instead of welds: they add
//   stiff, fast contact modes (≫ 35 1/s) and a contact-onset transient: the robot is released at
//   rest on unloaded contacts, whose loads build up over ~2 ms (the right foot touches one tick
//   before the left) and settle within ~10 ms. Neither touches the 1.7 rad/s sway mode that sets
//   every number below; the contact checks start at 10 ms.
// * Discrete control. A zero-order hold at 0.1 ms delays the loop by ~50 µs: a phase lag of
//   1.7·5e-5 ≈ 1e-4 rad on the slow mode and of 35·5e-5 ≈ 2e-3 rad on the fast pole. Negligible.
// * The reference times are given at 10 ms resolution (docs/model.md's samples).
// * Start on the x_f = 0.10 slope (D4): docs/model.md starts with τ_f0 = −Q_φ(φ0)/K_f = −5.256e-4
//   (static equilibrium at φ = α). The runner starts every law from zero previous torques, so
//   the bumpless start of cop_weight_shift gives τ_f0 = 0 and the robot starts 0.0526 N·m
//   (≈ 1.06 mm of CoP) out of balance. For the parallelogram and for α = 0, Q_φ(φ0) = 0 and the
//   start is exact. This moves D4's early P by up to ~0.8 mm, so D4's P(t) samples are not
//   compared; its crossing time, overshoot, settling and final state still are (see D4 below).
//
// Tolerances (the same for all four cases unless said otherwise):
// * settled P: 0.1 mm over the last 2 s of the run (a window longer than the 1.7 rad/s mode's
//   period, so the check does not depend on the phase of the residual oscillation). The decay rate
//   of that mode follows from docs/model.md's own columns, σ ≈ ln(P_max − 50 mm)/(t_settle − t_Pmax):
//   0.29 1/s (D1, D2; the pole is −0.284), 0.29 (D3), 0.146 1/s (D4). From 1 mm at t_settle, the
//   reference's amplitude at the start of the window is then ≤ 0.01 mm (D1, D2, D3 at 30 s) and
//   0.03 mm (D4 at 45 s), so 0.1 mm is not a limit set by run length.
// * settled φ: 0.5 mrad of the foot-mass equilibrium, over the same window.
//   dφ/dP ≈ 1/(2ρ' cos(φ−α)) ≈ 7.1 rad/m, so 0.5 mrad is the φ-equivalent of 0.07 mm of P; it
//   separates the foot-mass equilibrium from the massless one (2.8 mrad away) by more than 5×.
//   Joint angles: 1 mrad (each moves up to ~1.5× as much as φ along the chain).
// * time of P ≥ 38 mm: 2 %. P_d rises 10 mm/s on the ramp, so 2 % (≈ 83 ms) is ≈ 0.8 mm of P
//   along the ramp: the 0.5 mm of P below plus the 10 ms resolution of the reference.
// * P_max: 1 mm (≈ 20 % of the 5.35–6.74 mm overshoot); its time: 0.1 s (the extremum is flat).
// * last time |P − 50| ≥ 1 mm: 10 %. This quantity jumps by half an oscillation period
//   (π/1.715 ≈ 0.92 s, 5–8 % of it) when a peak moves across the 1 mm band, so it is sensitive to
//   hundredths of a mm in the peak heights; 10 % allows one such jump.
// * P(t) samples: 0.5 mm (the foot-mass and contact effects above are estimated at ≈ 0.1 mm;
//   0.5 mm leaves room for the estimator's velocity filtering and the reference's rounding).
//   φ(t) samples: docs/model.md's φ mapped to the foot-mass robot by sin(φ'−α) = k·sin(φ−α),
//   k = (2m+M+2m_f)/(2m+M) = 1.008 (exact for a static posture, quasi-static otherwise), within
//   1.5 mrad — the φ-equivalent of 0.2 mm of P — while the unmapped difference is up to 3.5 mrad.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "zmpctl/kinematics.hpp"
#include "zmpctl/host/runner.hpp"

using namespace zmpctl;

namespace {

// docs/model.md §2.1 (the paper's Sec. IV-E values). The robot files must be this robot.
constexpr double kG = 9.81;
constexpr double kM = 2.5;      // body
constexpr double kMLeg = 1.25;  // each leg
constexpr double kL = 0.20;     // ankle → hip
constexpr double kLc = 0.10;    // ankle → leg CoM
constexpr double kLB = 0.07;    // half the hip spacing
constexpr double kLf = 0.02;    // ankle → sole edge
constexpr double kPd = 0.05;    // final CoP reference, m

// ---------------------------------------------------------------------------------------------
// Independent static equilibrium of the closed chain (not the code under test): ankles at
// (∓x_f, 0), right hip RH = (−x_f + L sin θ_RA, L cos θ_RA), left hip at distance 2ℓ_B from RH
// and L from the left ankle (upper intersection), θ_LA = atan2(x_f − x_LH, y_LH) (docs/model.md §2.2).
struct ChainPose {
  double theta_ra = 0.0, theta_la = 0.0, theta_rh = 0.0, theta_lh = 0.0;
  double phi = 0.0;
  double x_g = 0.0, y_g = 0.0;  // CoG of all links incl. feet
  double potential = 0.0;       // gravity potential (tilted gravity), J
};

ChainPose close_chain(double x_f, double alpha, double m_f, double theta_ra) {
  ChainPose c;
  c.theta_ra = theta_ra;
  const double rhx = -x_f + kL * std::sin(theta_ra), rhy = kL * std::cos(theta_ra);
  const double dx = x_f - rhx, dy = -rhy, d = std::hypot(dx, dy);
  const double r1 = 2.0 * kLB, r2 = kL;
  const double a = (r1 * r1 - r2 * r2 + d * d) / (2.0 * d);
  const double h = std::sqrt(std::max(0.0, r1 * r1 - a * a));
  const double px = rhx + a * dx / d, py = rhy + a * dy / d;
  const double y1 = py + h * dx / d, y2 = py - h * dx / d;
  const double lhx = y1 >= y2 ? px - h * dy / d : px + h * dy / d, lhy = std::max(y1, y2);
  c.theta_la = std::atan2(x_f - lhx, lhy);
  c.phi = 0.5 * (c.theta_ra - c.theta_la);
  // Interior angles at the hips: a_B is the body direction RH→LH, legs point hip→ankle.
  const double a_b = std::atan2(lhy - rhy, lhx - rhx);
  c.theta_rh = M_PI / 2 + a_b + c.theta_ra;  // θ_RH = π/2 + a_B − a_R, a_R = −θ_RA
  c.theta_lh = M_PI / 2 - a_b + c.theta_la;  // θ_LH = π/2 − a_B + a_L, a_L = θ_LA
  const double xs[] = {-x_f + kLc * std::sin(theta_ra), 0.5 * (rhx + lhx), x_f - kLc * std::sin(c.theta_la), -x_f, x_f};
  const double ys[] = {kLc * std::cos(theta_ra), 0.5 * (rhy + lhy), kLc * std::cos(c.theta_la), 0.0, 0.0};
  const double ms[] = {kMLeg, kM, kMLeg, m_f, m_f};
  double mx = 0, my = 0, mt = 0;
  for (int i = 0; i < 5; ++i) {
    mx += ms[i] * xs[i];
    my += ms[i] * ys[i];
    mt += ms[i];
  }
  c.x_g = mx / mt;
  c.y_g = my / mt;
  c.potential = kG * (std::cos(alpha) * my + std::sin(alpha) * mx);  // g_vec = −g(sin α, cos α)
  return c;
}

struct Equilibrium {
  ChainPose pose;
  double tau_phi = 0.0;  // static generalised force dV/dφ needed to hold the posture, N·m
};

/// The posture at rest with static CoP x_G − y_G tan α = P_d (docs/model.md §2.5), by bisection on θ_RA.
Equilibrium static_equilibrium(double x_f, double alpha, double m_f, double p_d = kPd) {
  const double offset = std::asin((x_f - kLB) / kL);  // θ_RA of the upright reference pose
  double lo = alpha + offset - 0.3, hi = alpha + offset + 0.6;
  auto cop = [&](double th) {
    const ChainPose c = close_chain(x_f, alpha, m_f, th);
    return c.x_g - c.y_g * std::tan(alpha);
  };
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (cop(mid) < p_d ? lo : hi) = mid;
  }
  Equilibrium e;
  e.pose = close_chain(x_f, alpha, m_f, 0.5 * (lo + hi));
  const double dh = 1e-6;
  const ChainPose a = close_chain(x_f, alpha, m_f, e.pose.theta_ra - dh);
  const ChainPose b = close_chain(x_f, alpha, m_f, e.pose.theta_ra + dh);
  e.tau_phi = (b.potential - a.potential) / (b.phi - a.phi);  // virtual work: τ_φ δφ = δV
  return e;
}

/// Jᵀτ of eq. (33)–(37) for [RA, RH, LH, LA] (docs/model.md §2.4).
double tau_phi_of(const std::array<double, 4>& theta, const std::array<double, 4>& tau) {
  const double j1 = 2 * kLB * std::sin(theta[2]), j2 = kL * std::sin(theta[2] + theta[1]);
  const double j3 = 2 * kLB * std::sin(theta[1]);
  const double s = 2.0 / (j1 + j3);
  const double jac[4] = {s * j1, s * (j1 - j2), s * (j2 - j3), -s * j3};
  double t = 0;
  for (int k = 0; k < 4; ++k) t += jac[k] * tau[k];
  return t;
}

// ---------------------------------------------------------------------------------------------
struct Trace {
  RunResult result;
  double alpha = 0.0, x_f = 0.0, foot_mass = 0.0, total_weight = 0.0;
  std::vector<double> t, cop, phi, support;
  std::array<std::vector<double>, 4> f;    // RO, RI, LI, LO
  std::array<std::vector<double>, 4> tau;  // RA, RH, LH, LA
  std::array<double, 4> theta_end{};       // RA, RH, LH, LA
  double phi_dot_end = 0.0;
  double cop_static_end = 0.0;  // x_G − y_G tan α of the final joint angles, zmpctl kinematics
};

const char* const kJoints[4] = {"right_ankle", "right_hip", "left_hip", "left_ankle"};
const char* const kCells[4] = {"right_outer", "right_inner", "left_inner", "left_outer"};

Trace run_weight_shift(std::vector<std::string> set, int log_every = 1) {
  set.push_back("run.log_every=" + std::to_string(log_every));
  LoadOptions o;
  o.set = set;
  const Scenario sc = load_scenario(test::source_path("configs/scenarios/weight_shift.json").string(), o);
  const RobotModel& model = sc.robot;
  // This is docs/model.md's robot (§2.1), with feet of some small mass.
  REQUIRE(model.links().size() == 5);
  REQUIRE(model.links()[model.link_index("body")].mass_kg == doctest::Approx(kM));
  REQUIRE(model.links()[model.link_index("right_leg")].mass_kg == doctest::Approx(kMLeg));
  REQUIRE(model.links()[model.link_index("left_leg")].mass_kg == doctest::Approx(kMLeg));
  Trace tr;
  tr.alpha = sc.environment.slope_rad;
  tr.foot_mass = model.links()[model.link_index("right_foot")].mass_kg;
  REQUIRE(model.links()[model.link_index("left_foot")].mass_kg == doctest::Approx(tr.foot_mass));
  tr.total_weight = model.total_mass_kg() * kG;
  tr.x_f = -model.joints()[model.joint_index("right_ankle")].anchor_m.x;

  Runner runner(sc, test::registry());
  tr.result = runner.run(test::temp_dir("weight_shift"));
  const Recorder& rec = runner.recorder();
  const std::size_t ct = rec.column("t"), cc = rec.column("cop"), cp = rec.column("phi"), cs = rec.column("support");
  std::array<std::size_t, 4> cf{}, cq{};
  for (int k = 0; k < 4; ++k) {
    cf[k] = rec.column(std::string("f.") + kCells[k]);
    cq[k] = rec.column(std::string("tau.") + kJoints[k]);
    REQUIRE(cf[k] != Recorder::npos);
    REQUIRE(cq[k] != Recorder::npos);
  }
  // Row 0 is the state before the first physics step (no contact force yet, CoP undefined).
  for (std::size_t i = 1; i < rec.rows(); ++i) {
    const double* r = rec.row(i);
    tr.t.push_back(r[ct]);
    tr.cop.push_back(r[cc]);
    tr.phi.push_back(r[cp]);
    tr.support.push_back(r[cs]);
    for (int k = 0; k < 4; ++k) {
      tr.f[k].push_back(r[cf[k]]);
      tr.tau[k].push_back(r[cq[k]]);
    }
  }
  const State& st = runner.state();
  for (int k = 0; k < 4; ++k) tr.theta_end[k] = st.theta_rad[model.joint_index(kJoints[k])];
  tr.phi_dot_end = st.phi_dot_radps;
  // Independent of the load cells: the static CoP of the final posture from the joint angles,
  // with the right foot flat at its reference place (docs/model.md §2.5: P = x_G − y_G tan α).
  LinkPoses poses{};
  forward_kinematics(model, model.link_index("right_foot"), Pose2{},
                     std::span<const double>(st.theta_rad.data(), model.joints().size()), poses);
  const Vec2 g = center_of_mass(model, poses);
  tr.cop_static_end = g.x - g.y * std::tan(tr.alpha);
  return tr;
}

double first_crossing(const Trace& tr, double level) {
  for (std::size_t i = 1; i < tr.t.size(); ++i)
    if (tr.cop[i] >= level) {
      const double a = (level - tr.cop[i - 1]) / (tr.cop[i] - tr.cop[i - 1]);
      return tr.t[i - 1] + a * (tr.t[i] - tr.t[i - 1]);
    }
  return NAN;
}

double at(const Trace& tr, const std::vector<double>& v, double t) {
  for (std::size_t i = 1; i < tr.t.size(); ++i)
    if (tr.t[i] >= t) {
      const double a = (t - tr.t[i - 1]) / (tr.t[i] - tr.t[i - 1]);
      return v[i - 1] + a * (v[i] - v[i - 1]);
    }
  return v.back();
}

/// Last time |P − P_d| ≥ band (docs/model.md §3.3: "|P−50| < 1 mm after").
double settling_time(const Trace& tr, double band) {
  double ts = 0.0;
  for (std::size_t i = 0; i < tr.t.size(); ++i)
    if (!(std::abs(tr.cop[i] - kPd) < band)) ts = tr.t[i];
  return ts;
}

struct Sample {
  double t, phi, cop_mm;
};

struct Case {
  std::string name;
  std::vector<std::string> set;
  double alpha, x_f, duration_s;
  double phi_inf_massless;                   // docs/model.md §3.3 φ(∞)
  std::array<double, 4> theta_inf_massless;  // RA, RH, LH, LA
  double tau_phi_inf_massless;
  double t38, p_max_mm, t_p_max, t_settle_1mm;  // from the reference (with_reference)
  std::vector<Sample> samples;                  // the reference's (t, φ, P) at 1 … 15 s
  double min_force_n;                           // the contact-force floor asserted for HIPW
};

const std::vector<std::string> kXf10 = {"robot=../robots/biped5_xf10.json"};

/// Fills the transient of case @p c (P ≥ 38 mm, P_max and when, settling within 1 mm) and, with
/// @p samples, its (t, φ, P) samples at 1 … 15 s from the reference tool's output
/// (tests/data/reference/weight_shift_{summary,samples}.csv, tools/reference/weight_shift.py).
Case with_reference(Case c, bool samples) {
  bool found = false;
  for (const auto& r : test::read_reference("weight_shift_summary.csv"))
    if (r.text("case") == c.name) {
      c.t38 = r.num("t_p38_s");
      c.p_max_mm = r.num("p_max_mm");
      c.t_p_max = r.num("t_p_max_s");
      c.t_settle_1mm = r.num("t_settle_1mm_s");
      found = true;
    }
  REQUIRE(found);
  if (samples) {
    for (const auto& r : test::read_reference("weight_shift_samples.csv"))
      if (r.text("case") == c.name && r.num("t_s") <= 15.0)
        c.samples.push_back({r.num("t_s"), r.num("phi_rad"), r.num("p_mm")});
    REQUIRE(c.samples.size() == 8);
  }
  return c;
}

void check_case(const Case& c) {
  CAPTURE(c.name);
  std::vector<std::string> set = c.set;
  set.push_back("run.duration_s=" + std::to_string(c.duration_s));
  const Trace tr = run_weight_shift(set);
  REQUIRE(tr.result.exit_code == kExitOk);
  REQUIRE(tr.t.size() > 1000);
  REQUIRE(tr.alpha == doctest::Approx(c.alpha));
  REQUIRE(tr.x_f == doctest::Approx(c.x_f));

  // --- Independent equilibria. With massless feet they must be docs/model.md's table (this checks
  // the derivation in this file, not zmpctl); with the robot's feet they are what zmpctl must reach.
  const Equilibrium e0 = static_equilibrium(c.x_f, c.alpha, 0.0);
  CHECK(std::abs(e0.pose.phi - c.phi_inf_massless) < 1e-5);
  CHECK(std::abs(e0.pose.theta_ra - c.theta_inf_massless[0]) < 1e-5);
  CHECK(std::abs(e0.pose.theta_rh - c.theta_inf_massless[1]) < 1e-5);
  CHECK(std::abs(e0.pose.theta_lh - c.theta_inf_massless[2]) < 1e-5);
  CHECK(std::abs(e0.pose.theta_la - c.theta_inf_massless[3]) < 1e-5);
  CHECK(std::abs(e0.tau_phi - c.tau_phi_inf_massless) < 1e-4);
  const Equilibrium e = static_equilibrium(c.x_f, c.alpha, tr.foot_mass);
  if (c.x_f == kLB) {
    // Parallelogram closed form with ρ' (docs/model.md §2.3): φ(∞) = α + asin(P_d cos α / (2ρ')).
    const double rho = (2 * kMLeg * kLc + kM * kL) / (2 * (2 * kMLeg + kM + 2 * tr.foot_mass));
    CHECK(std::abs(e.pose.phi - (c.alpha + std::asin(kPd * std::cos(c.alpha) / (2 * rho)))) < 1e-9);
  }
  const double foot_shift = e.pose.phi - e0.pose.phi;  // 2.77–2.89 mrad for 0.02 kg feet
  INFO("foot-mass shift of phi(inf) = ", foot_shift * 1e3, " mrad; phi(inf) with feet = ", e.pose.phi);

  // --- Settled state (docs/model.md §3.3: P(∞) = 50 mm), over the last 2 s.
  const double p_end = tr.cop.back();
  double p_dev = 0.0, phi_dev = 0.0;
  for (std::size_t i = 0; i < tr.t.size(); ++i)
    if (tr.t[i] >= c.duration_s - 2.0) {
      p_dev = std::max(p_dev, std::abs(tr.cop[i] - kPd));
      phi_dev = std::max(phi_dev, std::abs(tr.phi[i] - e.pose.phi));
    }
  CHECK(p_dev < 1e-4);
  CHECK(phi_dev < 5e-4);
  CHECK(std::abs(tr.theta_end[0] - e.pose.theta_ra) < 1e-3);
  CHECK(std::abs(tr.theta_end[3] - e.pose.theta_la) < 1e-3);
  CHECK(std::abs(tr.theta_end[1] - e.pose.theta_rh) < 1e-3);
  CHECK(std::abs(tr.theta_end[2] - e.pose.theta_lh) < 1e-3);
  // At rest: residual sway rate below the 1.7 rad/s mode's rate for ~0.15 mm of P.
  CHECK(std::abs(tr.phi_dot_end) < 2e-3);
  // Kinematic static CoP of the final posture (zmpctl FK + CoG, not the load cells) is P_d,
  // and equals the CoP measured by the load cells: the robot is at rest with P = P_d.
  CHECK(std::abs(tr.cop_static_end - kPd) < 1e-4);
  CHECK(std::abs(tr.cop_static_end - p_end) < 5e-5);
  // The held torques carry gravity: Jᵀτ = dV/dφ at the equilibrium (feet do not move, so they do
  // not enter). dτ_φ/dP ≈ F_all ≈ 49 N·m/m, so 0.01 N·m ≈ 0.2 mm of P.
  std::array<double, 4> tau_end{};
  for (int k = 0; k < 4; ++k) tau_end[k] = tr.tau[k].back();
  CHECK(std::abs(tau_phi_of(tr.theta_end, tau_end) - e.tau_phi) < 0.01);

  // --- Transient (docs/model.md §3.3 columns).
  CHECK(first_crossing(tr, 0.038) == doctest::Approx(c.t38).epsilon(0.02));
  const auto imax = static_cast<std::size_t>(std::max_element(tr.cop.begin(), tr.cop.end()) - tr.cop.begin());
  CHECK(std::abs(tr.cop[imax] * 1e3 - c.p_max_mm) < 1.0);
  CHECK(std::abs(tr.t[imax] - c.t_p_max) < 0.1);
  CHECK(settling_time(tr, 1e-3) == doctest::Approx(c.t_settle_1mm).epsilon(0.10));

  const double k = (2 * kMLeg + kM + 2 * tr.foot_mass) / (2 * kMLeg + kM);
  for (const Sample& s : c.samples) {
    CAPTURE(s.t);
    CHECK(std::abs(at(tr, tr.cop, s.t) * 1e3 - s.cop_mm) < 0.5);
    const double phi_mapped = c.alpha + std::asin(k * std::sin(s.phi - c.alpha));
    CHECK(std::abs(at(tr, tr.phi, s.t) - phi_mapped) < 1.5e-3);
  }

  // --- HIPW (docs/model.md §3.2): ankle torques zero throughout, every contact loaded (no foot rolls),
  // double support throughout. The robot is released at rest on unloaded soft contacts: their
  // load builds up over the first ~2 ms (the right foot touches one tick before the left) and
  // settles within ~10 ms, a contact-onset transient that the welded reference does not have, so
  // the contact checks start at 10 ms.
  double max_ankle = 0.0, min_f = 1e9;
  bool always_double = true;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    max_ankle = std::max({max_ankle, std::abs(tr.tau[0][i]), std::abs(tr.tau[3][i])});
    if (tr.t[i] < 0.01) continue;
    for (int j = 0; j < 4; ++j) min_f = std::min(min_f, tr.f[j][i]);
    always_double = always_double && tr.support[i] == static_cast<double>(static_cast<int>(Support::double_support));
  }
  INFO("min contact force ", min_f, " N, max |ankle torque| ", max_ankle, " N m");
  CHECK(max_ankle == 0.0);
  CHECK(always_double);
  CHECK(min_f > c.min_force_n);
  // At rest the normal load is the weight's component normal to the slope (tilted gravity).
  double f_end = 0;
  for (int j = 0; j < 4; ++j) f_end += tr.f[j].back();
  CHECK(f_end == doctest::Approx(tr.total_weight * std::cos(c.alpha)).epsilon(1e-3));
}

}  // namespace

// D1: parallelogram, flat ground. docs/model.md's minimum contact force with HIPW is 2.57 N (right
// foot, at the overshoot); > 1 N asserts that all four cells stay clearly loaded.
TEST_CASE("weight_shift.json D1 (x_f = 0.07, alpha = 0) matches docs/model.md 3.3 on ODE with real contacts") {
  check_case(with_reference(
      {"D1", {}, 0.0, 0.07, 30.0, 0.339837, {0.339837, 1.910633, 1.230959, -0.339837}, -2.4525, 0, 0, 0, 0, {}, 1.0},
      true));
}

// D2: parallelogram on the 0.2 rad slope (docs/model.md: min contact force 2.51 N).
TEST_CASE("weight_shift.json D2 (x_f = 0.07, alpha = 0.2) matches docs/model.md 3.3 on ODE with real contacts") {
  check_case(with_reference({"D2",
                             {"environment.slope_rad=0.2"},
                             0.2,
                             0.07,
                             30.0,
                             0.532798,
                             {0.532798, 2.103594, 1.037998, -0.532798},
                             -2.4036,
                             0,
                             0,
                             0,
                             0,
                             {},
                             1.0},
                            true));
}

// D3: trapezoid (x_f = 0.10), flat ground. docs/model.md gives no minimum force for D3/D4; the feet
// span [80, 120] mm, far from the 50 mm CoP, so only "loaded" (> 0.5 N, well above contact
// noise) is asserted.
TEST_CASE("weight_shift.json D3 (x_f = 0.10, alpha = 0) matches docs/model.md 3.3 on ODE with real contacts") {
  check_case(with_reference(
      {"D3", kXf10, 0.0, 0.10, 30.0, 0.344698, {0.509513, 2.239383, 1.231840, -0.179883}, -2.5567, 0, 0, 0, 0, {}, 0.5},
      true));
}

// D4: trapezoid on the slope. The slowest case (|P−50| < 1 mm only after 19.24 s), so 45 s. No
// P(t) samples: the run starts with τ_f0 = 0, not docs/model.md's −5.256e-4 (see the file comment);
// that start is also why D4 crosses 38 mm ~1.4 % early while D1–D3 are within 0.3 %.
TEST_CASE("weight_shift.json D4 (x_f = 0.10, alpha = 0.2) matches docs/model.md 3.3 on ODE with real contacts") {
  std::vector<std::string> set = kXf10;
  set.push_back("environment.slope_rad=0.2");
  check_case(with_reference(
      {"D4", set, 0.2, 0.10, 45.0, 0.539301, {0.731675, 2.586809, 0.939531, -0.346928}, -2.6825, 0, 0, 0, 0, {}, 0.5},
      false));
}

// Paper-literal eq. (38) with p = 0 (docs/model.md §3.2): τ = τ_φ/4·[1, 1, −1, −1] for the
// parallelogram. Welded feet: the motion is the same as with HIPW (the distribution only changes
// null-space loads), and the right-outer contact force goes tensile. Quasi-statically (§2.5 with
// P·F_all = −τ_φ, feet at the ankles): F_RO = F_all·[1/4 − P(1/x_f + 1/ℓ_f)/8], which is
// −7.445 N at P = 50 mm for massless feet and −9.55 N at P_max = 55.35 mm — docs/model.md's "−9.56 N"
// is this minimum over the run (§3.3: "Minimum contact forces ... With MP, −9.56 N"), reached at
// the overshoot, not the settled value at 50 mm. dF_RO/dP = −F_all(1/x_f + 1/ℓ_f)/8 ≈ −0.40 N/mm,
// so the 1 mm P_max tolerance above is 0.4 N of F_RO.
TEST_CASE("weight_shift.json with the literal pseudo-inverse (welded feet) needs a tensile right-outer contact") {
  const Trace tr = run_weight_shift({"environment.contact=welded", "run.duration_s=30",
                                     "phases.shift.laws.shift.params.distribution=pseudo_inverse"});
  REQUIRE(tr.result.exit_code == kExitOk);
  const Equilibrium e = static_equilibrium(kLB, 0.0, tr.foot_mass);
  double p_dev = 0.0, phi_dev = 0.0;
  for (std::size_t i = 0; i < tr.t.size(); ++i)
    if (tr.t[i] >= 28.0) {
      p_dev = std::max(p_dev, std::abs(tr.cop[i] - kPd));
      phi_dev = std::max(phi_dev, std::abs(tr.phi[i] - e.pose.phi));
    }
  CHECK(p_dev < 1e-4);
  CHECK(phi_dev < 5e-4);
  const auto imax = static_cast<std::size_t>(std::max_element(tr.cop.begin(), tr.cop.end()) - tr.cop.begin());
  CHECK(std::abs(tr.cop[imax] * 1e3 - 55.35) < 1.0);
  // Distribution: all four torques equal in size, signs [+, +, −, −] (for τ_φ < 0: [−, −, +, +]),
  // and τ_φ = 4·τ_RA = −P·F_all at rest.
  const double t_ra = tr.tau[0].back();
  CHECK(tr.tau[1].back() == doctest::Approx(t_ra).epsilon(1e-6));
  CHECK(tr.tau[2].back() == doctest::Approx(-t_ra).epsilon(1e-6));
  CHECK(tr.tau[3].back() == doctest::Approx(-t_ra).epsilon(1e-6));
  CHECK(4 * t_ra == doctest::Approx(-tr.cop.back() * tr.total_weight).epsilon(0.01));
  // Contact forces from the weld reaction (docs/model.md §2.5): settled and the minimum over the run.
  const double x_f = kLB;
  const double f_ro_static = tr.total_weight * (0.25 - tr.cop.back() * (1 / x_f + 1 / kLf) / 8);
  CHECK(std::abs(tr.f[0].back() - f_ro_static) < 0.1);
  CHECK(tr.f[0].back() < -7.0);
  const double min_ro = *std::min_element(tr.f[0].begin(), tr.f[0].end());
  INFO("F_RO settled ", tr.f[0].back(), " N (closed form ", f_ro_static, "), min ", min_ro, " N");
  const double scale = tr.total_weight / ((2 * kMLeg + kM) * kG);  // 1.008: foot weight
  CHECK(std::abs(min_ro - (-9.56 * scale)) < 0.4);
  // F_RO − F_RI = τ_RA/ℓ_f on the right foot (its CoM is at the ankle).
  CHECK(tr.f[0].back() - tr.f[1].back() == doctest::Approx(t_ra / kLf).epsilon(1e-3));
}

// The same distribution with real (unilateral) contacts cannot hold. Quasi-statically F_RO reaches
// zero at P* = 2/(1/x_f + 1/ℓ_f) = 31.11 mm (F_all cancels, so the foot mass does not enter; the
// ramp is slow, P_d ≈ 30 mm there): the right foot then rolls onto its inner edge, the CoP cannot
// follow P_d, and the robot falls.
TEST_CASE("weight_shift.json with the literal pseudo-inverse and real contacts loses the right foot") {
  const Trace tr = run_weight_shift({"phases.shift.laws.shift.params.distribution=pseudo_inverse"}, 10);
  CHECK(tr.result.exit_code == kExitFell);
  CHECK(tr.result.fell);
  std::size_t i0 = tr.t.size();
  for (std::size_t i = 0; i < tr.t.size(); ++i)
    if (tr.t[i] >= 0.01 && tr.f[0][i] < 0.05) {  // after the contact-onset transient
      i0 = i;
      break;
    }
  REQUIRE(i0 < tr.t.size());
  const double p_star = 2.0 / (1.0 / kLB + 1.0 / kLf);
  INFO("F_RO = 0 at t = ", tr.t[i0], " s, P = ", tr.cop[i0] * 1e3, " mm (predicted ", p_star * 1e3, ")");
  CHECK(std::abs(tr.cop[i0] - p_star) < 5e-4);
  // Double support is lost (the right foot lifts) before the ramp ends.
  double t_lost = -1.0;
  for (std::size_t i = 0; i < tr.t.size(); ++i)
    if (tr.t[i] >= 0.01 && tr.support[i] != static_cast<double>(static_cast<int>(Support::double_support))) {
      t_lost = tr.t[i];
      break;
    }
  CHECK(t_lost > tr.t[i0]);
  CHECK(t_lost < 5.0);
}
