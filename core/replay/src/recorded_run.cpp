#include "zmpctl/replay/recorded_run.hpp"

#include <fstream>

#include "zmpctl/error.hpp"
#include "zmpctl/host/run_setup.hpp"

namespace zmpctl::replay {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void refuse(const fs::path& file, const std::string& message, const std::string& expected,
                         const std::string& found, const std::string& hint, const std::string& pointer = "") {
  throw ConfigError(ConfigIssue{file.string(), pointer, message, expected, found, hint});
}

std::string join(const std::vector<std::string>& v, std::size_t max = 8) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < max; ++i) s += (i ? ", " : "") + v[i];
  if (v.size() > max) s += ", …";
  return s;
}

/// The columns of @p wanted missing from @p table.
std::vector<std::string> missing(const LogTable& table, const std::vector<std::string>& wanted) {
  std::vector<std::string> out;
  for (const auto& w : wanted)
    if (!table.has(w)) out.push_back(w);
  return out;
}

/// Joint or cell names of columns "prefix<name>" in @p table.
std::vector<std::string> names_with(const LogTable& table, const std::string& prefix) {
  std::vector<std::string> out;
  for (const auto& n : table.names())
    if (n.rfind(prefix, 0) == 0) out.push_back(n.substr(prefix.size()));
  return out;
}

/// A log whose joints or cells are not the robot's is from another robot; otherwise missing
/// columns are missing columns.
void check_columns(const LogTable& table, const std::vector<std::string>& wanted, const RobotModel& robot,
                   const std::string& joint_prefix, const std::string& what_for) {
  const auto absent = missing(table, wanted);
  if (absent.empty()) return;
  const auto joints = names_with(table, joint_prefix);
  const auto cells = names_with(table, "f.");
  if (!joints.empty() && (joints != robot.joint_names() || cells != robot.cell_names()))
    refuse(table.source(), "a log from another robot",
           "the joints [" + join(robot.joint_names()) + "] and cells [" + join(robot.cell_names()) +
               "] of the scenario's robot \"" + robot.name() + "\"",
           "joints [" + join(joints) + "], cells [" + join(cells) + "]",
           "replay a run of this robot, or do not change the robot with --set");
  refuse(table.source(), "columns missing (" + what_for + ")", "the columns " + join(wanted, 40),
         std::to_string(absent.size()) + " missing: " + join(absent),
         "replay the unmodified output directory of `zmpctl run`");
}

}  // namespace

RecordedRun load_recorded_run(const fs::path& dir, const std::vector<std::string>& set) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    refuse(dir, "not a run directory",
           "the output directory of `zmpctl run` (log.csv, summary.json, config.resolved.json)",
           fs::exists(dir, ec) ? "a file" : "nothing (no such directory)",
           "give the directory `zmpctl run --out DIR` wrote");
  for (const char* f : {"config.resolved.json", "log.csv"})
    if (!fs::is_regular_file(dir / f, ec))
      refuse(dir, "not a run directory",
             "the output directory of `zmpctl run` (log.csv, summary.json, config.resolved.json)",
             std::string("no ") + f, "give the directory `zmpctl run --out DIR` wrote");
  RecordedRun run;
  run.dir = dir;
  run.set = set;
  const fs::path summary = dir / "summary.json";
  if (!fs::is_regular_file(summary, ec))
    refuse(summary, "interrupted run: no summary.json, so the log's last rows are missing", "a run that finished",
           "no summary.json (killed, or it crashed)",
           "record the run again and let it finish (or stop it with SIGINT)");
  try {
    std::ifstream in(summary);
    run.summary = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    refuse(summary, "not readable JSON (the run was interrupted while writing it)", "a run that finished", e.what(),
           "record the run again");
  }
  const nlohmann::json& sj = run.summary;
  if (!sj.is_object())
    refuse(summary, "not the summary.json of zmpctl run", "an object", sj.type_name(), "record the run again");
  if (!sj.contains("complete") || !sj["complete"].is_boolean())
    refuse(summary, "no run outcome", "\"complete\": true (a run that finished)",
           sj.contains("complete") ? "\"complete\": " + sj["complete"].dump() : std::string("no \"complete\""),
           "record the run again: the summary.json of zmpctl run says whether it finished", "/complete");
  if (!sj["complete"].get<bool>())
    refuse(summary, "interrupted run: its last rows are missing", "\"complete\": true (a run that finished)",
           "\"complete\": false (killed part way; the log holds the ticks up to shortly before)",
           "record the run again and let it finish (or stop it with SIGINT, which finishes the log)", "/complete");

  LoadOptions lo;
  lo.set = set;
  const fs::path config = dir / "config.resolved.json";
  run.scenario = load_scenario(config.string(), lo);
  {
    // The robot the run was recorded on (before --set) against the one replaying it.
    std::string recorded;
    try {
      std::ifstream in(config);
      recorded = nlohmann::json::parse(in).value(nlohmann::json::json_pointer("/robot/name"), std::string());
    } catch (const std::exception&) {
    }
    if (!recorded.empty() && recorded != run.scenario.robot.name())
      refuse(config, "a log from another robot",
             "a scenario for the recorded robot "
             " + recorded + "
             "",
             "the robot "
             " + run.scenario.robot.name() + "
             "",
             "replay with the robot the run was recorded on (do not change `robot` with --set)", "/robot/name");
  }
  run.log = LogTable::read_csv(dir / "log.csv");
  check_columns(run.log, LogSchema::names(run.scenario.robot), run.scenario.robot, "q.", "log.csv");
  if (fs::is_regular_file(dir / "frames.csv", ec)) run.frames = LogTable::read_csv(dir / "frames.csv");
  return run;
}

