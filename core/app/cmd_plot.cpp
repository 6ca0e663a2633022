// zmpctl plot: the paper's figures from one or more runs, drawn by gnuplot — CoP vs time with
// the reference and the single-support phases shaded (Fig. 4(a)(b), 6(a)(b)), the CoM's
// horizontal position (Fig. 4(c)) and the sway angle φ (Fig. 6(c)), runs overlaid.
#include <cstdio>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "gnuplot.hpp"
#include "zmpctl/host/runner.hpp"

namespace zmpctl::app {

namespace {

struct RunLog {
  std::filesystem::path dir;
  std::string label;
  std::vector<std::string> header;
  std::vector<std::pair<double, double>> single_support;  // [t0, t1] intervals
  bool complete = true;      // summary.json says the run finished (not killed or stopped part way)
  std::string interruption;  // why not
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string c;
  while (std::getline(ss, c, ',')) out.push_back(c);
  return out;
}

RunLog read_run(const std::filesystem::path& dir) {
  RunLog r;
  r.dir = dir;
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec))
    throw std::runtime_error(dir.string() + ": no such directory; give the output directory of `zmpctl run`");
  if (!std::filesystem::is_directory(dir, ec))
    throw std::runtime_error(dir.string() + ": not a directory; give the output directory of `zmpctl run`");
  if (!std::filesystem::is_regular_file(dir / "log.csv", ec))
    throw std::runtime_error(dir.string() + ": no log.csv (or not a file); give the output directory of `zmpctl run`");
  std::ifstream in(dir / "log.csv");
  if (!in) throw std::runtime_error((dir / "log.csv").string() + ": cannot open file");
  std::string line;
  std::getline(in, line);
  r.header = split(line);
  std::size_t ct = r.header.size(), cs = r.header.size();
  for (std::size_t i = 0; i < r.header.size(); ++i) {
    if (r.header[i] == "t") ct = i;
    if (r.header[i] == "support") cs = i;
  }
  if (ct == r.header.size() || cs == r.header.size())
    throw std::runtime_error((dir / "log.csv").string() + ": not a zmpctl log (no t or support column)");
  double open = -1.0, last_t = 0.0;
  const std::string file = (dir / "log.csv").string();
  for (std::size_t row = 1; std::getline(in, line); ++row) {
    const auto cols = split(line);
    // A line without its newline at the end of the file is a write a kill cut short (the log
    // streams during the run): left out. Anything else that is not a row of numbers is bad input
    // that gnuplot would choke on: named here, by row, line and column.
    std::string problem;
    if (cols.size() != r.header.size()) {
      problem = "has " + std::to_string(cols.size()) + " cells, the header " + std::to_string(r.header.size());
    } else {
      for (std::size_t c = 0; c < cols.size() && problem.empty(); ++c) {
        if (c == cs || r.header[c] == "phase") continue;  // labels
        char* end = nullptr;
        (void)std::strtod(cols[c].c_str(), &end);
        if (cols[c].empty() || end != cols[c].c_str() + cols[c].size())
          problem = "column " + r.header[c] + ": not a number (\"" + cols[c].substr(0, 40) + "\")";
      }
    }
    if (!problem.empty()) {
      if (in.eof()) break;
      throw std::runtime_error(file + ": row " + std::to_string(row) + " (line " + std::to_string(row + 1) + ") " +
                               problem +
                               "; every row has the header's cells and numbers in all but phase and support: the log "
                               "is damaged or hand-edited");
    }
    last_t = std::strtod(cols[ct].c_str(), nullptr);
    const bool single = cols[cs] == "left" || cols[cs] == "right";
    if (single && open < 0) open = last_t;
    if (!single && open >= 0) {
      r.single_support.emplace_back(open, last_t);
      open = -1.0;
    }
  }
  if (open >= 0) r.single_support.emplace_back(open, last_t);
  r.label = dir.filename().string();
  const RunCompleteness c = run_completeness(dir);
  r.complete = c.complete;
  r.interruption = c.why;
  std::ifstream sj(dir / "summary.json");
  if (sj && std::filesystem::is_regular_file(dir / "summary.json", ec)) {
    try {
      const auto s = nlohmann::json::parse(sj);
      char buf[96];
      // at(), not operator[]: on a const json a missing key is undefined behaviour, and the
      // summary of an interrupted run (written at its start) has neither key.
      std::snprintf(buf, sizeof buf, "slope %.2f rad (%s)", s.at("environment").at("slope_rad").get<double>(),
                    s.at("backend").at("name").get<std::string>().c_str());
      r.label = buf;
    } catch (...) {
    }
  }
  return r;
}

