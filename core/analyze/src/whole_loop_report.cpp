// analysis.json's "whole_loop" of an operating point: the sampled loop as the runner executes it
// (whole_loop.hpp), its spectral radius and verdict, the margins at each actuator from the discrete
// loop transfer function, the critical added sensor delay and the largest stable control period.
#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis_detail.hpp"
#include "zmpctl/analyze/whole_loop.hpp"

namespace zmpctl::analyze {

using nlohmann::json;

double physics_step_of(const Scenario& s) {
  const double period = s.run.control_period_s;
  const json& p = s.backend.params;
  double h = p.contains("physics_step_s") && p.at("physics_step_s").is_number() ? p.at("physics_step_s").get<double>()
                                                                                : period;
  if (!(h > 0.0) || h > period) h = period;
  // The runner steps a whole number of physics steps per tick: the period is kept exact.
  const double m = std::max(1.0, std::round(period / h));
  return period / m;
}

WholeLoopInputs whole_loop_inputs(const ClosedLoop& loop, const OpAnalysis& op, const Scenario& s) {
  WholeLoopInputs in;
  in.blocks = op.blocks;
  in.basis = loop.basis();
  in.mass_matrix_reduced = loop.basis().transpose() * loop.dynamics().mass_matrix(loop.theta()) * loop.basis();
  in.driven = op.driven;
  const double h = physics_step_of(s);
  in.spec.physics_step_s = h;
  in.spec.substeps = static_cast<std::size_t>(std::max(1.0, std::round(s.run.control_period_s / h)));
  // scenario sensors.delay_ticks: every channel the estimator reads, whole ticks.
  in.spec.encoder_delay = {static_cast<std::size_t>(s.sensors.delay_ticks), 0};
  in.spec.cell_delay = in.spec.encoder_delay;
  in.spec.drives = joint_drives(s.robot, h);
  return in;
}

namespace {
json num_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double db(double g) { return 20.0 * std::log10(g); }
}  // namespace

json whole_loop_json(const WholeLoopInputs& in, const RobotModel& model) {
  json j;
  const WholeLoopSpec& sp = in.spec;
  const double h = sp.physics_step_s, period = sp.period_s();
  const std::size_t m = sp.substeps;
  j["physics_step_s"] = h;
  j["substeps_per_tick"] = m;
  j["control_period_s"] = period;
  j["sensor_delay"] = {{"encoder_ticks", sp.encoder_delay.ticks},
                       {"encoder_physics_steps", sp.encoder_delay.substeps},
                       {"cell_ticks", sp.cell_delay.ticks},
                       {"cell_physics_steps", sp.cell_delay.substeps},
                       {"encoder_s", static_cast<double>(sp.encoder_delay.total_steps(m)) * h},
                       {"cell_s", static_cast<double>(sp.cell_delay.total_steps(m)) * h}};
  json act = json::array();
  for (std::size_t jt : in.driven) {
    const Joint& joint = model.joints()[jt];
    if (!joint.has_actuator) continue;
    const JointDrive& d = sp.drives[jt];
    json a = {{"joint", joint.name},
              {"reflected_inertia_kgm2", d.reflected_inertia_kgm2},
              {"viscous_nms_per_rad", d.viscous_nms_per_rad},
              {"lag_s", d.lag_s},
              {"delay_physics_steps", d.delay_steps}};
    json left = json::array();
    if (joint.actuator.coulomb_nm > 0.0 || joint.actuator.stiction_nm > 0.0)
      left.push_back("Coulomb friction and stiction (no linearisation about rest)");
    if (joint.actuator.compliant()) left.push_back("the compliant transmission (rigid here)");
    if (joint.actuator.dac_bits > 0 || joint.actuator.encoder_counts_per_rev > 0.0)
      left.push_back("D/A and encoder quantisation");
    a["left_out"] = left;
    act.push_back(a);
  }
  j["actuators"] = act;

  const WholeLoop w = in.build(sp);
  const Eigen::MatrixXd cl = w.closed();
  j["states"] = cl.rows();
  std::vector<std::complex<double>> z = eigenvalues(cl);
  std::sort(z.begin(), z.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  const double rho = z.empty() ? 0.0 : std::abs(z.front());
  j["spectral_radius"] = rho;
  j["stable"] = rho < 1.0;
  j["verdict"] = rho < 1.0 ? "stable" : "unstable";
  json poles = json::array();
  for (std::size_t i = 0; i < z.size() && poles.size() < 16; ++i) {
    if (std::abs(z[i]) < 1e-9) break;
    const std::complex<double> s = std::log(z[i]) / period;
    poles.push_back(
        {{"re", z[i].real()}, {"im", z[i].imag()}, {"abs", std::abs(z[i])}, {"s_re", s.real()}, {"s_im", s.imag()}});
  }
  j["dominant_poles"] = poles;

  json margins = json::array();
  for (std::size_t jt : in.driven) {
    // A joint that only carries torque in some operating points (HIPW's ankles) has a zero row.
    if (w.k.row(static_cast<Eigen::Index>(jt)).isZero(1e-12)) {
      margins.push_back({{"joint", model.joints()[jt].name}, {"open", true}});
      continue;
    }
    const DiscreteMargins dm = discrete_margins(w, jt);
    json mj = {{"joint", model.joints()[jt].name}, {"open", false}};
    mj["gain_low"] = num_or_null(dm.gain_low);
    mj["gain_high"] = dm.high_unbounded ? json(nullptr) : num_or_null(dm.gain_high);
    mj["gain_margin_db"] = dm.high_unbounded ? json(nullptr) : num_or_null(db(dm.gain_high));
    mj["gain_reduction_margin_db"] = dm.gain_low > 0.0 ? num_or_null(-db(dm.gain_low)) : json(nullptr);
    if (dm.has_crossover) {
      mj["phase_margin_deg"] = dm.phase_margin_deg;
      mj["crossover_radps"] = dm.crossover_radps;
      mj["delay_margin_s"] = dm.delay_margin_s;
    } else {
      mj["phase_margin_deg"] = nullptr;
    }
    json pc = json::array();
    for (const auto& p : dm.phase_crossovers) pc.push_back({{"radps", p[0]}, {"gain_factor", p[1]}});
    mj["phase_crossovers"] = pc;
    margins.push_back(mj);
  }
  j["margins"] = margins;

  // Searches: up to 1 s of added delay or 400 ticks; control periods up to 0.5 s.
  {
    // The delay line grows by rank(C_ν) states a tick: at most about 600 states in all.
    const auto per_tick = static_cast<std::size_t>(std::max<Eigen::Index>(1, w.nu_c.rows()));
    const auto base = static_cast<std::size_t>(cl.rows());
    const std::size_t ticks = std::clamp<std::size_t>(base < 600 ? (600 - base) / per_tick : 1, 1, 400);
    const std::size_t max_steps = std::min<std::size_t>(static_cast<std::size_t>(std::round(1.0 / h)), ticks * m);
    const CriticalDelay cd = critical_delay(in, max_steps);
    json c = {{"found", cd.found}, {"searched_up_to_s", static_cast<double>(max_steps) * h}};
    c["added_s"] = cd.found ? json(static_cast<double>(cd.first_unstable_steps) * h) : json(nullptr);
    c["last_stable_added_s"] = cd.nominal_stable ? json(static_cast<double>(cd.last_stable_steps) * h) : json(nullptr);
    c["added_ticks"] =
        cd.found ? json(static_cast<double>(cd.first_unstable_steps) / static_cast<double>(m)) : json(nullptr);
    c["method"] =
        "added to the encoders and the load cells alike; whole ticks as a delay line, the fraction of a tick in "
        "whole physics steps (the measurement sampled inside the previous tick)";
    // Cross-check and fall-back for delays beyond the delay line: the unit-circle crossing.
    const DelayCrossing dc = uniform_delay_crossing(w);
    c["crossing_estimate_s"] = dc.found ? json(dc.ticks * period) : json(nullptr);
    c["crossing_radps"] = dc.found ? json(dc.theta / period) : json(nullptr);
    if (!cd.found && cd.nominal_stable && dc.found) {
      c["found"] = true;
      c["added_s"] = dc.ticks * period;
      c["added_ticks"] = dc.ticks;
      c["method"] =
          "beyond the delay line searched: the unit-circle crossing det(I - z^-N G(z)) = 0 of the loop cut where "
          "the laws read the measurement (whole ticks exact, the fraction interpolated)";
    }
    j["critical_delay"] = c;
  }
  {
    const std::size_t max_m = std::max<std::size_t>(m, static_cast<std::size_t>(std::round(0.5 / h)));
    const LargestPeriod lp = largest_stable_period(in, max_m);
    json p = {{"found", lp.found}, {"searched_up_to_s", static_cast<double>(max_m) * h}};
    p["period_s"] = lp.found ? json(static_cast<double>(lp.last_stable_substeps) * h) : json(nullptr);
    p["first_unstable_s"] = lp.first_unstable_substeps > lp.last_stable_substeps
                                ? json(static_cast<double>(lp.first_unstable_substeps) * h)
                                : json(nullptr);
    p["method"] = "whole physics steps per tick, zero-order hold; the sensor delay kept in ticks";
    j["largest_stable_control_period"] = p;
  }
  return j;
}

}  // namespace zmpctl::analyze
