#pragma once
// The ODE physics backend (docs/model.md §5): a planar robot built from the engine-neutral
// RobotModel, stepped with dWorldStep, with unilateral sphere contacts at the load cells or
// welded feet.
#include <ode/ode.h>

#include <array>
#include <nlohmann/json_fwd.hpp>

#include "ode_drives.hpp"
#include "ode_params.hpp"
#include "zmpctl/backend.hpp"

namespace zmpctl::ode {

class OdeBackend final : public Backend {
 public:
  explicit OdeBackend(const nlohmann::json& params);
  ~OdeBackend() override;
  OdeBackend(const OdeBackend&) = delete;
  OdeBackend& operator=(const OdeBackend&) = delete;

 private:
  void do_load() override;
  void do_reset(const InitialState& initial) override;
  Status do_read(SensorFrame& frame) noexcept override;
  Status do_write(const ActuatorCommand& command, const ContactRequest& contacts) noexcept override;
  void do_apply_torques(const std::array<double, kMaxJoints>& tau_nm) noexcept override;
  Status do_step(double h_s) noexcept override;
  bool do_joint_rates(std::array<double, kMaxJoints>& rate_radps) const noexcept override;
  bool do_ground_truth(LinkPoses& poses) const noexcept override;
  BackendInfo do_describe() const override;

  void build_world();  // bodies and joints in the reference pose (hinge q = 0 there)
  void destroy_world() noexcept;
  void place(const InitialState& initial);  // move bodies to the initial posture, at rest
  void set_weld(std::size_t foot, bool on);
  // The helpers below call ODE and may throw EngineError (from ODE's handlers); the per-tick
  // entry points catch it.
  void step_once(double h);
  void project_planar();
  Status check_state() const;
  void update_cell_forces();
  Pose2 body_pose(std::size_t link) const;
  bool foot_welded(std::size_t link) const noexcept;

  OdeParams params_;
  std::size_t external_link_ = RobotModel::npos;
  double contact_erp_ = 0.0;  // soft_erp/soft_cfm of the contacts for physics_step_s
  double contact_cfm_ = 0.0;

  dWorldID world_ = nullptr;
  dJointGroupID contact_group_ = nullptr;
  dGeomID ground_ = nullptr;
  std::array<dBodyID, kMaxLinks> bodies_{};
  std::array<dJointID, kMaxLinks> planes_{};  // Plane2D on each root link (nullptr elsewhere)
  std::array<dJointID, kMaxJoints> hinges_{};
  std::array<dGeomID, kMaxCells> spheres_{};
  std::array<dJointID, kMaxFeet> welds_{};
  std::array<bool, kMaxFeet> welded_{};
  std::array<dJointFeedback, kMaxCells> contact_feedback_{};
  std::array<dJointFeedback, kMaxFeet> weld_feedback_{};
  std::array<bool, kMaxCells> in_contact_{};
  std::array<double, kMaxCells> cell_force_n_{};
  std::array<double, kMaxJoints> hinge_torque_nm_{};  // u = angle_sign·τ for the next step
  std::array<Vec2, kMaxLinks> initial_com_m_{};       // CoMs as placed by the last reset
  OdeDrives drives_;                                  // the actuated joints' mechanics

  double t_s_ = 0.0;
  std::uint64_t sequence_ = 0;
};

}  // namespace zmpctl::ode