bool has(const RunLog& r, const std::string& col) {
  return std::find(r.header.begin(), r.header.end(), col) != r.header.end();
}

}  // namespace

int cmd_plot(const std::vector<std::string>& runs, const std::string& out_dir, const std::string& title) {
  std::vector<RunLog> logs;
  try {
    for (const auto& d : runs) logs.push_back(read_run(d));
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kExitBadInput;
  }
  const std::filesystem::path gnuplot = find_gnuplot();
  if (gnuplot.empty()) {
    std::cerr
        << "error: gnuplot not found; install it (apt-get install gnuplot-nox, or bash scripts/install-deps.sh)\n";
    return kExitBadInput;
  }
  for (const auto& l : logs)
    if (!l.complete)
      std::cerr << "warning: " << l.dir.string() << ": " << l.interruption
                << "; plotting the log up to where it ends\n";
  const std::filesystem::path out =
      std::filesystem::absolute(out_dir.empty() ? logs.front().dir : std::filesystem::path(out_dir));
  if (!prepare_output_dir(out, "--out")) return kExitBadInput;
  const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};

  struct Figure {
    const char* file;
    const char* column;
    const char* ylabel;
    double scale;
    bool reference;
  };
  const Figure figures[] = {{"cop.png", "cop", "CoP [mm]", 1e3, true},
                            {"com_x.png", "com_x", "CoM x [mm]", 1e3, false},
                            {"phi.png", "phi", "sway angle phi [rad]", 1.0, false}};
  // User text (the title, run directories, labels from summary.json) enters the script only as
  // gnuplot_string() expressions: data, never syntax (gnuplot.hpp).
  const std::filesystem::path script = out / "figures.gp";
  std::ofstream gp(script);
  gp << "# generated by zmpctl plot; strings are written as character codes (see core/app/gnuplot.hpp)\n"
     << "set datafile separator ','\nset datafile missing 'nan'\n"
     << "set terminal pngcairo size 900,420 font ',10' noenhanced\nset grid\nset key outside right top noenhanced\n"
     << "set xlabel 't [s]'\n";
  gp << "user_title = " << gnuplot_string(title) << "\nshaded = " << gnuplot_string(logs.front().label) << "\n";
  for (std::size_t i = 0; i < logs.size(); ++i)
    gp << "log" << i << " = " << gnuplot_string((logs[i].dir / "log.csv").string()) << "\nlabel" << i << " = "
       << gnuplot_string(logs[i].label) << "\n";
  for (const Figure& f : figures) {
    gp << "set output " << gnuplot_string((out / f.file).string()) << "\n";
    gp << "set ylabel '" << f.ylabel << "'\nset title noenhanced user_title . (strlen(user_title) > 0 ? ': ' : '') . '"
       << f.column << " (shaded: single support of ' . shaded . ')'\n";
    gp << "unset object\n";
    int k = 1;
    for (const auto& [t0, t1] : logs.front().single_support)
      gp << "set object " << k++ << " rect from " << t0 << ", graph 0 to " << t1
         << ", graph 1 fc rgb '#e8e8e8' fs solid 1.0 noborder behind\n";
    gp << "plot ";
    bool first = true;
    for (std::size_t i = 0; i < logs.size(); ++i) {
      if (!has(logs[i], f.column)) continue;
      const char* color = colors[i % 5];
      if (!first) gp << ", \\\n     ";
      first = false;
      gp << "log" << i << " using (column('t')):(column('" << f.column << "')*" << f.scale
         << ") with lines lw 2 lc rgb '" << color << "' title '" << f.column << " ' . label" << i;
      if (f.reference && has(logs[i], "cop_ref"))
        gp << ", \\\n     log" << i << " using (column('t')):(column('cop_ref')*" << f.scale
           << ") with lines dt 2 lw 1.5 lc rgb '" << color << "' title 'cop_ref ' . label" << i;
    }
    gp << "\n";
  }
  gp.close();
  if (!gp) {
    std::cerr << "error: --out " << out.string() << ": cannot write " << script.string() << '\n';
    return kExitBadInput;
  }
  const std::filesystem::path log = out / "gnuplot.log";
  const ChildStatus st = run_gnuplot(gnuplot, script, log);
  if (!st.exited || st.code != 0) {
    std::cerr << "error: gnuplot failed on " << script.string() << " (" << st.describe() << "); see " << log.string()
              << '\n';
    return kExitFell;
  }
  for (const Figure& f : figures) std::cout << (out / f.file).string() << '\n';
  return kExitOk;
}

}  // namespace zmpctl::app