void require_full_rate_frames(const RecordedRun& run) {
  const fs::path file = run.dir / "frames.csv";
  if (!run.frames)
    refuse(file, "no frames.csv: controller mode needs the sensor frames the controller read, at full precision",
           "a run on a backend without a physics step (the robot), which writes frames.csv",
           std::string("a run on \"") +
               run.summary.value(nlohmann::json::json_pointer("/backend/name"), std::string("?")) + "\"",
           "record the run with --backend robot (against the robot or `zmpctl emulate`)");
  const LogTable& f = *run.frames;
  check_columns(f, LogSchema::frame_names(run.scenario.robot), run.scenario.robot, "theta.", "frames.csv");
  const auto every = run.summary.value("log_every", std::uint64_t{0});
  if (every != 1)
    refuse(run.dir / "summary.json", "a decimated log: controller mode needs every tick", "run.log_every = 1",
           "run.log_every = " + (every ? std::to_string(every) : std::string("unknown")),
           "record the run again with --set run.log_every=1", "/log_every");
  const auto& tick = f.values("tick");
  if (tick.empty()) refuse(file, "no rows", "a row per tick", "only the header", "record the run again");
  for (std::size_t i = 0; i < tick.size(); ++i)
    if (tick[i] != static_cast<double>(i))
      refuse(file, "ticks missing: controller mode needs every tick",
             "tick " + std::to_string(i) + " in row " + std::to_string(i + 2),
             "tick " + std::to_string(static_cast<long long>(tick[i])),
             "replay the unmodified frames.csv of a run with run.log_every = 1");
  const auto ticks = run.summary.value("ticks", std::uint64_t{0});
  // Every tick the runner completed has its row (ticks 0 … ticks − 1), the last one included.
  if (tick.size() != ticks)
    refuse(file, "rows missing at the end (an interrupted log)", std::to_string(ticks) + " rows (summary.json ticks)",
           std::to_string(tick.size()) + " rows", "record the run again and let it finish");
}

std::vector<SensorFrame> recorded_frames(const RecordedRun& run) {
  const LogTable& f = *run.frames;
  const RobotModel& m = run.scenario.robot;
  std::vector<SensorFrame> out(f.rows());
  const auto& t = f.values("t_frame");
  const auto& seq = f.values("sequence");
  const auto& flags = f.values("flags");
  for (std::size_t i = 0; i < f.rows(); ++i) {
    out[i].t_s = t[i];
    out[i].sequence = static_cast<std::uint64_t>(seq[i]);
    out[i].status = static_cast<std::uint32_t>(flags[i]);
  }
  for (std::size_t j = 0; j < m.joints().size(); ++j) {
    const auto& th = f.values("theta." + m.joints()[j].name);
    const auto& thd = f.values("theta_dot." + m.joints()[j].name);
    for (std::size_t i = 0; i < f.rows(); ++i) {
      out[i].theta_rad[j] = th[i];
      out[i].theta_dot_radps[j] = thd[i];
    }
  }
  for (std::size_t k = 0; k < m.load_cells().size(); ++k) {
    const auto& c = f.values("f." + m.load_cells()[k].name);
    for (std::size_t i = 0; i < f.rows(); ++i) out[i].cell_force_n[k] = c[i];
  }
  return out;
}

}  // namespace zmpctl::replay
