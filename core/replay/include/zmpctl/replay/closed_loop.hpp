#pragma once
/// @file `zmpctl replay --mode closed-loop`: the recorded scenario and controller run on a
/// simulator from the recorded initial posture (the first logged joint angles, the base link at
/// its reference placement, at rest), compared with the recorded run as `zmpctl compare` compares
/// two engines (core/compare): per signal RMS / max and the first time the difference leaves the
/// tolerance band (the floor, or 4σ of the recording's own noise: measured_band.hpp; forces from
/// contact_settle_s on, the simulator's contacts settle after its reset), phase switch times aligned
/// by name, falls.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "zmpctl/host/plugin_loader.hpp"
#include "zmpctl/replay/recorded_run.hpp"

namespace zmpctl::replay {

struct SignalAgreement {
  std::string signal, unit;
  double rms = 0.0, max_abs = 0.0, t_max_s = 0.0, nrms = 0.0;
  double noise = 0.0;          ///< σ of the recording's noise (measured_band.hpp)
  double tolerance = 0.0;      ///< max(floor, 4σ) × factor
  double first_exit_s = -1.0;  ///< first time |sim − recorded| > tolerance; −1 never
};

struct PhaseSwitch {
  std::string phase;
  std::optional<double> recorded_s, simulated_s;
};

struct EngineClosedLoop {
  std::string backend, engine;
  std::filesystem::path dir;  ///< the simulated run: log.csv, summary.json …
  int exit_code = 0;
  bool fell = false;
  std::string message;
  std::vector<SignalAgreement> signals;
  std::vector<PhaseSwitch> phases;
};

EngineClosedLoop replay_closed_loop(const RecordedRun& run, const std::string& backend, const PluginRegistry& registry,
                                    double tolerance_factor, double contact_settle_s,
                                    const std::filesystem::path& out_dir);

nlohmann::json to_json(const EngineClosedLoop& e);

}  // namespace zmpctl::replay
