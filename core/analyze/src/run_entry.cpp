// Operating points from a recorded run (`zmpctl analyze --from RUN_DIR`): the posture at the first
// logged tick of each phase, for the phases entered from a motion (the holds after touchdown).
#include <cmath>
#include <fstream>
#include <sstream>

#include "analysis_detail.hpp"
#include "zmpctl/error.hpp"

namespace zmpctl::analyze {

std::map<std::string, RunEntry> run_entries(const Scenario& s, const std::string& dir) {
  const std::string file = dir + "/log.csv";
  std::ifstream in(file);
  if (!in)
    throw ConfigError(ConfigIssue{file, "", "cannot read the run's log", "the log.csv of a zmpctl run",
                                  "no readable file", "--from names the output directory of zmpctl run"});
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) names.push_back(c);
  }
  auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<long>(i);
    return -1L;
  };
  const long phase_col = column("phase"), t_col = column("t");
  std::vector<long> q_cols;
  for (const auto& j : s.robot.joints()) q_cols.push_back(column("q." + j.name));
  for (std::size_t k = 0; k < q_cols.size(); ++k)
    if (q_cols[k] < 0 || phase_col < 0 || t_col < 0)
      throw ConfigError(ConfigIssue{file, "",
                                    "the log has no column \"" +
                                        (phase_col < 0 ? std::string("phase")
                                         : t_col < 0   ? std::string("t")
                                                       : "q." + s.robot.joints()[k].name) +
                                        "\"",
                                    "a log of a run of this scenario's robot", "columns " + line,
                                    "record the run with the same robot file"});
  std::map<std::string, RunEntry> out;
  std::vector<double> row;
  std::vector<std::string> cells;
  while (std::getline(in, line)) {
    row.clear();
    cells.clear();
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) {
      cells.push_back(c);
      row.push_back(c.empty() ? NAN : std::strtod(c.c_str(), nullptr));
    }
    if (row.size() < names.size()) continue;
    // The recorder writes the phase's name; an index into the scenario's phases is read too.
    const std::string& cell = cells[static_cast<std::size_t>(phase_col)];
    std::string name;
    for (const auto& ph : s.phases)
      if (ph.name == cell) name = ph.name;
    if (name.empty()) {
      char* end = nullptr;
      const double ph = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || *end != '\0' || !(ph >= 0.0) || ph >= static_cast<double>(s.phases.size())) continue;
      name = s.phases[static_cast<std::size_t>(ph)].name;
    }
    if (out.count(name)) continue;
    RunEntry e;
    e.t_s = row[static_cast<std::size_t>(t_col)];
    e.theta.resize(static_cast<Eigen::Index>(q_cols.size()));
    for (std::size_t k = 0; k < q_cols.size(); ++k)
      e.theta[static_cast<Eigen::Index>(k)] = row[static_cast<std::size_t>(q_cols[k])];
    if (e.theta.allFinite()) out[name] = e;
  }
  return out;
}

}  // namespace zmpctl::analyze
