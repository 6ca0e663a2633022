// Built-in and spec metrics of one run, from its outputs (sweep/metrics.hpp).
#include "zmpctl/sweep/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "zmpctl/host/log_table.hpp"
#include "zmpctl/model.hpp"

namespace zmpctl::sweep {

namespace fs = std::filesystem;

std::string RunOutcome::status() const {
  if (!started) return "not_started";
  if (timed_out) return "timeout";
  if (!exited) return "crashed";
  switch (code) {
    case 0:
      return "ok";
    case 1:
      return "fell";
    case 2:
      return "bad_input";
    case 3:
      return "internal";
    case 4:
      return "unmet";
    case 130:
      return "stopped";
    default:
      return "exit_" + std::to_string(code);
  }
}

int RunOutcome::exit_code() const {
  if (!started) return -1;
  return exited ? code : 128 + signal;
}

bool RunOutcome::failed() const {
  const std::string s = status();
  return !(s == "ok" || s == "fell" || s == "unmet");
}

std::string first_error_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.rfind("error", 0) == 0 || line.rfind("internal error", 0) == 0) {
      last = line;
      break;
    }
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  if (last.size() > 300) last = last.substr(0, 297) + "...";
  return last;
}

double summary_wall_time(const fs::path& dir) {
  try {
    std::ifstream in(dir / "summary.json");
    if (!in) return -1.0;
    const auto s = nlohmann::json::parse(in);
    return s.contains("wall_time_s") && s["wall_time_s"].is_number() ? s["wall_time_s"].get<double>() : -1.0;
  } catch (const std::exception&) {
    return -1.0;
  }
}

std::string format_number(double x) {
  if (!std::isfinite(x)) return std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
  return nlohmann::json(x).dump();
}

std::vector<std::string> metric_columns(const std::vector<std::string>& joints, const std::vector<MetricSpec>& extra) {
  std::vector<std::string> c = {"fell",          "fall_time_s", "steps_completed",    "settle_time_s",
                                "final_phi_rad", "final_cop_m", "min_margin_single_m"};
  for (const auto& j : joints) c.push_back("peak_abs_tau." + j);
  c.push_back("tau2_integral");
  c.push_back("ticks");
  for (const auto& m : extra) c.push_back(m.name);
  return c;
}

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

/// Settle time of φ: the first logged time after which |φ − φ_end| stays within
/// max(1 mrad, 2 % of its largest excursion from φ_end).
double settle_time(const std::vector<double>& t, const std::vector<double>& phi) {
  if (t.empty() || !std::isfinite(phi.back())) return kNan;
  const double end = phi.back();
  double peak = 0.0;
  for (double p : phi)
    if (std::isfinite(p)) peak = std::max(peak, std::abs(p - end));
  const double tol = std::max(1e-3, 0.02 * peak);
  for (std::size_t i = t.size(); i-- > 0;)
    if (!(std::abs(phi[i] - end) <= tol)) return i + 1 < t.size() ? t[i + 1] : t.back();
  return t.front();
}

double stat_of(const std::string& stat, const std::vector<double>& v, const std::vector<bool>& in) {
  double acc = stat == "min" ? INFINITY : stat == "max" || stat == "max_abs" ? -INFINITY : 0.0;
  std::size_t n = 0;
  double last = kNan;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!in[i] || !std::isfinite(v[i])) continue;
    ++n;
    last = v[i];
    if (stat == "min") acc = std::min(acc, v[i]);
    else if (stat == "max") acc = std::max(acc, v[i]);
    else if (stat == "max_abs") acc = std::max(acc, std::abs(v[i]));
    else if (stat == "mean") acc += v[i];
  }
  if (n == 0) return kNan;
  if (stat == "mean") return acc / static_cast<double>(n);
  if (stat == "final") return last;
  return acc;
}

}  // namespace

