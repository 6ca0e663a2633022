// Conditions as margins, loop-at-a-time margins, root locus over K_p, response simulation.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "analysis_detail.hpp"

namespace zmpctl::analyze {

using nlohmann::json;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
bool stable(const Eigen::MatrixXd& a) { return max_real(eigenvalues(a)) < 0.0; }
}  // namespace

json conditions_cop_balance(double kd, double kp, double kf, double inertia, double al, double l) {
  // Theorem 1 (docs/model.md §1.3): (5) K_p > A L, (6) (ℓ/I) K_d > K_f > 0, (7) (K_d ℓ − K_f I) K_p > K_d ℓ A L.
  const double lhs7 = (kd * l - kf * inertia) * kp, rhs7 = kd * l * al;
  json j;
  j["plant"] = {{"inertia_kgm2", inertia}, {"al_nm", al}, {"half_length_m", l}};
  j["gains"] = {{"kd", kd}, {"kp", kp}, {"kf", kf}};
  j["eq5"] = {{"holds", kp > al && al > 0.0}, {"kp", kp}, {"bound", al}, {"margin", kp - al}, {"ratio", kp / al}};
  j["eq6"] = {{"holds", (l / inertia) * kd > kf && kf > 0.0},
              {"kf", kf},
              {"bound", (l / inertia) * kd},
              {"margin", (l / inertia) * kd - kf},
              {"ratio", (l / inertia) * kd / kf}};
  j["eq7"] = {{"holds", lhs7 > rhs7}, {"lhs", lhs7}, {"rhs", rhs7}, {"margin", lhs7 - rhs7}, {"ratio", lhs7 / rhs7}};
  j["slow_pole_estimate"] = -kf * al / ((kp - al) * l);
  return j;
}

json conditions_weight_shift(double kd, double kp, double kf, double m_phi, double k_g, double f_all) {
  // docs/model.md §3.1: M_φ F s³ + (K_d F − M_φ K_f) s² + (K_p − k_g) F s + K_f k_g, Routh–Hurwitz.
  const double lhs = (kd * f_all - m_phi * kf) * (kp - k_g), rhs = m_phi * kf * k_g;
  json j;
  j["plant"] = {{"m_phi_kgm2", m_phi}, {"k_g_nm", k_g}, {"force_total_n", f_all}};
  j["gains"] = {{"kd", kd}, {"kp", kp}, {"kf", kf}};
  j["kp_gt_kg"] = {{"holds", kp > k_g}, {"kp", kp}, {"bound", k_g}, {"margin", kp - k_g}, {"ratio", kp / k_g}};
  j["kf_range"] = {{"holds", kd * f_all / m_phi > kf && kf > 0.0},
                   {"kf", kf},
                   {"bound", kd * f_all / m_phi},
                   {"margin", kd * f_all / m_phi - kf},
                   {"ratio", kd * f_all / m_phi / kf}};
  j["hurwitz"] = {{"holds", lhs > rhs}, {"lhs", lhs}, {"rhs", rhs}, {"margin", lhs - rhs}, {"ratio", lhs / rhs}};
  j["hold"] = kp > k_g && kd * f_all / m_phi > kf && kf > 0.0 && lhs > rhs;
  const std::array<double, 4> poly = {m_phi * f_all, kd * f_all - m_phi * kf, (kp - k_g) * f_all, kf * k_g};
  j["paper_cubic"] = poly;
  json roots = json::array();
  for (const auto& p : cubic_roots(poly)) {
    const double wn = std::abs(p);
    roots.push_back({{"re", p.real()}, {"im", p.imag()}, {"damping", wn > 0 ? -p.real() / wn : 1.0}});
  }
  j["paper_cubic_poles"] = roots;
  return j;
}

std::vector<std::complex<double>> cubic_roots(const std::array<double, 4>& a) {
  Eigen::Matrix3d comp = Eigen::Matrix3d::Zero();
  comp(0, 0) = -a[1] / a[0];
  comp(0, 1) = -a[2] / a[0];
  comp(0, 2) = -a[3] / a[0];
  comp(1, 0) = 1.0;
  comp(2, 1) = 1.0;
  return eigenvalues(comp);
}

