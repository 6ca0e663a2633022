// The analytic stability boundary of a gain axis (sweep/boundary.hpp): the plant of each row from
// core/analyze, the limit from the paper's conditions (5)–(7) (Theorem 1, docs/model.md §1.3).
#include "zmpctl/sweep/boundary.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "zmpctl/analyze/analysis.hpp"
#include "zmpctl/host/plugin_loader.hpp"
#include "zmpctl/host/scenario.hpp"
#include "zmpctl/sweep/sweep.hpp"

namespace zmpctl::sweep {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  std::string p;
  while (std::getline(ss, p, '.')) parts.push_back(p);
  return parts;
}

double cell_number(const std::string& s) {
  try {
    std::size_t used = 0;
    const double x = std::stod(s, &used);
    return used == s.size() ? x : kNaN;
  } catch (...) {
    return kNaN;
  }
}

nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

struct Results {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t col(const std::string& n) const {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), n) - header.begin());
  }
};

Results read_results(const std::filesystem::path& csv) {
  Results r;
  std::ifstream in(csv);
  std::string line;
  if (std::getline(in, line)) r.header = split_csv(line);
  while (std::getline(in, line)) {
    auto cells = split_csv(line);
    if (!line.empty() && cells.size() == r.header.size()) r.rows.push_back(std::move(cells));
  }
  return r;
}

/// The analysis of @p run's scenario: the cop_balance conditions of the law's phase (the plant and
/// the gains), or why there are none.
nlohmann::json analysed_conditions(const Spec& spec, const RunPoint& run, const GainAxis& axis,
                                   const PluginRegistry& registry) {
  LoadOptions lo;
  lo.set = run.set;
  lo.backend = run.backend;
  const Scenario sc = load_scenario(spec.scenario, lo);
  analyze::AnalyzeOptions ao;
  ao.phase = axis.phase;
  const analyze::AnalyzeResult res = analyze::analyze_scenario(sc, registry, ao);
  const nlohmann::json& phases = res.json["phases"];
  if (phases.empty()) return {{"why", "the scenario has no phase " + axis.phase}};
  const nlohmann::json& pj = phases[0];
  if (!pj.value("linearised", false))
    return {{"why", "phase " + axis.phase + " not linearised: " + pj.value("reason", std::string("?"))}};
  bool balance = false;
  for (const auto& l : pj["laws"])
    balance = balance || (l.value("law", "") == axis.law && l.value("plugin", "") == "cop_balance");
  if (!balance) return {{"why", "law " + axis.law + " of phase " + axis.phase + " is not a cop_balance law"}};
  if (pj.value("primary_law", "") != axis.law)
    return {{"why", "law " + axis.law + " is not the primary law of phase " + axis.phase}};
  const nlohmann::json& op = pj["operating_points"].back();
  if (!op.contains("conditions"))
    return {{"why", "the conditions (5)-(7) need one degree of freedom; phase " + axis.phase + " has " +
                        std::to_string(pj.value("dof", 0))}};
  return op["conditions"];
}

}  // namespace

std::optional<GainAxis> gain_axis(const Spec& spec) {
  if (spec.grid.size() != 2 || spec.samples != 0) return std::nullopt;
  for (std::size_t a = 0; a < 2; ++a) {
    const auto p = split_key(spec.grid[a].key);
    if (p.size() == 6 && p[0] == "phases" && p[2] == "laws" && p[4] == "params" &&
        (p[5] == "kp" || p[5] == "kd" || p[5] == "kf"))
      return GainAxis{a, 1 - a, p[1], p[3], p[5]};
  }
  return std::nullopt;
}

GainLimit gain_limit(const std::string& gain, double inertia, double al, double l, double kd, double kp, double kf) {
  GainLimit g;
  if (!(al > 0.0)) {
    g.value = kNaN;
    g.why = "A L <= 0: (5) K_p > A L > 0 cannot hold";
    return g;
  }
  if (gain == "kp") {
    // (6) (ℓ/I) K_d > K_f > 0 does not involve K_p; then (5) K_p > A L and (7) K_p > K_d ℓ A L / (K_d ℓ − K_f I).
    if (!(kf > 0.0 && kd * l - kf * inertia > 0.0)) {
      g.value = kNaN;
      g.why = "(6) (l/I) K_d > K_f > 0 fails: no K_p is stable";
      return g;
    }
    g.value = std::max(al, kd * l * al / (kd * l - kf * inertia));
  } else if (gain == "kd") {
    // (5) does not involve K_d; (7) K_d ℓ (K_p − A L) > K_f I K_p, which implies (6) when K_p > A L.
    if (!(kp > al && kf > 0.0)) {
      g.value = kNaN;
      g.why = "(5) K_p > A L or K_f > 0 fails: no K_d is stable";
      return g;
    }
    g.value = kf * inertia * kp / (l * (kp - al));
  } else {
    // K_f: (6) K_f < K_d ℓ / I and (7) K_f < K_d ℓ (K_p − A L) / (I K_p), with K_f > 0.
    if (!(kp > al && kd > 0.0)) {
      g.value = kNaN;
      g.why = "(5) K_p > A L or K_d > 0 fails: no K_f is stable";
      return g;
    }
    g.value = std::min(kd * l / inertia, kd * l * (kp - al) / (inertia * kp));
    g.stable_above = false;
  }
  return g;
}

