#pragma once
/// @file Backend: one interface for every physics engine and for the real robot.
///
/// Lifecycle (as ros2_control's configure → activate): create (plugin, params validated by
/// schema; stage created) → load(model, environment): everything that can be checked offline,
/// no side effects outside the process (throws ConfigError / std::runtime_error; stage loaded)
/// → activate(): acquire sockets / hardware (called by `run`, never by `validate`) →
/// reset(initial) (stage ready) → { read → write → advance }*. read/write/advance are the
/// per-tick path: they return Status, never throw and never allocate. An engine implements the
/// protected do_* hooks (docs/sdk.md, "Writing a backend").
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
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
  double physics_step_s = 0.0;            ///< Backend::physics_step_s() (filled by the base)
  std::vector<std::string> warnings;      ///< engine warnings so far (e.g. solver trouble), summarised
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

/// Where a backend is in its lifecycle (Backend's public face checks it on every call).
enum class BackendStage : std::uint8_t {
  created,  ///< constructed (plugin parameters checked), no model yet
  loaded,   ///< load() succeeded: the model is built, describe() reports it
  ready     ///< reset() succeeded: read / write / advance may run
};

/// Name of a stage, for messages (static storage).
constexpr const char* to_string(BackendStage s) noexcept {
  switch (s) {
    case BackendStage::created:
      return "created";
    case BackendStage::loaded:
      return "loaded";
    case BackendStage::ready:
      return "ready";
  }
  return "?";
}

class ActuatorChain;  // the host's actuator signal chain (host/actuator_chain.hpp, libzmpctl_core)

/// What a backend declares about itself when it is constructed (before load()).
struct BackendTraits {
  const char* name = "";  ///< plugin name, for messages ("ode")
  bool realtime = false;  ///< hardware: the runner paces ticks on a steady clock, no physics step
};

/// The one interface of every physics engine and of the real robot. The public methods are not
/// virtual (as ControlLaw's): they check the lifecycle stage and the inputs once, hold the
/// latched fault and its message, split advance(dt) into physics steps, and call the protected
/// do_* hooks an engine implements (docs/sdk.md, "Writing a backend"). Defined in
/// libzmpctl_core (core/src/backend.cpp).
class Backend {
 public:
  virtual ~Backend();
  Backend(const Backend&) = delete;
  Backend& operator=(const Backend&) = delete;

  /// Build the engine model (any stage; a backend may be loaded again). Throws ConfigError for
  /// an environment setting the backend cannot honour, std::runtime_error for engine failures,
  /// std::logic_error if the engine set an impossible physics step. Stage: loaded.
  void load(const RobotModel& model, const Environment& environment);
  /// Acquire what a run needs outside the process (bind sockets, open hardware), after load.
  /// `zmpctl validate` never calls it. Throws std::logic_error before load(),
  /// std::runtime_error from the engine.
  void activate();
  /// Place the robot at rest in @p initial, clear the latched fault. Throws std::logic_error
  /// before load(), std::invalid_argument for a base link out of range or a non-finite angle or
  /// rate, std::runtime_error from the engine. Stage: ready.
  void reset(const InitialState& initial);
  /// The latest measurement. Status::not_configured before reset(); the latched fault if any
  /// (the frame is still filled). No allocation, no throw.
  Status read(SensorFrame& frame) noexcept;
  /// Torques to hold until the next write; weld requests (welded contact mode only). A
  /// non-finite torque (torque mode) is replaced by 0 before the engine sees it and reported as
  /// Status::not_finite. Status::not_configured before reset(); the latched fault if any.
  Status write(const ActuatorCommand& command, const ContactRequest& contacts) noexcept;
  /// Advance by @p dt_s: a simulator in ceil(dt/h) equal physics steps h (normally dt == h),
  /// each with the joint torques of the last write, passed through the host's actuator chain
  /// when the model has actuators (RobotModel::has_actuators()); a backend without a physics
  /// step once. Status::not_configured before
  /// reset() or for a negative or non-finite dt, the latched fault if any (a simulator then does
  /// not step). No allocation, no throw.
  Status advance(double dt_s) noexcept;
  /// What the last write() really applied, when the backend recorded it (the robot: its safe
  /// command on a fault bit, the watchdog or a joint limit; its torque clamps): overwrite
  /// @p command with it and return true. False: @p command as given was applied. The runner
  /// logs this in tau.<joint>. No allocation, no throw.
  bool applied_command(ActuatorCommand& command) const noexcept;
  /// Fixed physics step of a simulator, set by the engine at load (the control period must be
  /// an integer multiple); 0 for a backend without one (hardware, recorded frames).
  double physics_step_s() const noexcept { return physics_step_s_; }
  /// True for hardware: the runner then paces ticks on a steady clock. Known from construction.
  bool realtime() const noexcept { return traits_.realtime; }
  /// Simulator truth for logs and tests: link poses in the ground frame. False if none, before
  /// reset(), or after an engine error.
  bool ground_truth(LinkPoses& poses) const noexcept;
  /// What the backend is and how it built the model, and its warnings and event counters so far
  /// (the one place they are reported: summary.json backend.warnings / backend.counters). Its
  /// capabilities must be those of the plugin's descriptor (checked when it is created).
  BackendInfo describe() const;
  /// The message of the latched fault ("" if none): the engine's, or "<name>: <status>".
  const char* fault_message() const noexcept { return fault_message_.data(); }
  /// The latched fault (Status::ok if none), cleared by reset().
  Status fault() const noexcept { return fault_; }
  BackendStage stage() const noexcept { return stage_; }
  const char* name() const noexcept { return traits_.name; }

