// report.md and figures/ of a sweep (sweep/report.hpp). Every string that reaches a gnuplot
// script (paths, keys, backend names) does so as gnuplot_string() (core/app/gnuplot.hpp).
#include "zmpctl/sweep/report.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "gnuplot.hpp"
#include "zmpctl/sweep/sweep.hpp"
#include "zmpctl/view/view.hpp"

namespace zmpctl::sweep {

namespace fs = std::filesystem;

namespace {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t col(const std::string& n) const {
    const auto it = std::find(header.begin(), header.end(), n);
    return it == header.end() ? header.size() : static_cast<std::size_t>(it - header.begin());
  }
};

double num(const std::string& s) {
  try {
    std::size_t used = 0;
    const double x = std::stod(s, &used);
    return used == s.size() ? x : NAN;
  } catch (...) {
    return NAN;
  }
}

/// stand, fall, or failed (no physical outcome: crash, timeout, bad input).
std::string outcome(const Table& t, const std::vector<std::string>& row) {
  const std::string& status = row[t.col("status")];
  if (status == "fell") return "fall";
  if (status == "ok" || status == "unmet") return "stand";
  return "failed";
}

struct PointOutcome {
  std::vector<std::string> values;                ///< the swept values of the point
  std::map<std::string, std::string> by_backend;  ///< backend → stand / fall / failed
  std::string agreement() const {
    std::size_t stand = 0, fall = 0, failed = 0;
    for (const auto& [b, o] : by_backend) (o == "stand" ? stand : o == "fall" ? fall : failed)++;
    if (failed) return "failed";
    if (fall == 0) return "all stand";
    if (stand == 0) return "all fall";
    return "disagree";
  }
};

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};

}  // namespace

