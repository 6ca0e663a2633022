// zmpctl convert RUN --to mcap|csv: a run's log.csv (with summary.json) to log.mcap, or its
// log.mcap back to log.csv's columns (docs/logs.md). The robot comes from the run's
// config.resolved.json (the model inlined there), for the MCAP file's forward kinematics and
// for log.csv's column names.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "mcap_log.hpp"
#include "mcap_reader.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/host/log_table.hpp"
#include "zmpctl/host/recorder.hpp"
#include "zmpctl/host/run_setup.hpp"
#include "zmpctl/host/runner.hpp"

namespace zmpctl::app {

namespace {

namespace fs = std::filesystem;

ConfigError user_error(const fs::path& file, const std::string& message, const std::string& expected,
                       const std::string& found, const std::string& hint) {
  return ConfigError(ConfigIssue{file.string(), "", message, expected, found, hint});
}

RobotModel run_model(const fs::path& dir) {
  const fs::path cfg = dir / "config.resolved.json";
  std::ifstream in(cfg);
  if (!in)
    throw user_error(cfg, "cannot read the run's resolved configuration", "the output directory of `zmpctl run`",
                     "no config.resolved.json", "");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw user_error(cfg, "invalid JSON", "config.resolved.json as zmpctl run writes it", e.what(), "");
  }
  if (!doc.contains("robot") || !doc["robot"].is_object())
    throw ConfigError(ConfigIssue{cfg.string(), "/robot", "no robot model", "the robot inlined as an object",
                                  doc.contains("robot") ? doc["robot"].type_name() : "nothing", ""});
  return RobotModel::from_json(doc["robot"], cfg.string(), "/robot");
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int to_mcap(const fs::path& dir, const fs::path& out) {
  const RobotModel model = run_model(dir);
  LogTable table;
  try {
    table = LogTable::read_csv(dir / "log.csv");
  } catch (const std::runtime_error& e) {
    throw user_error(dir / "log.csv", e.what(), "log.csv of `zmpctl run`", "", "");
  }
  const auto& names = table.names();
  // Label columns (phase, support): each distinct text an index, in order of appearance.
  std::vector<std::vector<std::string>> labels(names.size());
  std::vector<std::vector<double>> index(names.size());
  for (std::size_t c = 0; c < names.size(); ++c) {
    const auto& text = table.text(names[c]);
    if (text.empty()) continue;
    std::map<std::string, double> ids;
    for (const auto& s : text) {
      auto [it, fresh] = ids.emplace(s, static_cast<double>(labels[c].size()));
      if (fresh) labels[c].push_back(s);
      index[c].push_back(it->second);
    }
  }
  McapLog log(model, names, labels);
  log.open(out.string());
  std::vector<double> row(names.size());
  for (std::size_t r = 0; r < table.rows(); ++r) {
    for (std::size_t c = 0; c < names.size(); ++c) row[c] = index[c].empty() ? table.values(names[c])[r] : index[c][r];
    log.write_row(row.data());
  }
  // A finished run's summary; an interrupted one's (complete: false) too, as it says so itself.
  log.finish(fs::exists(dir / "summary.json") ? nlohmann::json::parse(text_of(dir / "summary.json")).dump(2) : "");
  std::cout << "zmpctl convert: " << table.rows() << " rows of " << (dir / "log.csv").string() << " into "
            << out.string() << "\n";
  return kExitOk;
}

double number(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return NAN;
  return j[key].get<double>();
}
double number(const nlohmann::json& j, const char* map, const std::string& key) {
  if (!j.contains(map) || !j[map].contains(key) || j[map][key].is_null()) return NAN;
  return j[map][key].get<double>();
}

int to_csv(const fs::path& dir, const fs::path& out) {
  const RobotModel model = run_model(dir);
  mcap::ReadFile file;
  try {
    file = mcap::read_file((dir / "log.mcap").string());
  } catch (const std::runtime_error& e) {
    throw user_error(dir / "log.mcap", e.what(), "log.mcap of `zmpctl run --log-format mcap`", "", "");
  }
  auto topic = [&](const std::string& t) -> const std::vector<mcap::ReadMessage>& {
    static const std::vector<mcap::ReadMessage> none;
    const auto it = file.by_topic.find(t);
    return it == file.by_topic.end() ? none : it->second;
  };
  const auto& joints = topic("/joint_states");
  const auto& cop = topic("/cop");
  const auto& phi = topic("/phi");
  const auto& com = topic("/com");
  const auto& cells = topic("/load_cells");
  const auto& phases = topic("/phase");
  const auto& robot = topic("/robot_frame");
  const std::size_t n = joints.size();
  if (cop.size() != n || phi.size() != n || com.size() != n || cells.size() != n ||
      (!robot.empty() && robot.size() != n))
    throw user_error(dir / "log.mcap", "channels of unequal length", "one message per row on every channel",
                     std::to_string(n) + " joint states, " + std::to_string(cop.size()) + " CoP messages", "");
  std::vector<std::string> names = LogSchema::names(model);
  const std::size_t robot_at = names.size();
  if (!robot.empty())
    for (const char* c : LogSchema::robot_columns()) names.emplace_back(c);
  Recorder rec(names, n);
  std::vector<std::string> phase_labels, support_labels = LogSchema::support_labels();
  auto label_index = [](std::vector<std::string>& l, const std::string& s) {
    for (std::size_t i = 0; i < l.size(); ++i)
      if (l[i] == s) return static_cast<double>(i);
    l.push_back(s);
    return static_cast<double>(l.size() - 1);
  };
  std::vector<double> phase_of_row(n, NAN);
  {
    // Phase events hold from their tick on (the first row has one).
    std::size_t e = 0;
    double current = NAN;
    for (std::size_t i = 0; i < n; ++i) {
      while (e < phases.size() && phases[e].log_time_ns <= joints[i].log_time_ns) {
        current = label_index(phase_labels, nlohmann::json::parse(phases[e].data).value("phase", std::string("?")));
        ++e;
      }
      phase_of_row[i] = current;
    }
  }
  std::vector<std::vector<double>> rows(n, std::vector<double>(names.size(), NAN));
  const LogSchema schema(model);
  for (std::size_t i = 0; i < n; ++i) {
    auto& row = rows[i];
    const auto js = nlohmann::json::parse(joints[i].data);
    const auto cj = nlohmann::json::parse(cop[i].data);
    const auto lc = nlohmann::json::parse(cells[i].data);
    row[LogSchema::kT] = number(js, "t_s");
    row[LogSchema::kPhase] = phase_of_row[i];
    row[LogSchema::kSupport] = label_index(support_labels, cj.value("support", std::string("?")));
    row[LogSchema::kCop] = number(cj, "cop_m");
    row[LogSchema::kCopRef] = number(cj, "cop_ref_m");
    row[LogSchema::kPhi] = number(nlohmann::json::parse(phi[i].data), "phi_rad");
    row[LogSchema::kComX] = number(nlohmann::json::parse(com[i].data), "com_x_m");
    row[LogSchema::kForce] = number(lc, "force_total_n");
    for (std::size_t j = 0; j < model.joints().size(); ++j) {
      const std::string& name = model.joints()[j].name;
      row[schema.q(j)] = number(js, "position_rad", name);
      row[schema.qd(j)] = number(js, "velocity_radps", name);
      row[schema.tau(j)] = number(js, "effort_nm", name);
    }
    for (std::size_t k = 0; k < model.load_cells().size(); ++k)
      row[schema.force(k)] = number(lc, "force_n", model.load_cells()[k].name);
    if (!robot.empty()) {
      const auto rf = nlohmann::json::parse(robot[i].data);
      row[robot_at + LogSchema::kTRobot] = number(rf, "t_robot_s");
      row[robot_at + LogSchema::kSequence] = number(rf, "sequence");
      row[robot_at + LogSchema::kFlags] = number(rf, "flags");
    }
  }
  rec.set_labels(LogSchema::kPhase, phase_labels);
  rec.set_labels(LogSchema::kSupport, support_labels);
  rec.allocate();
  for (const auto& r : rows) {
    double* slot = rec.next_row();
    std::copy(r.begin(), r.end(), slot);
  }
  rec.write_csv(out);
  std::cout << "zmpctl convert: " << n << " rows of " << (dir / "log.mcap").string()
            << (file.complete ? "" : " (a file without its summary: an interrupted run)") << " into " << out.string()
            << "\n";
  return kExitOk;
}

}  // namespace

int cmd_convert(const ConvertOptions& o) {
  try {
    const fs::path dir(o.dir);
    if (o.to != "mcap" && o.to != "csv")
      throw ConfigError(ConfigIssue{"--to", "", "not a log format", "mcap or csv", "\"" + o.to + "\"", ""});
    if (!fs::is_directory(dir))
      throw user_error(dir, "not a directory", "the output directory of `zmpctl run`", "", "");
    const fs::path out = o.out.empty() ? dir / (o.to == "mcap" ? "log.mcap" : "log.csv") : fs::path(o.out);
    if (fs::exists(out))
      throw user_error(out, "the file to write is already there", "a new file", "an existing file",
                       "give another --out FILE (convert never overwrites)");
    return o.to == "mcap" ? to_mcap(dir, out) : to_csv(dir, out);
  } catch (const ConfigError& e) {
    return report_setup_error(e);
  } catch (const std::runtime_error& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kExitBadInput;
  }
}

}  // namespace zmpctl::app
