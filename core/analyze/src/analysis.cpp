// zmpctl analyze: per-phase linear analysis (poles, conditions, margins, locus, response).
#include "zmpctl/analyze/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "analysis_detail.hpp"
#include "zmpctl/laws/cop_balance_math.hpp"  // the plugin's own (5)–(7) algebra (header-only)
#include "zmpctl/law.hpp"

namespace zmpctl::analyze {

using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

json pole_json(std::complex<double> s) {
  const double wn = std::abs(s);
  json j = {{"re", s.real()}, {"im", s.imag()}, {"natural_frequency_radps", wn}};
  j["damping"] = wn > 0.0 ? -s.real() / wn : 1.0;
  j["time_constant_s"] = s.real() != 0.0 ? json(1.0 / std::abs(s.real())) : json(nullptr);
  return j;
}

json dpole_json(std::complex<double> z, double period_s) {
  json j = {{"re", z.real()}, {"im", z.imag()}, {"abs", std::abs(z)}};
  if (std::abs(z) > 1e-12) {
    const std::complex<double> s = std::log(z) / period_s;
    j["s_re"] = s.real();
    j["s_im"] = s.imag();
  } else {
    j["s_re"] = nullptr;  // a pure one-tick delay
    j["s_im"] = nullptr;
  }
  return j;
}

}  // namespace

double max_real(const std::vector<std::complex<double>>& p) {
  double m = -std::numeric_limits<double>::infinity();
  for (const auto& s : p) m = std::max(m, s.real());
  return m;
}

double max_abs(const std::vector<std::complex<double>>& p) {
  double m = 0.0;
  for (const auto& z : p) m = std::max(m, std::abs(z));
  return m;
}

/// 2 % settle estimate of the slowest pole, ln(50)/σ.
double settle_estimate(const std::vector<std::complex<double>>& p) {
  const double sigma = -max_real(p);
  return sigma > 0.0 ? std::log(50.0) / sigma : kNaN;
}

Eigen::RowVectorXd signal_row(const ClosedLoop& loop, const std::function<double(const Measurement&)>& f) {
  // d signal / d y by central differences of the estimator's formulas at the operating point.
  const Measurement m0 = loop.measurement();
  const auto n = m0.theta.size(), nc = m0.cells.size();
  Eigen::VectorXd y0(2 * n + nc);
  y0 << m0.theta, m0.theta_dot, m0.cells;
  Eigen::RowVectorXd row(y0.size());
  for (Eigen::Index k = 0; k < y0.size(); ++k) {
    const double h = 1e-6;
    auto eval = [&](double dy) {
      Eigen::VectorXd y = y0;
      y[k] += dy;
      Measurement m;
      m.theta = y.head(n);
      m.theta_dot = y.segment(n, n);
      m.cells = y.tail(nc);
      loop.estimator().derive(m);
      return f(m);
    };
    row[k] = (eval(h) - eval(-h)) / (2.0 * h);
  }
  return row;
}

