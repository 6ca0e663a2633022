// One run's data for the page (view.hpp): the robot from config.resolved.json, the slope, the
// phases and supports as intervals (from every row), and the log's columns decimated to
// Limits::max_rows.
#include <cmath>
#include <cstdio>
#include <fstream>

#include "view_io.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/host/log_table.hpp"
#include "zmpctl/model.hpp"
#include "zmpctl/view/view.hpp"

namespace zmpctl::view {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// A value for the page: 7 significant digits (well below a pixel for positions, see docs/view.md),
/// NaN as null.
json number(double v) { return page_number(v, 7); }

json vec(const Vec2& v) { return json::array({v.x, v.y}); }

json robot_json(const RobotModel& m, const json& resolved) {
  json r;
  r["name"] = m.name();
  json links = json::array();
  for (const auto& l : m.links()) links.push_back({{"name", l.name}, {"mass_kg", l.mass_kg}, {"com_m", vec(l.com_m)}});
  json joints = json::array();
  for (const auto& j : m.joints())
    joints.push_back({{"name", j.name},
                      {"parent", j.parent},
                      {"child", j.child},
                      {"anchor_m", vec(j.anchor_m)},
                      {"angle_sign", j.angle_sign},
                      {"angle_offset_rad", j.angle_offset_rad}});
  json cells = json::array();
  for (const auto& c : m.load_cells())
    cells.push_back({{"name", c.name}, {"link", c.link}, {"position_m", vec(c.position_m)}});
  json feet = json::array();
  for (const auto& f : m.feet()) {
    const char* side = f.side == Side::left ? "left" : f.side == Side::right ? "right" : "center";
    feet.push_back({{"name", f.name},
                    {"link", f.link},
                    {"inner_cell", f.inner_cell},
                    {"outer_cell", f.outer_cell},
                    {"ankle_joint", f.ankle_joint},
                    {"side", side}});
  }
  r["links"] = links;
  r["joints"] = joints;
  r["cells"] = cells;
  r["feet"] = feet;
  // The link drawn at its reference pose in double support (docs: the stance foot in single support).
  std::size_t base = m.root_link();
  if (const auto* b = resolved.contains("initial") ? &resolved["initial"] : nullptr;
      b && b->is_object() && b->contains("base_link") && (*b)["base_link"].is_string()) {
    const std::size_t i = m.link_index((*b)["base_link"].get<std::string>());
    if (i != RobotModel::npos) base = i;
  }
  r["base_link"] = base;
  return r;
}

/// [{name, t0_s, t1_s}] from a label column: one interval per run of equal labels (t1 = the next
/// interval's first stamp, or the last stamp).
json intervals(const std::vector<double>& t, const std::vector<std::string>& label) {
  json out = json::array();
  std::size_t start = 0;
  for (std::size_t i = 1; i <= t.size(); ++i) {
    if (i < t.size() && label[i] == label[start]) continue;
    const double t1 = i < t.size() ? t[i] : t.back();
    out.push_back({{"name", label[start]}, {"t0_s", number(t[start])}, {"t1_s", number(t1)}});
    start = i;
  }
  return out;
}

}  // namespace

const std::vector<std::string>& required_columns() {
  static const std::vector<std::string> cols = {"t", "phase", "support", "cop", "cop_ref", "phi", "com_x"};
  return cols;
}

