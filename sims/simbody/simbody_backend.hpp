#pragma once
// The Simbody physics backend (docs/model.md §5): the planar robot of a RobotModel as a SimTK
// multibody tree (a Planar mobilizer on each root link, Pin mobilizers for the joints), compliant
// point contacts at the load cells or planar welds of the feet, advanced in lockstep by a SimTK
// integrator. Simbody's headers stay behind the Engine pimpl (only sims/simbody/*.cpp see them).
#include <array>
#include <memory>
#include <nlohmann/json_fwd.hpp>

#include "simbody_params.hpp"
#include "zmpctl/backend.hpp"

namespace zmpctl::simbody {

class Engine;  // the SimTK system, state and integrator (simbody_engine.hpp, C++17)

class SimbodyBackend final : public Backend {
 public:
  explicit SimbodyBackend(const nlohmann::json& params);
  ~SimbodyBackend() override;
  SimbodyBackend(const SimbodyBackend&) = delete;
  SimbodyBackend& operator=(const SimbodyBackend&) = delete;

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

  // A fresh engine in the reference pose, placed at @p initial (forward kinematics).
  void build_and_place(const InitialState& initial);

  SimbodyParams params_;
  std::size_t external_link_ = RobotModel::npos;
  std::unique_ptr<Engine> engine_;

  std::array<double, kMaxJoints> hinge_torque_nm_{};  // u = angle_sign·τ

  double t_s_ = 0.0;
  std::uint64_t sequence_ = 0;
};

}  // namespace zmpctl::simbody
