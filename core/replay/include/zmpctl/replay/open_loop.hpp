#pragma once
/// @file `zmpctl replay --mode open-loop`: a simulator started from the recorded state and driven
/// by the recorded commands tick by tick, its predicted sensors held against the recorded ones
/// with the comparison library (core/compare; the recorded run is a source without a physics
/// step, so the tolerance band is the signal's floor, compare::signal_floor). Open-loop balance
/// is unstable, so the prediction is restarted from the recorded posture every T seconds and the
/// time each restart stays within tolerance — the prediction horizon — is reported against its
/// start time: the prediction-error curve.
///
/// A restart places the simulator at the recorded joint angles and rates (InitialState::
/// theta_dot_radps) with the recorded base link resting at its reference placement. The
/// engine has not solved its contacts at the restart's first frame, and they settle within
/// milliseconds, so its forces (f.*, force_total, cop) are compared from
/// OpenLoopOptions::contact_settle_s on. The prediction steps from one recorded sensor frame to
/// the next on the robot's clock (a stale tick repeats a frame; a late one skips frames).
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "zmpctl/host/plugin_loader.hpp"
#include "zmpctl/replay/recorded_run.hpp"

namespace zmpctl::replay {

struct OpenLoopOptions {
  double restart_every_s = 0.5;    ///< T of the prediction-error curve
  double max_horizon_s = 2.0;      ///< a restart's prediction is followed at most this long
  double tolerance_factor = 1.0;   ///< band = factor × compare::signal_floor(signal)
  double contact_settle_s = 0.01;  ///< a restart's forces (f.*, force_total, cop) are compared from then on
};

struct SignalPrediction {
  std::string signal, unit;
  double rms = 0.0, max_abs = 0.0, t_max_s = 0.0;  ///< over the whole run, predicted from t = 0
  double noise = 0.0;                              ///< σ of the recording's noise, from its frame-to-frame differences
  double tolerance = 0.0;                          ///< the band: max(floor, 4σ) × tolerance_factor
  double horizon_s = 0.0;       ///< from t = 0 until |predicted − recorded| first exceeds it (run length if never)
  double error_at_start = 0.0;  ///< mean |predicted − recorded| over the restarts' first tick
};

struct CurvePoint {
  double t_start_s = 0.0;
  double horizon_s = 0.0;    ///< until any signal left its band (capped at max_horizon_s / the run's end)
  bool capped = false;       ///< stayed within tolerance as long as it was followed
  std::string first_signal;  ///< the signal that left first
};

struct EngineOpenLoop {
  std::string backend;
  std::string engine;         ///< as the backend describes itself
  std::filesystem::path dir;  ///< OUT/<backend>: log.csv (predicted from t = 0), curve.csv
  std::vector<SignalPrediction> signals;
  double horizon_s = 0.0;  ///< of the prediction from t = 0: min over the signals
  std::vector<CurvePoint> curve;
  double median_horizon_s = 0.0;  ///< over the curve
  std::string failure;            ///< set when the engine could not run the replay
};

/// The recorded commands and sensors at every tick (log.csv with run.log_every = 1): throws
/// ConfigError for a decimated or incomplete log.
void require_full_rate_log(const RecordedRun& run);

EngineOpenLoop replay_open_loop(const RecordedRun& run, const std::string& backend, const PluginRegistry& registry,
                                const OpenLoopOptions& options, const std::filesystem::path& out_dir);

nlohmann::json to_json(const EngineOpenLoop& e);

}  // namespace zmpctl::replay
