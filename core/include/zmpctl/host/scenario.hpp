#pragma once
/// @file Scenario: one JSON file describing a run — robot (path or inline), environment,
/// backend (one parameter block per backend), control period and duration, estimator,
/// actuator limits, initial posture, phases, fall criteria and logging.
///
/// Loading is strict: unknown keys, wrong types and out-of-range values are errors that
/// name the file, the JSON pointer, expected vs found and a hint; all of them are reported
/// at once (ConfigError). Plugin parameter blocks are kept as JSON here and validated
/// against each plugin's own JSON Schema when the run is built (see runner.hpp).
#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "zmpctl/host/actuator.hpp"
#include "zmpctl/host/sensor_model.hpp"
#include "zmpctl/environment.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/model.hpp"

namespace zmpctl {

/// A plugin chosen in the config, with its parameter block and where it was written.
struct PluginSpec {
  std::string plugin;
  nlohmann::json params = nlohmann::json::object();
  std::string pointer;  ///< JSON pointer of the block (errors in params go under pointer + "/params")
};

/// A reference channel of a law: an interpolator started from a signal at phase entry.
struct ReferenceSpec {
  std::string channel;
  std::optional<PluginSpec> interpolator;  ///< none: hold the start value
  std::string from;                        ///< signal name giving the start value ("" = law default)
  std::optional<double> value;             ///< a constant instead of a signal
  std::string pointer;
};

struct LawSpec {
  std::string name;
  PluginSpec plugin;
  std::vector<std::string> joints;
  std::vector<ReferenceSpec> references;
};

/// Guard expression on the state; evaluated by the phase machine every tick.
struct GuardSpec {
  enum class Kind {
    after,
    above,
    below,
    touchdown,
    liftoff,
    reference_done,
    entered,
    all,
    any,
    never
  } kind = Kind::never;
  double value = 0.0;         ///< seconds (after), threshold (above/below), count (entered)
  double min_height_m = 0.0;  ///< touchdown: armed only once the foot rose above this
  std::string signal;  ///< above/below: signal; touchdown/liftoff: foot; reference_done: "law.channel"; entered: phase
  std::vector<GuardSpec> children;  ///< all/any
  std::string pointer;
};

struct ExitSpec {
  std::string to;  ///< target phase, or "end" to finish the run successfully
  GuardSpec when;
  std::string pointer;
};

struct PhaseSpec {
  std::string name;
  std::vector<LawSpec> laws;
  std::vector<ExitSpec> exits;
  std::vector<std::string> weld_feet;  ///< feet welded while in this phase (welded contact mode)
  bool weld_all_loaded = true;         ///< no explicit list: weld every foot
  bool terminal = false;               ///< runs until run.duration_s: allowed to have no exit
  std::string pointer;
};

struct InitialSpec {
  std::string base_link;                           ///< link resting at its reference placement
  std::map<std::string, double> joint_angles_rad;  ///< θ per joint (missing: 0); the guess if balanced
  /// Solve the posture from the environment: every foot flat at its reference placement,
  /// at rest, static CoP at cop_m (docs/model.md §3.3: φ = α, P = 0 on any slope).
  bool balanced = false;
  double cop_m = 0.0;
  std::string pointer;
};

struct FallSpec {
  double max_abs_phi_rad = 1.2;          ///< |φ| beyond this is a fall
  double max_unloaded_s = 0.25;          ///< no load on any cell for longer than this is a fall
  double max_joint_speed_radps = 200.0;  ///< beyond this the simulation is a runaway
};

/// One check of the scenario's "success" list: what the run must have done for its end to count
/// as a success (exit 0). Evaluated once, when the run has ended without a fall, a fault or a
/// stop (host/success_checks.hpp); a run that fails one exits 4.
struct SuccessCheckSpec {
  enum class Kind { steps_at_least, below, above, abs_below, reached } kind = Kind::steps_at_least;
  double value = 0.0;    ///< steps (steps_at_least) or the threshold (below, above, abs_below)
  std::string name;      ///< the signal (below, above, abs_below) or the phase, or "end" (reached)
  nlohmann::json given;  ///< the check as written, reported in summary.json
  std::string pointer;   ///< where it is written, e.g. /success/1
};

struct RunSpec {
  double duration_s = 10.0;
  double control_period_s = 1e-3;
  std::size_t log_every = 1;  ///< write every n-th tick to log.csv
  /// "csv": log.csv (the default); "mcap": log.csv and, beside it, log.mcap (docs/logs.md).
  std::string log_format = "csv";
  std::string initial_phase;
};

struct Scenario {
  std::string file;                    ///< the scenario file ("" for inline JSON)
  nlohmann::json resolved;             ///< after --set, with the robot inlined: config.resolved.json
  std::vector<std::string> overrides;  ///< the --set K=V arguments applied
  RobotModel robot;
  Environment environment;
  std::string backend_name;
  PluginSpec backend;
  RunSpec run;
  PluginSpec estimator;
  ActuatorLimits actuator;
  InitialSpec initial;
  std::vector<PhaseSpec> phases;
  FallSpec fall;
  std::vector<SuccessCheckSpec> success;  ///< "success": checks of the run's end (none: exit 0 at the end)
  SensorSpec sensors;                     ///< "sensors": the simulated backends' sensor model (default off)
  std::string description;
  bool robot_loaded = false;  ///< false only when loaded with LoadOptions::collect and the robot had errors

  const PhaseSpec* phase(const std::string& name) const;
};

struct LoadOptions {
  std::vector<std::string> set;  ///< "a.b.c=VALUE" (VALUE parsed as JSON, else taken as a string)
  std::string backend;           ///< --backend NAME ("" = the file's "backend")
  /// If set, issues are added here instead of thrown, and the (possibly incomplete)
  /// scenario is returned, so that `validate` can go on to check the plugins too.
  IssueList* collect = nullptr;
};

/// Read and check a scenario file. Throws ConfigError listing every issue found.
Scenario load_scenario(const std::string& path, const LoadOptions& options = {});
/// Same, from a JSON document (file is used in messages and to resolve a relative robot path).
Scenario load_scenario_json(nlohmann::json doc, const std::string& file, const LoadOptions& options = {});

/// Apply one "a.b.c=VALUE" override to @p doc. Throws ConfigError for a malformed argument.
void apply_override(nlohmann::json& doc, const std::string& assignment, const std::string& file);

}  // namespace zmpctl