json margins_at(const LinearBlocks& b, std::size_t joint, const std::string& name) {
  json j = {{"joint", name}};
  if (!stable(continuous_closed_loop(b).A)) {
    j["note"] = "the nominal closed loop is unstable";
    return j;
  }
  // Gain interval: scale this actuator's torque by k, others nominal.
  auto ok = [&](double k) { return stable(continuous_closed_loop_scaled(b, joint, k)); };
  auto edge = [&](double inside, double outside) {
    for (int i = 0; i < 60; ++i) {
      const double mid = std::sqrt(inside * outside);
      (ok(mid) ? inside : outside) = mid;
    }
    return std::sqrt(inside * outside);
  };
  double hi = kNaN, lo = kNaN;
  for (double k = 1.1; k <= 1e4; k *= 1.1)
    if (!ok(k)) {
      hi = edge(k / 1.1, k);
      break;
    }
  for (double k = 1.0 / 1.1; k >= 1e-4; k /= 1.1)
    if (!ok(k)) {
      lo = edge(k * 1.1, k);
      break;
    }
  j["gain_interval"] = {{"lower", std::isnan(lo) ? json(nullptr) : json(lo)},
                        {"upper", std::isnan(hi) ? json(nullptr) : json(hi)}};
  j["gain_margin_db"] = {{"lower", std::isnan(lo) ? json(nullptr) : json(20.0 * std::log10(lo))},
                         {"upper", std::isnan(hi) ? json(nullptr) : json(20.0 * std::log10(hi))}};
  // Phase margin at the gain crossovers of L(jω) (loop broken at this actuator).
  const OpenLoop ol = open_loop_at(b, joint);
  json cross = json::array(), phase_cross = json::array();
  double w_prev = 1e-3;
  std::complex<double> l_prev = ol.at({0.0, w_prev});
  double pm_min = std::numeric_limits<double>::infinity();
  for (int i = 1; i <= 4000; ++i) {
    const double w = 1e-3 * std::pow(10.0, 8.0 * i / 4000.0);
    const std::complex<double> l = ol.at({0.0, w});
    if ((std::abs(l_prev) - 1.0) * (std::abs(l) - 1.0) < 0.0) {
      const double pm = std::remainder(std::arg(l) * 180.0 / std::numbers::pi + 180.0, 360.0);
      cross.push_back({{"frequency_radps", w}, {"phase_margin_deg", pm}});
      pm_min = std::min(pm_min, std::abs(pm));
    }
    if (l_prev.imag() * l.imag() < 0.0 && l.real() < 0.0)
      phase_cross.push_back({{"frequency_radps", w}, {"gain_margin_db", -20.0 * std::log10(std::abs(l))}});
    w_prev = w;
    l_prev = l;
  }
  j["gain_crossovers"] = cross;
  j["phase_crossovers"] = phase_cross;
  j["phase_margin_deg"] = std::isfinite(pm_min) ? json(pm_min) : json(nullptr);
  j["note"] =
      "loop broken at this actuator, the other loops closed; L(s) = -(controller torque)/(applied torque); continuous "
      "model";
  return j;
}

json root_locus(PhaseModel& pm, const Scenario& /*s*/, const Eigen::VectorXd& r, PhaseFigures& fig) {
  ClosedLoop& loop = *pm.loop;
  LawModel& law = *loop.laws()[pm.primary];
  const double kp0 = law.gain("kp");
  fig.gain_name = "kp";
  fig.gain_nominal = kp0;
  json j = {{"law", pm.law_names[pm.primary]}, {"gain", "kp"}, {"nominal", kp0}};
  if (!(kp0 > 0.0)) {
    j["note"] = "K_p is 0: nothing to sweep";
    return j;
  }
  bool prev_stable = false;
  double prev_k = 0.0;
  json boundaries = json::array();
  std::string why;
  for (int i = 0; i <= 160; ++i) {
    const double k = kp0 * std::pow(10.0, -2.0 + 3.0 * i / 160.0);  // 0.01 … 10 × nominal
    law.set_gain("kp", k);
    if (!loop.solve_equilibrium(r, why)) continue;
    const auto poles = eigenvalues(continuous_closed_loop(loop.linearize()).A);
    for (const auto& p : poles) fig.locus.push_back({k, p.real(), p.imag()});
    const bool st = max_real(poles) < 0.0;
    if (i > 0 && st != prev_stable)
      boundaries.push_back({{"between", {prev_k, k}}, {"becomes", st ? "stable" : "unstable"}});
    prev_stable = st;
    prev_k = k;
  }
  law.set_gain("kp", kp0);
  loop.solve_equilibrium(r, why);
  j["range"] = {kp0 * 0.01, kp0 * 10.0};
  j["stability_changes"] = boundaries;
  return j;
}

