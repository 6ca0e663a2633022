#pragma once
/// @file Backend: one interface for every physics engine and for the real robot.
///
/// Lifecycle (as ros2_control's configure → activate): create (plugin, params validated by
/// schema) → load(model, environment): everything that can be checked offline, no side
/// effects outside the process (throws ConfigError / std::runtime_error) → activate(): acquire
/// sockets / hardware (called by `run`, never by `validate`) → reset(initial) →
/// { read → write → advance }*. read/write/advance are the per-tick path: they return Status
/// and never throw.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "zmpctl/command.hpp"
#include "zmpctl/environment.hpp"
#include "zmpctl/kinematics.hpp"
#include "zmpctl/model.hpp"
#include "zmpctl/sensors.hpp"
#include "zmpctl/status.hpp"

namespace zmpctl {

/// Initial configuration: paper angles of every joint, and the pose of one base link
/// (usually the stance foot resting on the ground in its reference placement).
struct InitialState {
  std::array<double, kMaxJoints> theta_rad{};
  std::array<double, kMaxJoints> theta_dot_radps{};  ///< joint rates, base link at rest (0: a run starts at rest)
  std::size_t base_link = 0;
  Pose2 base_pose{};
};

/// How a backend built the model (reported, so that engines can be compared).
struct BuiltLink {
  std::string name;
  double mass_kg = 0.0;
  double inertia_kgm2 = 0.0;
  Vec2 com_m;  ///< at the initial posture
};

/// A contact point / load cell as built: world position at the initial posture.
struct BuiltCell {
  std::string name;
  Vec2 position_m;
};

struct BackendInfo {
  std::string name;                       ///< plugin name, e.g. "ode"
  std::string engine;                     ///< e.g. "ODE"
  std::string engine_version;             ///< e.g. "0.16.2"
  std::vector<std::string> capabilities;  ///< e.g. "unilateral", "welded", "ground_truth"
  std::vector<std::string> honoured;      ///< environment keys it honours, e.g. "slope_rad"
  std::vector<BuiltLink> links;           ///< as built, after reset
  std::vector<BuiltCell> cells;           ///< contact points / load cells as built, after reset
  double total_mass_kg = 0.0;             ///< sum of the built link masses
  Vec2 com_m;                             ///< whole-robot CoM at the initial posture
  double physics_step_s = 0.0;
  std::vector<std::string> warnings;  ///< engine warnings so far (e.g. solver trouble), summarised
  /// Event counters so far (e.g. the robot's dropped/stale/corrupt frames), written to
  /// summary.json as backend.counters {name: count}.
  std::vector<std::pair<std::string, std::uint64_t>> counters;
};

/// Fills @p info's total_mass_kg and com_m (mass-weighted) from its links as built.
inline void summarise_mass(BackendInfo& info) noexcept {
  info.total_mass_kg = 0.0;
  info.com_m = Vec2{};
  for (const BuiltLink& l : info.links) {
    info.total_mass_kg += l.mass_kg;
    info.com_m = info.com_m + l.mass_kg * l.com_m;
  }
  if (info.total_mass_kg > 0.0) info.com_m = (1.0 / info.total_mass_kg) * info.com_m;
}

/// The strings of a JSON array of strings such as a descriptor's capabilities, so that a
/// backend's describe() and its descriptor read one constant. Setup only (allocates).
std::vector<std::string> string_list(const char* json_array);

class Backend {
 public:
  virtual ~Backend() = default;
  /// Build the engine model. Throws ConfigError for an environment setting the backend
  /// cannot honour, std::runtime_error for engine failures.
  virtual void load(const RobotModel& model, const Environment& environment) = 0;
  /// Acquire what a run needs outside the process (bind sockets, open hardware), after load.
  /// `zmpctl validate` never calls it. Default: nothing to acquire. Throws std::runtime_error.
  virtual void activate() {}
  /// Place the robot at rest in @p initial. Throws on failure.
  virtual void reset(const InitialState& initial) = 0;
  /// The latest measurement. No allocation, no throw.
  virtual Status read(SensorFrame& frame) noexcept = 0;
  /// Torques to hold until the next write; weld requests (welded contact mode only).
  virtual Status write(const ActuatorCommand& command, const ContactRequest& contacts) noexcept = 0;
  /// What the last write() really applied, when a backend may replace the command it was given
  /// (the robot: its safe command on a fault bit, the watchdog or a joint limit; its torque
  /// clamps): overwrite @p command with it and return true. Default: false, @p command as
  /// given was applied. The runner logs this in tau.<joint>. No allocation, no throw.
  virtual bool applied_command(ActuatorCommand& command) const noexcept {
    (void)command;
    return false;
  }
  /// Advance the engine by @p dt_s (one physics step for simulators).
  virtual Status advance(double dt_s) noexcept = 0;
  /// Fixed physics step of a simulator (the control period must be an integer multiple).
  virtual double physics_step_s() const noexcept = 0;
  /// True for hardware: the runner then paces ticks on a steady clock.
  virtual bool realtime() const noexcept { return false; }
  /// Simulator truth for logs and tests: link poses in the ground frame. False if none.
  virtual bool ground_truth(LinkPoses& poses) const noexcept {
    (void)poses;
    return false;
  }
  /// What the backend is and how it built the model. Its capabilities must be those of the
  /// plugin's descriptor (the host checks when it creates the backend).
  virtual BackendInfo describe() const = 0;
  /// The engine's own message for the last fault (static or member storage), "" if none.
  virtual const char* fault_message() const noexcept { return ""; }
};

}  // namespace zmpctl