 protected:
  explicit Backend(const BackendTraits& traits) noexcept;

  /// The model and environment of the last load() (valid from do_load on).
  const RobotModel& model() const noexcept { return *model_; }
  const Environment& environment() const noexcept { return environment_; }
  /// The physics step h > 0 of a simulator; call in do_load (or the constructor). A backend
  /// that never calls it has none (0: hardware, recorded frames).
  void set_physics_step_s(double h_s) noexcept { physics_step_s_ = h_s; }
  /// Latch @p s (not ok) as this run's fault with @p message (copied, cut to fit; null: the
  /// base writes "<name>: <status>"). The first fault wins until reset(); returns the latched
  /// fault, so that a hook may `return latch_fault(...)`. No allocation, no throw.
  Status latch_fault(Status s, const char* message) noexcept;
  /// What the engine really applied (the robot); applied_command() then returns it.
  void record_applied(const ActuatorCommand& command) noexcept;

  /// Build the engine model from model() and environment(). Throws ConfigError /
  /// std::runtime_error. May be called again (rebuild).
  virtual void do_load() = 0;
  /// Acquire sockets / hardware; may assume do_load succeeded. Default: nothing to acquire.
  virtual void do_activate() {}
  /// Place the robot in @p initial at rest and zero the engine's clock; may assume do_load
  /// succeeded, base_link in range, every angle and rate finite, the fault cleared. Throws.
  virtual void do_reset(const InitialState& initial) = 0;
  /// Fill @p frame completely (time, sequence, θ, θ', cells, status flags) and return ok, or
  /// not_finite for a non-finite reading. May latch a fault. May assume do_reset succeeded.
  virtual Status do_read(SensorFrame& frame) noexcept = 0;
  /// Take @p command (non-finite torques already replaced by 0) and @p contacts: a simulator
  /// switches its welds here (not once a fault is latched); the robot sends the command. The
  /// torques a simulator applies come from do_apply_torques. Returns ok, limit_clamped or a
  /// fault; may latch one.
  virtual Status do_write(const ActuatorCommand& command, const ContactRequest& contacts) noexcept = 0;
  /// The generalised joint torques τ (paper convention, N·m, zero past the model's joints) to
  /// apply during the next do_step. Simulators only (physics_step_s() > 0).
  virtual void do_apply_torques(const std::array<double, kMaxJoints>& tau_nm) noexcept { (void)tau_nm; }
  /// Advance the engine by @p h_s: one physics step of a simulator (0 < h ≤ physics_step_s()),
  /// or the dt of a tick for a backend without a physics step (which is also called with a
  /// fault latched: the robot keeps its socket drained). Check the state; on a fault latch it
  /// (latch_fault) and return it. May assume do_reset succeeded and, for a simulator, no fault
  /// is latched.
  virtual Status do_step(double h_s) noexcept = 0;
  /// The joints' rates θ' now (paper convention, rad/s), which the actuator chain's
  /// speed–torque line needs before each physics step; false if the engine cannot give them
  /// (the default): then a model with actuators is refused at reset. May assume do_reset ran.
  virtual bool do_joint_rates(std::array<double, kMaxJoints>& rate_radps) const noexcept {
    (void)rate_radps;
    return false;
  }
  /// Link poses in the ground frame; may assume do_reset succeeded and no engine_error.
  virtual bool do_ground_truth(LinkPoses& poses) const noexcept {
    (void)poses;
    return false;
  }
  /// Describe the engine and the model as built (stage loaded or ready, or created: then
  /// without the model), with warnings and counters so far. The base fills physics_step_s.
  virtual BackendInfo do_describe() const = 0;

 private:
  BackendTraits traits_;
  BackendStage stage_ = BackendStage::created;
  std::optional<RobotModel> model_;
  Environment environment_;
  double physics_step_s_ = 0.0;
  Status fault_ = Status::ok;
  std::array<char, 512> fault_message_{};
  bool applied_recorded_ = false;
  ActuatorCommand applied_{};
  std::array<double, kMaxJoints> tau_cmd_nm_{};  // the last write's torques (0 outside torque mode)
  // Simulated backends of a model with actuators only (null otherwise: torques pass untouched).
  std::unique_ptr<ActuatorChain> chain_;
  std::array<double, kMaxJoints> rate_radps_{};   // the engine's joint rates before a step
  std::array<double, kMaxJoints> tau_step_nm_{};  // the chain's output for that step
};

}  // namespace zmpctl