json simulate_response(PhaseModel& pm, const Scenario& s, const Eigen::VectorXd& r_model, PhaseFigures* fig) {
  ClosedLoop& loop = *pm.loop;
  std::string why;
  json j;
  if (!loop.solve_equilibrium(r_model, why)) {
    j["error"] = why;
    return j;
  }
  const LinearBlocks b = loop.linearize();
  const std::vector<std::size_t> driven = loop.driven();
  const double T = s.run.control_period_s;
  const ClosedLoopMatrices dm = discrete_closed_loop(b, T, driven);
  const auto d = static_cast<Eigen::Index>(loop.dof());
  const auto nx = 2 * d, nw = static_cast<Eigen::Index>(loop.law_states()),
             np = static_cast<Eigen::Index>(driven.size());
  const auto n = static_cast<Eigen::Index>(s.robot.joints().size());
  const Eigen::VectorXd theta_op = loop.theta(), w_op = loop.w(), u_op = loop.torque();
  const Measurement m_op = loop.measurement();

  // Start of the phase: the entry posture at rest; the integrators as the plugins start them
  // (first phase: cop_balance from zero torque, τ_f = 0; the weight shift from the holding
  // torque, its equilibrium at the reference's start value); later phases at equilibrium.
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(nx), w_start = w_op;
  Eigen::VectorXd z0 = loop.basis().transpose() * (pm.theta_entry - theta_op);
  if (pm.initial_phase) {
    x0.head(d) = z0;
    if (pm.w_start_eq.size() == w_start.size()) w_start = pm.w_start_eq;
    for (std::size_t l = 0; l < pm.law_plugins.size(); ++l)
      if (pm.law_plugins[l] == "cop_balance") w_start[static_cast<Eigen::Index>(loop.law_state_offset(l))] = 0.0;
  }
  Eigen::VectorXd r0(static_cast<Eigen::Index>(pm.refs.size()));
  for (std::size_t k = 0; k < pm.refs.size(); ++k) r0[static_cast<Eigen::Index>(k)] = pm.refs[k].sample(0.0);
  const Measurement m_start = loop.measure(x0.head(d), Eigen::VectorXd::Zero(d), nullptr);
  const Eigen::VectorXd u_start = pm.initial_phase ? loop.law_output(w_start, r0, m_start) : u_op;
  Eigen::VectorXd X = Eigen::VectorXd::Zero(dm.A.rows());
  X.head(nx) = x0;
  X.segment(nx, nw) = w_start - w_op;
  for (Eigen::Index k = 0; k < np; ++k) {
    const auto jj = static_cast<Eigen::Index>(driven[static_cast<std::size_t>(k)]);
    X[nx + nw + k] = pm.initial_phase ? u_start[jj] - u_op[jj] : 0.0;  // the torque before the first tick (bumpless)
  }
  (void)u_start;

  // Outputs: the primary coordinate and the torques.
  const bool shift = pm.law_plugins[pm.primary] == "cop_weight_shift";
  Eigen::MatrixXd s_sel = Eigen::MatrixXd::Zero(np, n);
  for (Eigen::Index k = 0; k < np; ++k) s_sel(k, static_cast<Eigen::Index>(driven[static_cast<std::size_t>(k)])) = 1.0;
  Eigen::RowVectorXd out_x, out_p;
  double out0 = 0.0;
  std::string signal, unit;
  if (shift) {
    const Eigen::RowVectorXd cop_y = signal_row(loop, [](const Measurement& m) { return m.cop; });
    out_x = cop_y * b.C;
    out_p = cop_y * b.D * s_sel.transpose();
    out0 = m_op.cop;
    signal = "cop";
    unit = "m";
  } else {
    const auto jj = static_cast<Eigen::Index>(pm.balance_joint);
    out_x = b.C.row(jj);
    out_p = Eigen::RowVectorXd::Zero(np);
    out0 = theta_op[jj];
    signal = "theta." + s.robot.joints()[pm.balance_joint].name;
    unit = "rad";
  }
  // u_k = Dw (C x + D Sᵀ p) + Cw w + Dr r  (deviations)
  const Eigen::MatrixXd ux = b.Dw * b.C, uw = b.Cw, up = b.Dw * b.D * s_sel.transpose(), ur = b.Dr;

  const double duration = std::min(std::max(s.run.duration_s, 1.0), 600.0);
  const auto steps = static_cast<long>(std::llround(duration / T));
  const long every = std::max<long>(1, steps / 4000);
  const double y0 = out0 + (out_x * X.head(nx))(0) + (np > 0 ? (out_p * X.tail(np))(0) : 0.0);
  const double y_final = out0;
  std::vector<double> ts, ys;
  ts.reserve(static_cast<std::size_t>(steps + 1));
  ys.reserve(static_cast<std::size_t>(steps + 1));
  double peak_tau = 0.0, y_max = -1e300, t_max = 0.0;
  // The peak is taken in the direction of the reference's change (a shift to the right goes down).
  const double dir = shift && !pm.refs.empty() && pm.refs[0].end < pm.refs[0].start ? -1.0 : 1.0;
  std::size_t peak_joint = 0;
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * T;
    Eigen::VectorXd rd(static_cast<Eigen::Index>(pm.refs.size()));
    for (std::size_t q = 0; q < pm.refs.size(); ++q)
      rd[static_cast<Eigen::Index>(q)] = pm.refs[q].sample(t) - loop.r()[static_cast<Eigen::Index>(q)];
    const double y = out0 + (out_x * X.head(nx))(0) + (np > 0 ? (out_p * X.tail(np))(0) : 0.0);
    const Eigen::VectorXd u = u_op + ux * X.head(nx) + uw * X.segment(nx, nw) +
                              (np > 0 ? Eigen::VectorXd(up * X.tail(np)) : Eigen::VectorXd::Zero(n)) +
                              (rd.size() > 0 ? Eigen::VectorXd(ur * rd) : Eigen::VectorXd::Zero(n));
    for (std::size_t jj : driven)
      if (std::abs(u[static_cast<Eigen::Index>(jj)]) > peak_tau) {
        peak_tau = std::abs(u[static_cast<Eigen::Index>(jj)]);
        peak_joint = jj;
      }
    ts.push_back(t);
    ys.push_back(y);
    if (dir * y > y_max) {
      y_max = dir * y;
      t_max = t;
    }
    if (fig && k % every == 0) {
      const double ref = pm.refs.empty() || !shift ? kNaN : pm.refs[0].sample(t);
      fig->response.push_back({t, y, ref});
    }
    X = dm.A * X + (rd.size() > 0 ? Eigen::VectorXd(dm.Br * rd) : Eigen::VectorXd::Zero(X.size()));
  }
  if (fig) {
    fig->signal = signal;
    fig->signal_unit = unit;
  }
  // Settling (docs/model.md §1.5): last time |y − y∞| exceeds 2 % of the change (and a fixed band).
  const double change = std::abs(shift ? (pm.refs.empty() ? 0.0 : pm.refs[0].end - pm.refs[0].start) : (y0 - y_final));
  const double target = shift && !pm.refs.empty() ? pm.refs[0].end : y_final;
  auto last_outside = [&](double band) {
    for (std::size_t k = ys.size(); k-- > 0;)
      if (std::abs(ys[k] - target) > band) return k + 1 < ts.size() ? ts[k + 1] : kNaN;
    return 0.0;
  };
  j["signal"] = signal;
  j["unit"] = unit;
  j["model"] = shift ? "discrete linear closed loop about the equilibrium at reference " + std::to_string(loop.r()[0]) +
                           ", driven by the reference profile"
                     : "discrete linear closed loop from the scenario's initial state";
  j["duration_s"] = duration;
  j["initial"] = y0;
  j["final"] = y_final;
  j["settle_time_2pct_s"] = change > 0.0 ? json(last_outside(0.02 * change)) : json(nullptr);
  if (!shift) j["settle_time_1mrad_s"] = last_outside(1e-3);
  y_max *= dir;
  if (shift) {
    j["peak"] = y_max;
    j["peak_time_s"] = t_max;
    j["overshoot"] = dir * (y_max - (pm.refs.empty() ? y_final : pm.refs[0].end));
    j["overshoot_pct"] = change > 0.0 ? 100.0 * dir * (y_max - pm.refs[0].end) / change : 0.0;
    j["within_1mm_after_s"] = last_outside(1e-3);
    j["final"] = pm.refs.empty() ? y_final : pm.refs[0].end;
  }
  j["peak_torque_nm"] = peak_tau;
  j["peak_torque_joint"] = s.robot.joints()[peak_joint].name;
  const double limit = std::min(s.actuator.torque_limit_nm[peak_joint] > 0.0 ? s.actuator.torque_limit_nm[peak_joint]
                                                                             : std::numeric_limits<double>::infinity(),
                                s.robot.joints()[peak_joint].torque_limit_nm);
  j["torque_limit_nm"] = std::isfinite(limit) ? json(limit) : json(nullptr);
  j["within_torque_limit"] = !std::isfinite(limit) || peak_tau <= limit;
  // The last sample of a shift compared with its reference end: P settles where P_d ends.
  (void)y_final;
  return j;
}

