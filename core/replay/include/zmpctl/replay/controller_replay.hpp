#pragma once
/// @file `zmpctl replay --mode controller`: the recorded sensor frames through the controller
/// alone (the Runner with a FramePlayer for a backend: estimator, phase machine, laws, actuator
/// limits — no simulator), and its commands against the recorded ones. Same build and config:
/// bit for bit equal; with --set changes (or another build) where and how much they differ.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "zmpctl/host/plugin_loader.hpp"
#include "zmpctl/replay/recorded_run.hpp"

namespace zmpctl::replay {

struct JointCommandDifference {
  std::string joint;
  std::size_t ticks_differing = 0;  ///< ticks whose command is not bit for bit the recorded one
  double max_abs_nm = 0.0;          ///< largest |replayed − recorded|
  double t_at_max_s = 0.0;          ///< log time of that tick
  double rms_nm = 0.0;              ///< over the ticks compared
};

struct ControllerReplayResult {
  std::size_t ticks_recorded = 0;
  std::size_t ticks_replayed = 0;
  std::size_t ticks_compared = 0;   ///< min of the two
  std::size_t ticks_differing = 0;  ///< ticks where any joint's command or the mode differs
  bool exact = false;               ///< same number of ticks, every command bit for bit equal
  std::int64_t first_difference_tick = -1;
  double first_difference_t_s = 0.0;
  std::vector<JointCommandDifference> joints;
  std::string replay_stop;  ///< why the replayed run stopped
};

/// Replay @p run (require_full_rate_frames is checked here) and write the replayed run (log.csv,
/// frames.csv, summary.json …) into @p out_dir.
ControllerReplayResult replay_controller(const RecordedRun& run, const PluginRegistry& registry,
                                         const std::filesystem::path& out_dir);

nlohmann::json to_json(const ControllerReplayResult& r);

}  // namespace zmpctl::replay
