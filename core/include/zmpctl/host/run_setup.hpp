#pragma once
/// @file Building a run from a Scenario, the part of the Runner that happens before the first
/// tick: the plugins (backend loaded, estimator and phase machine configured), the checks
/// that the backend honours the environment and that the control period fits its physics
/// step, the initial posture, and the log schema (the columns of log.csv). Everything here
/// can be checked offline: nothing is bound, no hardware is touched (that is
/// Backend::activate, called when a run starts).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "zmpctl/backend.hpp"
#include "zmpctl/estimator.hpp"
#include "zmpctl/host/phase_machine.hpp"
#include "zmpctl/host/plugin_loader.hpp"
#include "zmpctl/host/scenario.hpp"

namespace zmpctl {

/// The columns of log.csv: t, phase, support, cop, cop_ref, phi, com_x, force_total, then
/// q.<joint>, qd.<joint>, tau.<joint> for every joint and f.<cell> for every load cell.
struct LogSchema {
  static constexpr std::size_t kT = 0, kPhase = 1, kSupport = 2, kCop = 3, kCopRef = 4, kPhi = 5, kComX = 6, kForce = 7,
                               kFirstJoint = 8;
  std::size_t joints = 0, cells = 0;

  explicit LogSchema(const RobotModel& model) : joints(model.joints().size()), cells(model.load_cells().size()) {}
  std::size_t q(std::size_t j) const noexcept { return kFirstJoint + j; }
  std::size_t qd(std::size_t j) const noexcept { return kFirstJoint + joints + j; }
  std::size_t tau(std::size_t j) const noexcept { return kFirstJoint + 2 * joints + j; }
  std::size_t force(std::size_t k) const noexcept { return kFirstJoint + 3 * joints + k; }
  /// Column names, in order.
  static std::vector<std::string> names(const RobotModel& model);
  /// Columns a backend with its own clock (realtime(): the robot) adds after names(), at these
  /// offsets: t_robot (the frame's own timestamp, s), sequence (its unwrapped sequence number),
  /// flags (SensorFrame::status: 1 stale, 2 fault, 4 simulated).
  static constexpr std::size_t kTRobot = 0, kSequence = 1, kFlags = 2;
  static std::vector<const char*> robot_columns() { return {"t_robot", "sequence", "flags"}; }
  /// frames.csv (backends without a physics step: the robot), every logged tick at full
  /// precision — the controller's input and output, what `zmpctl replay --mode controller`
  /// needs: tick, t_frame (the frame's own time), sequence, flags, theta.<joint>,
  /// theta_dot.<joint>, f.<cell> (the calibrated frame as read, before the estimator),
  /// mode_cmd and tau_cmd.<joint> (the controller's command after the actuator limits; mode as
  /// ActuatorMode: 0 disabled, 1 torque, 2 safe), mode and tau.<joint> (what the backend applied).
  static std::vector<std::string> frame_names(const RobotModel& model);
  struct FrameColumns {
    std::size_t joints = 0, cells = 0;
    static constexpr std::size_t kTick = 0, kT = 1, kSequence = 2, kFlags = 3, kFirstTheta = 4;
    std::size_t theta(std::size_t j) const noexcept { return kFirstTheta + j; }
    std::size_t theta_dot(std::size_t j) const noexcept { return kFirstTheta + joints + j; }
    std::size_t force(std::size_t k) const noexcept { return kFirstTheta + 2 * joints + k; }
    std::size_t mode_cmd() const noexcept { return kFirstTheta + 2 * joints + cells; }
    std::size_t tau_cmd(std::size_t j) const noexcept { return mode_cmd() + 1 + j; }
    std::size_t mode() const noexcept { return mode_cmd() + 1 + joints; }
    std::size_t tau(std::size_t j) const noexcept { return mode() + 1 + j; }
  };
  FrameColumns frame_columns() const noexcept { return {joints, cells}; }
  /// Labels of the support column (Support's values in order).
  static std::vector<std::string> support_labels();
};

/// Every environment key that differs from its default must be in the backend's `honoured`
/// list, and the contact mode one of its capabilities: a setting a backend cannot honour is
/// an error, never silently ignored.
void check_honoured(const Scenario& scenario, const BackendInfo& info, IssueList& issues);

/// Physics steps per control period: round(@p control_period_s / @p physics_step_s) when the
/// control period is an integer multiple (≥ 1) of a physics step > 0, otherwise 0.
std::size_t physics_substeps(double control_period_s, double physics_step_s) noexcept;

/// The joint angles and base link a run starts from: as written, or solved from the
/// environment ("balanced"). An unsolvable posture is an issue.
InitialState initial_posture(const Scenario& scenario, IssueList& issues);

/// The plugins of a run, created through the registry and configured.
struct RunPlugins {
  PluginPtr<Backend> backend;  ///< loaded (configured), not activated
  PluginPtr<StateEstimator> estimator;
  std::unique_ptr<PhaseMachine> phases;
  std::vector<PluginInfo> used;  ///< for summary.json
  std::size_t substeps = 1;      ///< physics steps per control period (simulators)
  double physics_step_s = 0.0;
};

/// Create and configure every plugin of @p scenario; issues (parameters, configure errors,
/// honoured keys, the control period against the physics step) are collected in @p issues.
/// A non-null @p backend is used (and loaded) instead of the scenario's: it has no physics step
/// (one step per tick) and honours whatever environment it is given.
RunPlugins build_plugins(const Scenario& scenario, const PluginRegistry& registry, IssueList& issues,
                         PluginPtr<Backend> backend = {});

}  // namespace zmpctl
