// Gain design for the primary law: pole placement (Ackermann) or LQR (Riccati by the matrix
// sign function) on the plant + integrator, mapped back to K_p, K_d, K_f and checked: the
// full linear model's poles with the new gains (continuous and discrete), the law's own
// stability check (the real plugin's configure), the response and its peak torque.
#include <cmath>
#include <sstream>

#include "analysis_detail.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/law.hpp"

namespace zmpctl::analyze {

using nlohmann::json;

namespace {

std::complex<double> parse_pole(const std::string& text, const std::string& what) {
  // "a", "a+bj", "a-bj"
  std::string t;
  for (char c : text)
    if (c != ' ') t += c;
  auto bad = [&]() {
    return ConfigError(ConfigIssue{"<--design>", "", "bad pole \"" + text + "\"",
                                   "a real number or a+bj (conjugate implied)", what,
                                   "e.g. --design poles=-2,-20,-150 or poles=-1+2j,-10"});
  };
  if (t.empty()) throw bad();
  try {
    if (t.back() == 'j' || t.back() == 'i') {
      const std::size_t k = t.find_last_of("+-", t.size() - 2);
      if (k == std::string::npos || k == 0) throw bad();
      std::size_t used = 0;
      const double re = std::stod(t.substr(0, k), &used);
      if (used != k) throw bad();
      const std::string im_s = t.substr(k, t.size() - 1 - k);
      const double im = im_s == "+" ? 1.0 : im_s == "-" ? -1.0 : std::stod(im_s, &used);
      return {re, im};
    }
    std::size_t used = 0;
    const double re = std::stod(t, &used);
    if (used != t.size()) throw bad();
    return {re, 0.0};
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception&) {
    throw bad();
  }
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

}  // namespace

DesignSpec parse_design(const std::string& design, const std::string& q, const std::string& r) {
  DesignSpec spec;
  if (design.rfind("poles=", 0) == 0) {
    spec.kind = DesignSpec::Kind::poles;
    for (const auto& p : split(design.substr(6))) {
      const auto s = parse_pole(p, design);
      spec.poles.push_back(s);
      if (s.imag() != 0.0) spec.poles.push_back(std::conj(s));
    }
    for (const auto& p : spec.poles)
      if (!(p.real() < 0.0))
        throw ConfigError(ConfigIssue{"<--design>", "", "a pole is not in the left half-plane", "Re(pole) < 0", design,
                                      "the closed loop must be stable"});
    if (!q.empty() || !r.empty())
      throw ConfigError(ConfigIssue{"<--design>", "", "--q/--r are for --design lqr", "", "--q " + q + " --r " + r,
                                    "drop --q/--r or use --design lqr"});
    return spec;
  }
  if (design == "lqr") {
    spec.kind = DesignSpec::Kind::lqr;
    const std::string qs = q.empty() ? "1,1,1" : q;
    for (const auto& v : split(qs)) {
      try {
        std::size_t used = 0;
        const double x = std::stod(v, &used);
        if (used != v.size() || !(x >= 0.0) || !std::isfinite(x)) throw std::invalid_argument(v);
        spec.q.push_back(x);
      } catch (const std::exception&) {
        throw ConfigError(ConfigIssue{"<--q>", "", "bad LQR state weight \"" + v + "\"", "three numbers >= 0", qs,
                                      "weights on [coordinate (theta or phi), its rate, tau_f], e.g. --q 100,1,1"});
      }
    }
    if (spec.q.size() != 3)
      throw ConfigError(ConfigIssue{"<--q>", "", "need three LQR state weights", "3 numbers",
                                    std::to_string(spec.q.size()),
                                    "weights on [coordinate (theta or phi), its rate, tau_f], e.g. --q 100,1,1"});
    try {
      std::size_t used = 0;
      const std::string rs = r.empty() ? "1" : r;
      spec.r = std::stod(rs, &used);
      if (used != rs.size() || !(spec.r > 0.0) || !std::isfinite(spec.r)) throw std::invalid_argument(rs);
    } catch (const std::exception&) {
      throw ConfigError(ConfigIssue{"<--r>", "", "bad LQR input weight", "a number > 0", r, "e.g. --r 0.01"});
    }
    return spec;
  }
  throw ConfigError(ConfigIssue{"<--design>", "", "unknown design method", "poles=P1,P2,P3 or lqr", design,
                                "e.g. --design poles=-2,-20,-150 or --design lqr --q 100,1,1 --r 1"});
}

json design_gains(PhaseModel& pm, const Scenario& s, const PluginRegistry& registry, const Eigen::VectorXd& r_end,
                  const DesignSpec& spec, const Eigen::VectorXd& r_sim, AnalyzeResult& out) {
  json j;
  ClosedLoop& loop = *pm.loop;
  LawModel& law = *loop.laws()[pm.primary];
  const std::string law_name = pm.law_names[pm.primary];
  j["law"] = law_name;
  j["method"] =
      spec.kind == DesignSpec::Kind::poles ? "pole placement (Ackermann)" : "LQR (Riccati by the matrix sign function)";
  OpAnalysis op = analyse_operating_point(pm, s, r_end, "design", nullptr, false);
  if (!op.ok) {
    j["error"] = "no operating point";
    out.design_ok = false;
    return j;
  }
  const Augmented aug = augmented_model(pm, op);
  if (!aug.ok) {
    j["error"] = aug.why;
    out.design_ok = false;
    return j;
  }
  Eigen::RowVectorXd k;
  try {
    if (spec.kind == DesignSpec::Kind::poles) {
      if (spec.poles.size() != 3)
        throw std::invalid_argument("need 3 poles (plant angle, rate, integrator), got " +
                                    std::to_string(spec.poles.size()));
      k = place_poles(aug.a, aug.b, spec.poles);
      json want = json::array();
      for (const auto& p : spec.poles) want.push_back({{"re", p.real()}, {"im", p.imag()}});
      j["requested_poles"] = want;
    } else {
      // Weights on [coordinate, rate, τ_f] → on the augmented state [z, z', τ_f].
      const Eigen::Vector3d sdiag(aug.c_pos, aug.c_vel, 1.0);
      const Eigen::Vector3d qd(spec.q[0] * sdiag[0] * sdiag[0], spec.q[1] * sdiag[1] * sdiag[1], spec.q[2]);
      const Eigen::Matrix3d q = qd.asDiagonal();
      const Eigen::MatrixXd r = Eigen::MatrixXd::Constant(1, 1, spec.r);
      const CareResult care = solve_care(aug.a, aug.b, q, r);
      j["riccati"] = {{"residual", care.residual}, {"iterations", care.iterations}, {"ok", care.ok}};
      if (!care.ok) throw std::invalid_argument("the Riccati solution did not converge or does not stabilise");
      k = -care.k;
      j["weights"] = {{"q", spec.q}, {"r", spec.r}};
    }
  } catch (const std::invalid_argument& e) {
    j["error"] = e.what();
    out.design_ok = false;
    return j;
  }
  const double kp = -k(0) / aug.c_pos, kd = -k(1) / aug.c_vel, kf = k(2);
  j["gains"] = {{"kp", kp}, {"kd", kd}, {"kf", kf}};
  json design_poles = json::array();
  for (const auto& p : eigenvalues(aug.a + aug.b * k)) design_poles.push_back({{"re", p.real()}, {"im", p.imag()}});
  j["design_model_poles"] = design_poles;

  // Check on the full model with the new gains.
  const double kp0 = law.gain("kp"), kd0 = law.gain("kd"), kf0 = law.gain("kf");
  law.set_gain("kp", kp);
  law.set_gain("kd", kd);
  law.set_gain("kf", kf);
  OpAnalysis check = analyse_operating_point(pm, s, r_end, "designed");
  j["check"] = check.json;
  j["response"] = simulate_response(pm, s, r_sim, nullptr);
  law.set_gain("kp", kp0);
  law.set_gain("kd", kd0);
  law.set_gain("kf", kf0);
  analyse_operating_point(pm, s, r_end, "restore", nullptr, false);
  bool ok = check.ok && check.json.value("stable_continuous", false) && check.json.value("stable_discrete", false);
  if (check.json.contains("conditions")) ok = ok && check.json["conditions"].value("hold", false);

  // The law's own check: configure the real plugin with the designed gains.
  const PhaseSpec* phase = s.phase(pm.phase);
  const LawSpec* spec_law = nullptr;
  for (const auto& l : phase->laws)
    if (l.name == law_name) spec_law = &l;
  json plugin_check = {{"plugin", spec_law->plugin.plugin}};
  try {
    nlohmann::json params = spec_law->plugin.params;
    params["kp"] = kp;
    params["kd"] = kd;
    params["kf"] = kf;
    auto obj = registry.create<ControlLaw>(spec_law->plugin.plugin, params, s.file, spec_law->plugin.pointer);
    std::vector<std::size_t> joints;
    for (const auto& n : spec_law->joints) joints.push_back(s.robot.joint_index(n));
    const SetupContext ctx{s.robot, s.environment, s.run.control_period_s, s.file, spec_law->plugin.pointer};
    obj->configure(ctx, joints);
    plugin_check["accepted"] = true;
  } catch (const ConfigError& e) {
    plugin_check["accepted"] = false;
    json msgs = json::array();
    for (const auto& i : e.issues()) msgs.push_back(i.format());
    plugin_check["messages"] = msgs;
    ok = false;
  }
  j["plugin_check"] = plugin_check;
  j["ok"] = ok;
  out.design_ok = out.design_ok && ok;
  const std::string base = "phases." + pm.phase + ".laws." + law_name + ".params.";
  for (const auto& [name, v] : std::vector<std::pair<std::string, double>>{{"kp", kp}, {"kd", kd}, {"kf", kf}}) {
    std::ostringstream line;
    line.precision(6);
    line << base << name << "=" << v;
    out.set_lines.push_back(line.str());
    out.patch.push_back(
        {{"op", "replace"}, {"path", "/phases/" + pm.phase + "/laws/" + law_name + "/params/" + name}, {"value", v}});
  }
  j["set"] = out.set_lines;
  return j;
}

}  // namespace zmpctl::analyze
