#pragma once
/// @file A run directory read back for `zmpctl replay`: its resolved scenario (with --set
/// changes), summary.json, log.csv and, from a backend without a physics step (the robot),
/// frames.csv — the sensor frames the controller read and the commands it gave, every logged
/// tick at full precision (host/run_setup.hpp, LogSchema::frame_names). Every problem with the
/// input is a ConfigError naming the file, what is wrong and the fix (exit 2).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "zmpctl/host/log_table.hpp"
#include "zmpctl/host/scenario.hpp"
#include "zmpctl/sensors.hpp"

namespace zmpctl::replay {

struct RecordedRun {
  std::filesystem::path dir;
  std::vector<std::string> set;  ///< the replay's --set, applied to the recorded scenario
  nlohmann::json summary;
  Scenario scenario;               ///< config.resolved.json, with the replay's --set applied
  LogTable log;                    ///< log.csv
  std::optional<LogTable> frames;  ///< frames.csv, if the run wrote one
};

/// Read @p dir: refuses, with the file and the fix, a path that is not a run directory, an
/// interrupted run (summary.json missing or "complete": false: its last rows are missing), a
/// log whose columns are not those of the scenario's robot (another robot, or missing columns).
RecordedRun load_recorded_run(const std::filesystem::path& dir, const std::vector<std::string>& set = {});

/// For controller mode: frames.csv present, every tick logged (run.log_every = 1, ticks 0, 1,
/// 2 … without a gap), every column of the robot there. Throws ConfigError otherwise.
void require_full_rate_frames(const RecordedRun& run);

/// The recorded sensor frames, bit for bit as the controller read them (frames.csv).
std::vector<SensorFrame> recorded_frames(const RecordedRun& run);

}  // namespace zmpctl::replay
