// External reference time series for `zmpctl compare --reference CSV`: which of its columns
// is which log signal (explicit map, log names, or docs/model.md's names for the 5-link model).
#include <algorithm>
#include <map>

#include "zmpctl/compare/compare.hpp"
#include "zmpctl/error.hpp"

namespace zmpctl::compare {

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& e : v) s += (s.empty() ? "" : ", ") + e;
  return s;
}

/// docs/model.md's column names, from the robot's feet: the ankle is the foot's joint, the hip
/// the leg's other joint; inner/outer cells as the foot declares them.
std::map<std::string, std::string> model_md_names(const RobotModel& robot) {
  std::map<std::string, std::string> m = {{"P", "cop"}, {"phi", "phi"}};
  for (const Foot& f : robot.feet()) {
    if (f.side == Side::center) continue;
    const std::string s = f.side == Side::right ? "R" : "L";
    const Joint& ankle = robot.joints()[f.ankle_joint];
    const std::size_t leg = ankle.parent == f.link ? ankle.child : ankle.parent;
    m["th" + s + "A"] = "q." + ankle.name;
    m["tau" + s + "A"] = "tau." + ankle.name;
    for (std::size_t j = 0; j < robot.joints().size(); ++j) {
      const Joint& hip = robot.joints()[j];
      if (j == f.ankle_joint || (hip.parent != leg && hip.child != leg)) continue;
      m["th" + s + "H"] = "q." + hip.name;
      m["tau" + s + "H"] = "tau." + hip.name;
    }
    m["F" + s + "O"] = "f." + robot.load_cells()[f.outer_cell].name;
    m["F" + s + "I"] = "f." + robot.load_cells()[f.inner_cell].name;
  }
  return m;
}

const char* const kModelMdNames[] = {"P",     "phi",   "thRA",  "thRH", "thLH", "thLA", "tauRA",
                                     "tauRH", "tauLH", "tauLA", "FRO",  "FRI",  "FLI",  "FLO"};

}  // namespace

std::vector<ReferenceColumn> map_reference(const std::vector<std::string>& header, const std::string& explicit_map,
                                           const RobotModel& robot, const std::string& file) {
  IssueList issues;
  const std::vector<std::string> signals = compared_signals(robot);
  const auto is_signal = [&](const std::string& s) {
    return std::find(signals.begin(), signals.end(), s) != signals.end();
  };
  const std::string fix_hint =
      "map it with --reference-map COLUMN=SIGNAL (or COLUMN=- to ignore it); signals of robot \"" + robot.name() +
      "\": " + join(signals);

  std::map<std::string, std::string> given;  // column → signal ("" ignore)
  std::size_t start = 0;
  while (start < explicit_map.size()) {
    std::size_t end = explicit_map.find(',', start);
    if (end == std::string::npos) end = explicit_map.size();
    const std::string entry = explicit_map.substr(start, end - start);
    start = end + 1;
    if (entry.empty()) continue;
    const auto eq = entry.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == entry.size()) {
      issues.add({"--reference-map", "", "malformed entry", "COLUMN=SIGNAL or COLUMN=-", "\"" + entry + "\"",
                  "e.g. --reference-map P=cop,thRA=q.right_ankle,tauf=-"});
      continue;
    }
    const std::string col = entry.substr(0, eq), sig = entry.substr(eq + 1);
    if (std::find(header.begin(), header.end(), col) == header.end()) {
      const std::string near = did_you_mean(col, header);
      issues.add({file, "column " + col, "--reference-map names a column the file does not have",
                  "one of: " + join(header), "\"" + col + "\"", near.empty() ? "" : "did you mean \"" + near + "\"?"});
      continue;
    }
    if (sig != "-" && !is_signal(sig)) {
      const std::string near = did_you_mean(sig, signals);
      issues.add({"--reference-map", "", "\"" + sig + "\" is not a compared signal of robot \"" + robot.name() + "\"",
                  "one of: " + join(signals) + " (or - to ignore the column)", "\"" + sig + "\"",
                  near.empty() ? "" : "did you mean \"" + near + "\"?"});
      continue;
    }
    given[col] = sig == "-" ? "" : sig;
  }

  const auto model_md = model_md_names(robot);
  std::vector<ReferenceColumn> out;
  bool has_t = false;
  for (const auto& col : header) {
    if (col == "t") {
      has_t = true;
      continue;
    }
    if (auto it = given.find(col); it != given.end()) {
      out.push_back({col, it->second, it->second.empty() ? "ignored (--reference-map)" : "--reference-map"});
    } else if (is_signal(col)) {
      out.push_back({col, col, "named like the log signal"});
    } else if (col == "tauf") {
      out.push_back({col, "", "ignored: the integrator state of eq. (26) is not logged"});
    } else if (auto mt = model_md.find(col); mt != model_md.end() && is_signal(mt->second)) {
      out.push_back({col, mt->second, "docs/model.md §3.3 name"});
    } else {
      const bool md = std::find(std::begin(kModelMdNames), std::end(kModelMdNames), col) != std::end(kModelMdNames);
      issues.add({file, "column " + col,
                  md ? "a docs/model.md §3.3 name that robot \"" + robot.name() + "\" has no joint or cell for"
                     : "unknown column (neither a log signal nor a docs/model.md §3.3 name)",
                  "", "", fix_hint});
    }
  }
  if (!has_t)
    issues.add({file, "column t", "no time column", "a column named t (seconds)", "columns " + join(header),
                "add a t column or rename the time column to t"});
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (!out[i].signal.empty() && out[i].signal == out[j].signal)
        issues.add({file, "column " + out[i].column,
                    "maps to " + out[i].signal + ", as column " + out[j].column + " does", "one column per signal", "",
                    "ignore one with --reference-map " + out[i].column + "=-"});
  issues.throw_if_any();
  return out;
}

Series Reference::series_for(const std::string& signal) const {
  for (const auto& c : columns)
    if (c.signal == signal) {
      Series s = series(table, c.column);
      return s;
    }
  return {};
}

}  // namespace zmpctl::compare