nlohmann::json analytic_boundary(const Spec& spec, const Plan& plan, const std::filesystem::path& results_csv) {
  const auto axis = gain_axis(spec);
  if (!axis) return nullptr;
  const GainAxis& ax = *axis;
  const std::string& gkey = spec.grid[ax.gain_axis].key;
  const std::string& okey = spec.grid[ax.other_axis].key;
  nlohmann::json j = {{"gain_key", gkey},
                      {"gain", ax.gain},
                      {"law", ax.law},
                      {"phase", ax.phase},
                      {"other_key", okey},
                      {"gain_axis", ax.gain_axis},
                      {"stable", ax.gain == "kf" ? "below" : "above"},
                      {"conditions",
                       "the paper's (5)-(7) (Theorem 1, docs/model.md 1.3) on the plant zmpctl analyze linearises "
                       "from each row's resolved scenario (I about the ankle, A L, l)"},
                      {"rows", nlohmann::json::array()}};
  try {
    const Results res = read_results(results_csv);
    const PluginRegistry registry;
    for (const auto& ov : spec.grid[ax.other_axis].values) {
      nlohmann::json row = {{"other", ov}};
      const RunPoint* run = nullptr;
      for (const auto& r : plan.runs)
        if (r.values.size() > ax.other_axis && r.values[ax.other_axis] == ov) {
          run = &r;
          break;
        }
      GainLimit lim{kNaN, ax.gain != "kf", "no run at this value"};
      if (run) {
        try {
          const nlohmann::json c = analysed_conditions(spec, *run, ax, registry);
          if (c.contains("why")) {
            lim.why = c["why"].get<std::string>();
          } else {
            const double i = c["plant"]["inertia_kgm2"], al = c["plant"]["al_nm"], l = c["plant"]["half_length_m"];
            const double kd = c["gains"]["kd"], kp = c["gains"]["kp"], kf = c["gains"]["kf"];
            row["plant"] = c["plant"];
            row["gains"] = {{"kd", kd}, {"kp", kp}, {"kf", kf}};
            row["gains"].erase(ax.gain);  // the swept one varies along the row
            lim = gain_limit(ax.gain, i, al, l, kd, kp, kf);
          }
        } catch (const std::exception& e) {  // a ConfigError too: the message names the file and pointer
          lim.why = e.what();
        }
      }
      row["analytic"] = number_or_null(lim.value);
      row["stable"] = lim.stable_above ? "above" : "below";
      if (!lim.why.empty()) row["why"] = lim.why;
      // The simulated runs of this row, per backend: where they fell and stood, and which are on the
      // wrong side of the analytic limit (a fall where the linear model is stable, a run still
      // standing at its end where it is unstable: its divergence was too slow for the duration).
      nlohmann::json sim = nlohmann::json::object();
      const std::size_t gc = res.col(gkey), oc = res.col(okey), bc = res.col("backend"), sc = res.col("status");
      if (gc < res.header.size() && oc < res.header.size() && bc < res.header.size() && sc < res.header.size())
        for (const auto& b : spec.backends) {
          std::vector<std::pair<double, std::string>> runs;  // gain, stand / fall
          for (const auto& r : res.rows) {
            if (r[bc] != b || r[oc] != format_value(ov)) continue;
            const std::string& st = r[sc];
            const std::string o = st == "fell" ? "fall" : (st == "ok" || st == "unmet") ? "stand" : "failed";
            if (o != "failed") runs.emplace_back(cell_number(r[gc]), o);
          }
          if (runs.empty()) continue;
          std::sort(runs.begin(), runs.end());
          if (!lim.stable_above) std::reverse(runs.begin(), runs.end());
          // The simulated limit: from the stable end of the axis inwards, the last gain before the first fall.
          double simulated = kNaN;
          for (auto it = runs.rbegin(); it != runs.rend() && it->second == "stand"; ++it) simulated = it->first;
          std::size_t falls_stable = 0, stands_unstable = 0;
          for (const auto& [g, o] : runs) {
            const bool stable_side = std::isfinite(lim.value) && (lim.stable_above ? g > lim.value : g < lim.value);
            if (o == "fall" && stable_side) ++falls_stable;
            if (o == "stand" && !stable_side) ++stands_unstable;
          }
          sim[b] = {{"simulated", number_or_null(simulated)},
                    {"runs", runs.size()},
                    {"falls_where_stable", falls_stable},
                    {"stands_where_unstable", stands_unstable}};
        }
      row["simulated"] = sim;
      j["rows"].push_back(row);
    }
  } catch (const std::exception& e) {
    j["error"] = e.what();
  }
  return j;
}

}  // namespace zmpctl::sweep