json run_data(const fs::path& dir, const std::string& label, const Limits& limits) {
  const fs::path config = dir / "config.resolved.json";
  const fs::path log_file = dir / "log.csv";
  const json resolved = read_json_file(config, "the config.resolved.json that `zmpctl run` writes beside log.csv");
  if (!resolved.is_object() || !resolved.contains("robot") || !resolved["robot"].is_object())
    throw ConfigError(ConfigIssue{config.string(), "/robot", "no robot in the resolved configuration",
                                  "an object (the robot, inlined by zmpctl run)", "none",
                                  "give the output directory of a `zmpctl run` of this version"});
  const RobotModel robot = RobotModel::from_json(resolved["robot"], config.string(), "/robot");
  double slope = 0.0;
  if (const json::json_pointer p("/environment/slope_rad"); resolved.contains(p) && resolved[p].is_number())
    slope = resolved[p].get<double>();

  LogTable log;
  try {
    log = LogTable::read_csv(log_file);
  } catch (const std::exception& e) {
    throw ConfigError(ConfigIssue{log_file.string(), "", "cannot read the log", "a log.csv of `zmpctl run`", e.what(),
                                  "run the scenario again (zmpctl run ... --out " + dir.string() + ")"});
  }
  std::vector<std::string> need = required_columns();
  for (const auto& j : robot.joints()) need.push_back("q." + j.name);
  std::string missing;
  for (const auto& c : need)
    if (!log.has(c)) missing += (missing.empty() ? "" : ", ") + c;
  if (!missing.empty())
    throw ConfigError(ConfigIssue{
        log_file.string(), "", "missing log column(s) " + missing,
        "the columns of a zmpctl log: t, phase, support, cop, cop_ref, phi, com_x and q.<joint> for every joint of " +
            robot.name(),
        std::to_string(log.names().size()) + " columns without them",
        "give the output directory of `zmpctl run` whose config.resolved.json matches this log"});
  if (log.rows() == 0)
    throw ConfigError(ConfigIssue{log_file.string(), "", "the log has no rows", "at least one logged sample",
                                  "a header only", "run the scenario for longer than one log period"});

  json r;
  r["label"] = label;
  r["dir"] = shown_path(dir.string());  // never an absolute path of this machine (view_io.hpp)
  r["description"] = resolved.value("description", "");
  r["backend"] =
      resolved.contains("backend") && resolved["backend"].is_string() ? resolved["backend"].get<std::string>() : "";
  r["slope_rad"] = slope;
  r["robot"] = robot_json(robot, resolved);
  const auto& t = log.values("t");
  const std::vector<std::string>& phase = log.text("phase");
  const std::vector<std::string>& support = log.text("support");
  const std::vector<std::string> none(t.size(), "");
  r["phases"] = intervals(t, phase.empty() ? none : phase);
  r["supports"] = intervals(t, support.empty() ? none : support);

  const std::size_t rows = log.rows();
  const std::size_t stride = (rows + limits.max_rows - 1) / limits.max_rows;
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < rows; i += stride) keep.push_back(i);
  if (keep.back() != rows - 1) keep.push_back(rows - 1);
  r["rows_in_log"] = rows;
  r["stride"] = stride;
  json cols = json::object();
  std::vector<std::string> names = {"t", "cop", "cop_ref", "phi", "com_x"};
  for (const auto& n : log.names())
    if (n.rfind("q.", 0) == 0 || n.rfind("tau.", 0) == 0 || n.rfind("f.", 0) == 0) names.push_back(n);
  for (const auto& n : names) {
    const auto& v = log.values(n);
    json a = json::array();
    for (const std::size_t i : keep) {
      if (n == "t") {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.10g", v[i]);  // the log's own text of t
        a.push_back(std::strtod(buf, nullptr));
      } else {
        a.push_back(number(v[i]));
      }
    }
    cols[n] = a;
  }
  r["columns"] = cols;
  // Support label per kept row (index into support_names): the page draws the stance foot at its place.
  json names_s = json::array(), codes = json::array();
  std::vector<std::string> seen;
  for (const std::size_t i : keep) {
    const std::string s = support.empty() ? "" : support[i];
    std::size_t k = 0;
    while (k < seen.size() && seen[k] != s) ++k;
    if (k == seen.size()) seen.push_back(s);
    codes.push_back(k);
  }
  for (const auto& s : seen) names_s.push_back(s);
  r["support_names"] = names_s;
  r["support_code"] = codes;
  return r;
}

}  // namespace zmpctl::view