std::vector<std::string> metric_cells(const fs::path& dir, const std::vector<std::string>& joints,
                                      const std::vector<MetricSpec>& extra) {
  const std::size_t n = metric_columns(joints, extra).size();
  std::vector<std::string> cells(n, "nan");
  nlohmann::json s;
  try {
    std::ifstream in(dir / "summary.json");
    if (!in) return cells;
    s = nlohmann::json::parse(in);
    if (!s.is_object() || s.value("complete", true) == false) return cells;
  } catch (const std::exception&) {
    return cells;
  }
  std::size_t k = 0;
  const bool fell = s.value("fell", false);
  cells[k++] = fell ? "1" : "0";
  cells[k++] = fell ? format_number(s.value("t_end_s", kNan)) : "nan";
  cells[k++] = s.contains("steps_completed") ? s["steps_completed"].dump() : "nan";
  const std::size_t settle_k = k++;
  auto fin = [&](const char* key) {
    return s.contains("final") && s["final"].contains(key) && s["final"][key].is_number()
               ? s["final"][key].get<double>()
               : kNan;
  };
  cells[k++] = format_number(fin("phi_rad"));
  cells[k++] = format_number(fin("cop_m"));
  const std::size_t margin_k = k++;
  const std::size_t tau_k = k;
  k += joints.size();
  const std::size_t tau2_k = k++;
  cells[k++] = s.contains("ticks") ? s["ticks"].dump() : "nan";
  const std::size_t extra_k = k;
  try {
    const LogTable log = LogTable::read_csv(dir / "log.csv");
    if (log.rows() == 0 || !log.has("t")) return cells;
    const auto& t = log.values("t");
    if (!fell && s.value("ran_to_end", false) && log.has("phi"))
      cells[settle_k] = format_number(settle_time(t, log.values("phi")));
    // Peak |τ| per joint and ∫ Σ τ² dt (trapezoid over the logged rows).
    double tau2 = 0.0;
    std::vector<double> prev(joints.size(), 0.0);
    for (std::size_t j = 0; j < joints.size(); ++j) {
      if (!log.has("tau." + joints[j])) continue;
      const auto& tau = log.values("tau." + joints[j]);
      double peak = 0.0;
      for (std::size_t r = 0; r < tau.size(); ++r) {
        if (std::isfinite(tau[r])) peak = std::max(peak, std::abs(tau[r]));
        if (r > 0 && std::isfinite(tau[r]) && std::isfinite(tau[r - 1]))
          tau2 += 0.5 * (tau[r] * tau[r] + tau[r - 1] * tau[r - 1]) * (t[r] - t[r - 1]);
      }
      cells[tau_k + j] = format_number(peak);
    }
    cells[tau2_k] = format_number(tau2);
    // Stability margin in single support: distance of the CoP to the nearer edge of the stance
    // foot, the edges being its two load cells (the robot as this run built it).
    if (log.has("support") && log.has("cop")) try {
        std::ifstream rin(dir / "config.resolved.json");
        const nlohmann::json resolved = nlohmann::json::parse(rin);
        const RobotModel robot =
            RobotModel::from_json(resolved.at("robot"), (dir / "config.resolved.json").string(), "/robot");
        const auto& support = log.text("support");
        const auto& cop = log.values("cop");
        double margin = INFINITY;
        for (std::size_t r = 0; r < log.rows() && r < support.size(); ++r) {
          const std::string& sup = support[r];
          const Foot* foot = nullptr;
          for (const auto& f : robot.feet())
            if ((sup == "left" && f.side == Side::left) || (sup == "right" && f.side == Side::right) ||
                (sup == "single" && robot.feet().size() == 1))
              foot = &f;
          if (!foot || !std::isfinite(cop[r])) continue;
          const double a = robot.load_cells()[foot->inner_cell].position_m.x;
          const double b = robot.load_cells()[foot->outer_cell].position_m.x;
          margin = std::min(margin, std::min(cop[r] - std::min(a, b), std::max(a, b) - cop[r]));
        }
        if (std::isfinite(margin)) cells[margin_k] = format_number(margin);
      } catch (const std::exception&) {
        // No robot to measure the feet by: the margin stays nan.
      }
    for (std::size_t m = 0; m < extra.size(); ++m) {
      if (!log.has(extra[m].signal)) continue;
      const auto& v = log.values(extra[m].signal);
      std::vector<bool> in(v.size(), true);
      if (!extra[m].phase.empty()) {
        const auto& phase = log.text("phase");
        for (std::size_t r = 0; r < in.size(); ++r) in[r] = r < phase.size() && phase[r] == extra[m].phase;
      }
      cells[extra_k + m] = format_number(stat_of(extra[m].stat, v, in));
    }
  } catch (const std::exception&) {
    // A log that cannot be read leaves the remaining cells at nan.
  }
  return cells;
}

}  // namespace zmpctl::sweep