std::string write_report(const Sweep& sweep) {
  const fs::path out = sweep.out();
  Table t;
  {
    std::ifstream in(out / "results.csv");
    std::string line;
    if (std::getline(in, line)) t.header = split_csv(line);
    while (std::getline(in, line))
      if (!line.empty()) {
        auto cells = split_csv(line);
        if (cells.size() == t.header.size()) t.rows.push_back(std::move(cells));
      }
  }
  const Plan& plan = sweep.plan();
  const Spec& spec = sweep.spec();
  const std::size_t nb = spec.backends.size();
  // The analytic boundary of a cop_balance gain axis, as Sweep::finish put it into sweep.json.
  nlohmann::json boundary;
  try {
    std::ifstream in(out / "sweep.json");
    boundary = nlohmann::json::parse(in).value("analytic_boundary", nlohmann::json());
  } catch (const std::exception&) {
    boundary = nullptr;
  }
  // Outcome of every parameter point on every backend that ran it.
  std::map<std::size_t, PointOutcome> points;
  for (const auto& row : t.rows) {
    const std::size_t index = static_cast<std::size_t>(num(row[t.col("index")]));
    if (index >= plan.runs.size()) continue;
    PointOutcome& p = points[plan.runs[index].point];
    p.values.clear();
    for (const auto& c : plan.value_columns) p.values.push_back(row[t.col(c)]);
    p.by_backend[row[t.col("backend")]] = outcome(t, row);
  }
  std::map<std::string, std::size_t> counts, statuses;
  for (const auto& row : t.rows) ++statuses[row[t.col("status")]];
  for (const auto& [k, p] : points) ++counts[p.agreement()];

  std::ostringstream md;
  md << "# Sweep " << spec.file << "\n\n";
  if (!spec.description.empty()) md << spec.description << "\n\n";
  md << "Scenario `" << spec.scenario << "`, backends";
  for (const auto& b : spec.backends) md << " `" << b << "`";
  md << "; " << plan.runs.size() << " runs (" << spec.points() << " parameter points × " << nb << " backends), "
     << t.rows.size() << " in results.csv.\n\n";
  md << "| status | runs |\n|---|---|\n";
  for (const auto& [s, n] : statuses) md << "| " << s << " | " << n << " |\n";
  if (nb > 1) {
    md << "\n## Cross-engine agreement\n\nPer parameter point: every backend stands, every backend falls, or they "
          "disagree (one falls, another stands); \"failed\" when a run gave no physical outcome.\n\n| agreement | "
          "points |\n|---|---|\n";
    for (const auto& [s, n] : counts) md << "| " << s << " | " << n << " |\n";
    md << "\n### Points where the backends disagree\n\n";
    std::size_t listed = 0;
    for (const auto& [k, p] : points) {
      if (p.agreement() != "disagree") continue;
      if (listed == 0) {
        md << "| point |";
        for (const auto& c : plan.value_columns) md << " " << c << " |";
        for (const auto& b : spec.backends) md << " " << b << " |";
        md << "\n|---|";
        for (std::size_t i = 0; i < plan.value_columns.size() + nb; ++i) md << "---|";
        md << "\n";
      }
      ++listed;
      md << "| " << k << " |";
      for (const auto& v : p.values) md << " " << v << " |";
      for (const auto& b : spec.backends) md << " " << (p.by_backend.count(b) ? p.by_backend.at(b) : "-") << " |";
      md << "\n";
    }
    if (listed == 0) md << "None: the backends agree on the outcome at every point.\n";
  }
  // 2-D grid: where along the second axis the runs stop falling, per value of the first (the
  // simulated fall boundary, to hold against an analytic one).
  if (spec.grid.size() == 2 && spec.samples == 0) {
    const std::string& xk = spec.grid[0].key;
    const std::string& yk = spec.grid[1].key;
    md << "\n## Fall boundary along " << yk << "\n\nFor each " << xk << ": the largest " << yk
       << " at which the run fell and the smallest at which it stood (\"-\" if none).\n\n| backend | " << xk
       << " | fell up to | stood from |\n|---|---|---|---|\n";
    for (const auto& b : spec.backends)
      for (const auto& xv : spec.grid[0].values) {
        double fell_max = -INFINITY, stand_min = INFINITY;
        for (const auto& row : t.rows) {
          if (row[t.col("backend")] != b || row[t.col(xk)] != format_value(xv)) continue;
          const double y = num(row[t.col(yk)]);
          const std::string o = outcome(t, row);
          if (o == "fall") fell_max = std::max(fell_max, y);
          if (o == "stand") stand_min = std::min(stand_min, y);
        }
        auto cell = [](double v) { return std::isfinite(v) ? format_value(nlohmann::json(v)) : std::string("-"); };
        md << "| " << b << " | " << format_value(xv) << " | " << cell(fell_max) << " | " << cell(stand_min) << " |\n";
      }
  }
  if (boundary.is_object()) {
    const std::string g = boundary["gain_key"].get<std::string>(), o = boundary["other_key"].get<std::string>();
    md << "\n## Analytic vs simulated boundary\n\nThe stability limit of " << g
       << " by the paper's conditions (5)-(7) on the plant `zmpctl analyze` linearises from each row's resolved "
          "scenario (I about the ankle, A L, l, the other gains as the row has them), against the simulated one: from "
          "the stable end of the axis, the last value before the first fall. \"falls where stable\": runs that fell "
          "on the side the conditions call stable; \"stands where unstable\": runs still standing at their end on the "
          "other side (the linear model diverges there, too slowly for the run's duration).\n\n| "
       << o << " | I (kg m^2) | A L (N m) | l (m) | analytic " << boundary["gain"].get<std::string>()
       << " | stable | backend | simulated | falls where stable | stands where unstable "
          "|\n|---|---|---|---|---|---|---|"
          "---|---|---|\n";
    if (boundary.contains("error")) md << "\nNo boundary: " << boundary["error"].get<std::string>() << "\n";
    auto n4 = [](const nlohmann::json& v) {
      if (!v.is_number()) return std::string("-");
      std::ostringstream s;
      s.precision(4);
      s << v.get<double>();
      return s.str();
    };
    for (const auto& r : boundary["rows"]) {
      const nlohmann::json plant = r.value("plant", nlohmann::json::object());
      const std::string head =
          "| " + format_value(r["other"]) + " | " + n4(plant.value("inertia_kgm2", nlohmann::json())) + " | " +
          n4(plant.value("al_nm", nlohmann::json())) + " | " + n4(plant.value("half_length_m", nlohmann::json())) +
          " | " + (r["analytic"].is_number() ? n4(r["analytic"]) : "none: " + r.value("why", std::string())) + " | " +
          r["stable"].get<std::string>() + " | ";
      if (r["simulated"].empty()) md << head << "- | - | - | - |\n";
      for (const auto& [b, sim] : r["simulated"].items())
        md << head << b << " | " << n4(sim["simulated"]) << " | " << sim["falls_where_stable"].get<std::size_t>()
           << " | " << sim["stands_where_unstable"].get<std::size_t>() << " |\n";
    }
  }
  // Random samples: the fraction that stands, per backend.
  if (spec.samples > 0) {
    md << "\n## Monte Carlo\n\n"
       << spec.samples << " samples per grid point (seed " << spec.seed
       << ").\n\n| backend | stand | fall | failed |\n|---|---|---|---|\n";
    for (const auto& b : spec.backends) {
      std::size_t n[3] = {0, 0, 0};
      for (const auto& row : t.rows)
        if (row[t.col("backend")] == b) {
          const std::string o = outcome(t, row);
          ++n[o == "stand" ? 0 : o == "fall" ? 1 : 2];
        }
      md << "| " << b << " | " << n[0] << " | " << n[1] << " | " << n[2] << " |\n";
    }
  }

  // Figures.
  std::string note;
  std::vector<std::string> figures;
  const fs::path gnuplot = app::find_gnuplot();
  const std::size_t axes = spec.grid.size();
  if (axes == 0 || axes > 2 || t.rows.empty()) {
    // nothing to draw on axes
  } else if (gnuplot.empty()) {
    note = "gnuplot not found: no figures (apt-get install gnuplot-nox)";
  } else {
    const fs::path dir = fs::absolute(out / "figures");
    fs::create_directories(dir);
    const fs::path script = dir / "figures.gp";
    std::ofstream gp(script);
    gp << "# generated by zmpctl sweep; strings are written as character codes (core/app/gnuplot.hpp)\n"
       << "set datafile separator ','\nset datafile missing 'nan'\nset grid\nset key outside right top noenhanced\n"
       << "set terminal pngcairo size 900,480 font ',10' noenhanced\n";
    const std::string xkey = spec.grid[0].key;
    const std::string ykey = axes == 2 ? spec.grid[1].key : "";
    // An axis of strings (e.g. robot files) is drawn by the values' index, labelled with their last part.
    std::vector<bool> by_index(axes, false);
    for (std::size_t a = 0; a < axes; ++a)
      for (const auto& v : spec.grid[a].values) by_index[a] = by_index[a] || !v.is_number();
    auto axis_value = [&](std::size_t a, const std::string& cell) {
      if (!by_index[a]) return num(cell);
      for (std::size_t k = 0; k < spec.grid[a].values.size(); ++k)
        if (format_value(spec.grid[a].values[k]) == cell) return static_cast<double>(k);
      return static_cast<double>(NAN);
    };
    // Data files: one per backend, the swept values then the metrics, from results.csv.
    const std::vector<std::string> metrics = {"fell",          "settle_time_s", "min_margin_single_m",
                                              "final_phi_rad", "final_cop_m",   "steps_completed"};
    for (std::size_t b = 0; b < nb; ++b) {
      std::ofstream d(dir / ("data_" + std::to_string(b) + ".csv"));
      for (const auto& row : t.rows) {
        if (row[t.col("backend")] != spec.backends[b]) continue;
        d << axis_value(0, row[t.col(xkey)]) << "," << (axes == 2 ? axis_value(1, row[t.col(ykey)]) : 0.0);
        for (const auto& m : metrics) d << "," << (t.col(m) < t.header.size() ? num(row[t.col(m)]) : NAN);
        d << "\n";
      }
      gp << "data" << b << " = " << app::gnuplot_string((dir / ("data_" + std::to_string(b) + ".csv")).string()) << "\n"
         << "backend" << b << " = " << app::gnuplot_string(spec.backends[b]) << "\n";
    }
    // The analytic boundary as a line over the grid (x, y as the heatmap's axes).
    bool have_line = false;
    if (axes == 2 && boundary.is_object()) {
      std::ofstream d(dir / "boundary.csv");
      const bool gain_is_y = boundary["gain_axis"].get<std::size_t>() == 1;
      for (const auto& r : boundary["rows"]) {
        if (!r["analytic"].is_number()) {
          d << "\n";  // a gap in the line
          continue;
        }
        const double ov = axis_value(gain_is_y ? 0 : 1, format_value(r["other"])), gv = r["analytic"].get<double>();
        d << (gain_is_y ? ov : gv) << "," << (gain_is_y ? gv : ov) << "\n";
        have_line = true;
      }
      gp << "boundary = " << app::gnuplot_string((dir / "boundary.csv").string()) << "\n";
    }
    gp << "xkey = " << app::gnuplot_string(xkey) << "\nset xlabel xkey\n";
    if (axes == 2) gp << "ykey = " << app::gnuplot_string(ykey) << "\nset ylabel ykey\n";
    for (std::size_t a = 0; a < axes; ++a) {
      if (!by_index[a]) continue;
      const char* ax = a == 0 ? "x" : "y";
      const auto& values = spec.grid[a].values;
      gp << "set " << ax << "range [-0.5:" << static_cast<double>(values.size()) - 0.5 << "]\nset " << ax << "tics (";
      for (std::size_t k = 0; k < values.size(); ++k) {
        std::string label = format_value(values[k]);
        if (label.size() > 16 && label.find('/') != std::string::npos) label = label.substr(label.rfind('/') + 1);
        gp << (k ? ", " : "") << app::gnuplot_string(label) << " " << k;
      }
      gp << ")\n";
    }
    for (std::size_t m = 0; m < metrics.size(); ++m) {
      const std::size_t col = 3 + m;
      if (axes == 1) {
        const std::string png = "sweep_" + metrics[m] + ".png";
        gp << "set output " << app::gnuplot_string((dir / png).string()) << "\nset ylabel "
           << app::gnuplot_string(metrics[m]) << "\nplot ";
        for (std::size_t b = 0; b < nb; ++b)
          gp << (b ? ", " : "") << "data" << b << " using 1:" << col << " with linespoints lw 2 pt 7 lc rgb '"
             << kColors[b % 5] << "' title backend" << b;
        gp << "\n";
        figures.push_back(png);
      } else if (m < 3) {
        for (std::size_t b = 0; b < nb; ++b) {
          const std::string png = "heatmap_" + metrics[m] + "_" + spec.backends[b] + ".png";
          gp << "set output " << app::gnuplot_string((dir / png).string()) << "\nset title "
             << app::gnuplot_string(metrics[m] + " on " + spec.backends[b])
             << "\nset palette defined (0 '#2166ac', 1 '#f7f7f7', 2 '#b2182b')\n"
             << (metrics[m] == "fell" ? "set cbrange [0:1]\n"
                                      : "set autoscale cb\n")  // 0 blue, 1 red, even if all alike
             << (have_line && metrics[m] == "fell" ? "set key below horizontal\n" : "unset key\n") << "plot data" << b
             << " using 1:2:" << col << " with points pt 5 ps 4 palette notitle";
          if (have_line && metrics[m] == "fell")
            gp << ", boundary using 1:2 with linespoints lw 2 pt 1 lc rgb '#000000' title "
               << app::gnuplot_string("analytic boundary (5)-(7): stable " + boundary["stable"].get<std::string>());
          gp << "\nset key outside right top\nunset title\n";
          figures.push_back(png);
        }
      }
    }
    if (nb > 1) {
      // Agreement map: 0 all stand, 1 all fall, 2 disagree, 3 failed.
      std::ofstream d(dir / "agreement.csv");
      for (const auto& [k, p] : points) {
        if (p.values.empty()) continue;
        const std::string a = p.agreement();
        d << axis_value(0, p.values[0]) << "," << (axes == 2 ? axis_value(1, p.values[1]) : 0.0) << ","
          << (a == "all stand"  ? 0
              : a == "all fall" ? 1
              : a == "disagree" ? 2
                                : 3)
          << "\n";
      }
      d.close();
      gp << "agreement = " << app::gnuplot_string((dir / "agreement.csv").string()) << "\n"
         << "set output " << app::gnuplot_string((dir / "agreement.png").string()) << "\n"
         << "set title 'cross-engine agreement'\n"
         << (axes == 1 ? "set ytics ('' 0)\nset ylabel ''\n" : "")
         << "plot agreement using 1:($3==0?$2:1/0) with points pt 5 ps 3 lc rgb '#2ca02c' title 'all stand', \\\n"
         << "     agreement using 1:($3==1?$2:1/0) with points pt 5 ps 3 lc rgb '#7f7f7f' title 'all fall', \\\n"
         << "     agreement using 1:($3==2?$2:1/0) with points pt 5 ps 3 lc rgb '#d62728' title 'one falls', \\\n"
         << "     agreement using 1:($3==3?$2:1/0) with points pt 4 ps 3 lc rgb '#000000' title 'failed run'\n";
      figures.push_back("agreement.png");
    }
    gp.close();
    const auto st = app::run_gnuplot(gnuplot, script, dir / "gnuplot.log");
    if (!(st.exited && st.code == 0)) {
      note = "gnuplot failed (" + st.describe() + "), see " + (dir / "gnuplot.log").string();
      figures.clear();
    }
  }
  if (!figures.empty()) {
    md << "\n## Figures\n\n";
    for (const auto& f : figures) md << "![" << f << "](figures/" << f << ")\n";
  }
  std::ofstream(out / "report.md") << md.str();
  // report.html: the sweep page of zmpctl view (heatmaps, agreement map, the boundary, links to kept runs).
  try {
    if (view::have_charting())
      view::write_page(out / "report.html", view::render_html(view::page_data({out}, view::Limits{})), "report.html");
    else note += std::string(note.empty() ? "" : "; ") + "no report.html: this zmpctl was built without uPlot";
  } catch (const std::exception& e) {
    note += std::string(note.empty() ? "" : "; ") + "no report.html: " + e.what();
  }
  return note;
}

}  // namespace zmpctl::sweep