Augmented augmented_model(PhaseModel& pm, const OpAnalysis& op) {
  Augmented a;
  ClosedLoop& loop = *pm.loop;
  const std::string& plugin = pm.law_plugins[pm.primary];
  if (loop.dof() != 1 || (plugin != "cop_balance" && plugin != "cop_weight_shift")) {
    a.why = "gain design needs one degree of freedom under cop_balance or cop_weight_shift";
    return a;
  }
  const LinearBlocks& b = op.blocks;
  const LawModel& law = *loop.laws()[pm.primary];
  const auto wl = static_cast<Eigen::Index>(loop.law_state_offset(pm.primary));
  const auto n = b.B.cols();
  const double kf = law.gain("kf"), kp = law.gain("kp"), kd = law.gain("kd");
  if (!(kf > 0.0)) {
    a.why = "K_f is 0: the law's output direction is not defined";
    return a;
  }
  const Eigen::VectorXd dist = b.Cw.col(wl) / kf;  // ∂τ/∂μ
  Eigen::RowVectorXd c_pos, c_vel;
  if (plugin == "cop_balance") {
    c_pos = b.C.row(static_cast<Eigen::Index>(pm.balance_joint));
    c_vel = b.C.row(n + static_cast<Eigen::Index>(pm.balance_joint));
  } else {
    const Eigen::RowVectorXd phi_y = signal_row(loop, [](const Measurement& m) { return m.phi; });
    c_pos = phi_y.head(n) * b.C.topRows(n);
    c_vel = phi_y.segment(n, n) * b.C.middleRows(n, n);
  }
  // u = Ku_x x + Cw w: split off the law's own scalar channel; the rest (other laws, the
  // distribution's dependence on θ at a non-zero τ_φ) stays in the plant.
  const Eigen::MatrixXd ku_x = b.Dw * b.C;  // (laws read no load cell in their output)
  const Eigen::RowVectorXd k_law = -kp * c_pos - kd * c_vel;
  const Eigen::MatrixXd e = ku_x - dist * k_law;
  const Eigen::MatrixXd ax = b.A + b.B * e;
  const Eigen::RowVectorXd bw = b.Bw.row(wl);
  a.a = Eigen::MatrixXd::Zero(3, 3);
  a.a.topLeftCorner(2, 2) = ax;
  a.a.block(2, 0, 1, 2) = bw * (b.C + b.D * e);
  a.a(2, 2) = b.Aw(wl, wl);
  a.b = Eigen::VectorXd::Zero(3);
  a.b.head(2) = b.B * dist;
  a.b[2] = (bw * b.D * dist)(0);
  a.c_pos = c_pos(0);
  a.c_vel = c_vel(1);
  a.ok = std::abs(c_pos(1)) < 1e-9 * std::abs(c_pos(0)) + 1e-12 &&
         std::abs(c_vel(0)) < 1e-9 * std::abs(c_vel(1)) + 1e-12 && std::abs(a.c_pos) > 0.0;
  if (!a.ok) a.why = "the law's coordinate is not a function of the reduced coordinate alone";
  return a;
}

}  // namespace zmpctl::analyze