OpAnalysis analyse_operating_point(PhaseModel& pm, const Scenario& s, const Eigen::VectorXd& r, const std::string& name,
                                   PhaseModel* whole, bool with_whole_loop) {
  OpAnalysis op;
  ClosedLoop& loop = *pm.loop;
  json& j = op.json;
  j["name"] = name;
  std::string why;
  if (!loop.solve_equilibrium(r, why)) {
    j["error"] = why;
    return op;
  }
  op.ok = true;
  const RobotModel& model = s.robot;
  const Measurement m = loop.measurement();
  const Eigen::VectorXd u0 = loop.torque();
  json th = json::object(), tq = json::object();
  for (std::size_t k = 0; k < model.joints().size(); ++k)
    th[model.joints()[k].name] = m.theta[static_cast<Eigen::Index>(k)];
  for (std::size_t k : loop.driven()) tq[model.joints()[k].name] = u0[static_cast<Eigen::Index>(k)];
  j["theta_rad"] = th;
  j["torque_nm"] = tq;
  j["phi_rad"] = m.phi;
  j["cop_m"] = m.cop;
  j["force_total_n"] = m.force_total;
  json refs = json::object();
  for (std::size_t k = 0; k < pm.refs.size(); ++k)
    refs[pm.refs[k].law + "." + pm.refs[k].channel] = r[static_cast<Eigen::Index>(k)];
  j["references"] = refs;
  json ws = json::object();
  for (std::size_t l = 0; l < pm.law_names.size(); ++l)
    if (loop.laws()[l]->states() > 0)
      ws[pm.law_names[l] + ".tau_f"] = loop.w()[static_cast<Eigen::Index>(loop.law_state_offset(l))];
  j["law_states"] = ws;

  op.blocks = loop.linearize();
  op.cont = continuous_closed_loop(op.blocks);
  op.driven = loop.driven();
  op.disc = discrete_closed_loop(op.blocks, s.run.control_period_s, op.driven);
  op.poles = eigenvalues(op.cont.A);
  op.dpoles = eigenvalues(op.disc.A);
  std::sort(op.dpoles.begin(), op.dpoles.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  json cp = json::array(), dp = json::array();
  for (const auto& p : op.poles) cp.push_back(pole_json(p));
  for (const auto& z : op.dpoles) dp.push_back(dpole_json(z, s.run.control_period_s));
  j["poles_continuous"] = cp;
  j["poles_discrete"] = dp;
  j["stable_continuous"] = max_real(op.poles) < 0.0;
  j["stable_discrete"] = max_abs(op.dpoles) < 1.0;
  j["settle_time_2pct_estimate_s"] = settle_estimate(op.poles);
  {
    std::vector<std::complex<double>> eq;
    for (const auto& z : op.dpoles)
      if (std::abs(z) > 1e-12) eq.push_back(std::log(z) / s.run.control_period_s);
    j["settle_time_2pct_estimate_discrete_s"] = settle_estimate(eq);
  }

  // Plant alone: reduced mass and stiffness, controllability from the driven joints.
  const auto d = static_cast<Eigen::Index>(loop.dof());
  Eigen::MatrixXd bd(op.blocks.B.rows(), static_cast<Eigen::Index>(op.driven.size()));
  for (std::size_t k = 0; k < op.driven.size(); ++k)
    bd.col(static_cast<Eigen::Index>(k)) = op.blocks.B.col(static_cast<Eigen::Index>(op.driven[k]));
  const Controllability ctrb = controllability(op.blocks.A, bd);
  j["plant"] = {{"dof", d},
                {"open_loop_poles", json::array()},
                {"controllable", ctrb.rank == ctrb.states},
                {"controllability_rank", ctrb.rank},
                {"states", ctrb.states},
                {"controllability_sigma_ratio", ctrb.sigma_min_over_max}};
  for (const auto& p : eigenvalues(op.blocks.A)) j["plant"]["open_loop_poles"].push_back(pole_json(p));
  {
    const Augmented aug = augmented_model(pm, op);
    if (aug.ok) {
      const Controllability c2 = controllability(aug.a, aug.b);
      j["plant"]["augmented_with_integrator_controllable"] = c2.rank == c2.states;
      j["plant"]["augmented_controllability_sigma_ratio"] = c2.sigma_min_over_max;
    }
  }

  // Paper conditions for one degree of freedom.
  const std::size_t pl = pm.primary;
  const std::string& plugin = pm.law_plugins[pl];
  if (d == 1 && plugin == "cop_balance") {
    const auto jj = static_cast<Eigen::Index>(pm.balance_joint);
    const double c = loop.basis()(jj, 0);
    const double a = op.blocks.A(1, 0), bj = op.blocks.B(1, jj);
    cop_balance::Plant plant{1.0 / (c * bj), a / (c * bj), pm.half_length_m};
    const LawModel& law = *loop.laws()[pl];
    const cop_balance::Gains g{law.gain("kd"), law.gain("kp"), law.gain("kf")};
    const auto cond = cop_balance::stability_conditions(g, plant);
    const auto poly = cop_balance::characteristic_polynomial(g, plant);
    j["conditions"] = conditions_cop_balance(g.kd, g.kp, g.kf, plant.inertia_kgm2, plant.al_nm, plant.half_length_m);
    j["conditions"]["hold"] = cond.all();
    j["conditions"]["paper_cubic"] = {poly[0], poly[1], poly[2], poly[3]};
    json roots = json::array();
    for (const auto& p : cubic_roots(poly)) roots.push_back(pole_json(p));
    j["conditions"]["paper_cubic_poles"] = roots;
  } else if (d == 1 && plugin == "cop_weight_shift") {
    const LawModel& law = *loop.laws()[pl];
    const Eigen::RowVectorXd phi_y = signal_row(loop, [](const Measurement& mm) { return mm.phi; });
    const auto n = static_cast<Eigen::Index>(model.joints().size());
    const double cphi = (phi_y.head(n) * op.blocks.C.topRows(n)).col(0)(0);
    const Eigen::VectorXd dist =
        op.blocks.Cw.col(static_cast<Eigen::Index>(loop.law_state_offset(pl))) / law.gain("kf");
    const double bphi = (op.blocks.B.row(1) * dist)(0);
    const double m_phi = 1.0 / (cphi * bphi), k_g = op.blocks.A(1, 0) / (cphi * bphi);
    j["conditions"] =
        conditions_weight_shift(law.gain("kd"), law.gain("kp"), law.gain("kf"), m_phi, k_g, m.force_total);
  }

  // Loop-at-a-time margins at each driven joint's actuator.
  json margins = json::array();
  for (std::size_t jnt : op.driven) margins.push_back(margins_at(op.blocks, jnt, model.joints()[jnt].name));
  j["margins"] = margins;

  // The sampled whole loop as the runner executes it (physics steps, actuators, sensor delay).
  if (!with_whole_loop) {
  } else if (!whole || whole == &pm) {
    j["whole_loop"] = whole_loop_json(whole_loop_inputs(loop, op, s), model);
  } else {
    // Every joint the phase's contacts leave free, the tracking joints under their PD.
    ClosedLoop& wl = *whole->loop;
    std::string why2;
    if (!wl.solve_equilibrium(r, why2)) {
      j["whole_loop"] = {{"error", why2}, {"stable", false}, {"spectral_radius", nullptr}};
    } else {
      OpAnalysis wop;
      wop.blocks = wl.linearize();
      wop.driven = wl.driven();
      j["whole_loop"] = whole_loop_json(whole_loop_inputs(wl, wop, s), model);
      j["whole_loop"]["dof"] = wl.dof();
      j["whole_loop"]["locked_joints"] = whole->locked;
      j["whole_loop"]["assumptions"] = whole->assumptions;
    }
  }
  return op;
}

AnalyzeResult analyze_scenario(const Scenario& s, const PluginRegistry& registry, const AnalyzeOptions& options) {
  AnalyzeResult out;
  json& j = out.json;
  j["scenario"] = s.file;
  j["overrides"] = s.overrides;
  j["robot"] = s.robot.name();
  j["control_period_s"] = s.run.control_period_s;
  j["environment"] = {{"slope_rad", s.environment.slope_rad},
                      {"external_force_n", {s.environment.external_force_n.x, s.environment.external_force_n.y}},
                      {"contact", to_string(s.environment.contact)}};
  j["method"] =
      "planar rigid-body dynamics of the robot file (mass matrix, gravity; held feet and locked joints as "
      "constraints), the laws' control equations and the estimator's signals, linearised by central differences about "
      "each operating point; discrete model: zero-order hold at the control period, forward-Euler integrators as in "
      "the plugins, load cells read one tick late";
  j["see_also"] =
      "the analytic stability boundary over a cop_balance gain on the simulated fall map: zmpctl sweep with a "
      "K_p, K_d or K_f grid axis (sweep.json analytic_boundary, report.md, the fall heatmap)";
  j["phases"] = json::array();
  std::map<std::string, RunEntry> entries;
  if (!options.from_run.empty()) {
    entries = run_entries(s, options.from_run);
    j["from_run"] = options.from_run;
  }
  bool found = options.phase.empty();
  for (const PhaseSpec& phase : s.phases) {
    if (!options.phase.empty() && phase.name != options.phase) continue;
    found = true;
    PhaseModel pm;
    Eigen::VectorXd entry_theta;
    std::string entry_source;
    try {
      const auto it = entries.find(phase.name);
      if (it != entries.end()) {
        entry_theta = it->second.theta;
        entry_source = "the posture at the phase's first logged tick (t = " + std::to_string(it->second.t_s) +
                       " s) of the run " + options.from_run;
      }
      pm = build_phase(s, phase, registry, false, entry_theta.size() ? &entry_theta : nullptr, entry_source);
    } catch (const ConfigError&) {
      throw;
    } catch (const std::exception& e) {
      pm.phase = phase.name;
      pm.ok = false;
      pm.reason = e.what();
    }
    // The whole loop frees the joints the 1-DoF reduction holds for tracking a moving reference.
    PhaseModel whole;
    bool use_whole = false;
    if (pm.ok) {
      try {
        whole = build_phase(s, phase, registry, true, entry_theta.size() ? &entry_theta : nullptr, entry_source);
        use_whole = whole.ok && whole.tracking_freed > 0;
      } catch (const std::exception&) {
        use_whole = false;
      }
    }
    PhaseModel* whole_ptr = use_whole ? &whole : nullptr;
    json pj = {{"phase", phase.name}, {"linearised", pm.ok}};
    if (!pm.ok) {
      pj["reason"] = pm.reason;
      j["phases"].push_back(pj);
      continue;
    }
    json laws = json::array();
    for (std::size_t l = 0; l < pm.law_names.size(); ++l) {
      json lj = {{"law", pm.law_names[l]}, {"plugin", pm.law_plugins[l]}};
      for (const char* g : {"kp", "kd", "kf"}) {
        const double v = pm.loop->laws()[l]->gain(g);
        if (v != 0.0 || std::string(g) != "kf") lj[g] = v;
      }
      laws.push_back(lj);
    }
    pj["laws"] = laws;
    pj["primary_law"] = pm.law_names[pm.primary];
    pj["base_foot"] = pm.base_foot;
    pj["held_feet"] = pm.held_feet;
    pj["locked_joints"] = pm.locked;
    pj["assumptions"] = pm.assumptions;
    pj["dof"] = pm.loop->dof();

    // Operating points: the reference at its end value, and at its start for the first phase.
    const auto nr = static_cast<Eigen::Index>(pm.refs.size());
    Eigen::VectorXd r_end(nr), r_start(nr);
    for (Eigen::Index k = 0; k < nr; ++k) {
      r_end[k] = pm.refs[static_cast<std::size_t>(k)].end;
      r_start[k] = pm.refs[static_cast<std::size_t>(k)].start;
    }
    const bool two = nr > 0 && pm.initial_phase && (r_end - r_start).norm() > 0.0;
    pj["operating_points"] = json::array();
    if (two) {
      pj["operating_points"].push_back(analyse_operating_point(pm, s, r_start, "start", whole_ptr).json);
      pm.w_start_eq = pm.loop->w();
    }
    OpAnalysis end_op = analyse_operating_point(pm, s, r_end, nr > 0 ? "end" : "rest", whole_ptr);
    pj["operating_points"].push_back(end_op.json);
    if (!end_op.ok) {
      pj["linearised"] = false;
      pj["reason"] = end_op.json.value("error", std::string("no equilibrium"));
      j["phases"].push_back(pj);
      continue;
    }

    // The phase's verdict: its sampled whole loop stable at every operating point.
    {
      bool stable = true;
      double rho = 0.0;
      for (const auto& o : pj["operating_points"])
        if (o.contains("whole_loop")) {
          stable = stable && o["whole_loop"]["stable"].get<bool>();
          rho = std::max(rho, o["whole_loop"]["spectral_radius"].get<double>());
        }
      pj["verdict"] = stable ? "stable" : "unstable";
      pj["spectral_radius"] = rho;
    }

    // Root locus over the primary law's K_p, response of the discrete linear model.
    PhaseFigures fig;
    fig.phase = phase.name;
    pj["root_locus"] = root_locus(pm, s, r_end, fig);
    pj["response"] = simulate_response(pm, s, two ? r_start : r_end, &fig);
    if (two) pj["response_end_model"] = simulate_response(pm, s, r_end, nullptr);
    for (const auto& p : end_op.poles) fig.nominal_poles.push_back({p.real(), p.imag()});
    out.figures.push_back(fig);

    if (options.design) {
      pj["design"] = design_gains(pm, s, registry, r_end, *options.design, two ? r_start : r_end, out);
    }
    j["phases"].push_back(pj);
  }
  if (!found) {
    std::vector<std::string> names;
    for (const auto& p : s.phases) names.push_back(p.name);
    throw ConfigError(ConfigIssue{s.file, "/phases", "unknown phase (--phase " + options.phase + ")",
                                  "a phase of the scenario", "\"" + options.phase + "\"",
                                  did_you_mean(options.phase, names).empty()
                                      ? ""
                                      : "did you mean \"" + did_you_mean(options.phase, names) + "\"?"});
  }
  return out;
}

}  // namespace zmpctl::analyze
