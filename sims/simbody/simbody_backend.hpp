#pragma once
// The Simbody physics backend (docs/model.md §5): the planar robot of a RobotModel as a SimTK
// multibody tree (a Planar mobilizer on each root link, Pin mobilizers for the joints), compliant
// point contacts at the load cells or planar welds of the feet, advanced in lockstep by a SimTK
// integrator. Simbody's headers stay behind the Engine pimpl (only sims/simbody/*.cpp see them).
#include <array>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>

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

  void load(const RobotModel& model, const Environment& environment) override;
  void reset(const InitialState& initial) override;
  Status read(SensorFrame& frame) noexcept override;
  Status write(const ActuatorCommand& command, const ContactRequest& contacts) noexcept override;
  Status advance(double dt_s) noexcept override;
  double physics_step_s() const noexcept override { return params_.physics_step_s; }
  bool ground_truth(LinkPoses& poses) const noexcept override;
  BackendInfo describe() const override;
  const char* fault_message() const noexcept override { return fault_message_.data(); }

 private:
  // A fresh engine in the reference pose, placed at @p initial (forward kinematics).
  void build_and_place(const InitialState& initial);
  void latch(Status s, const char* message) noexcept;

  SimbodyParams params_;
  std::optional<RobotModel> model_;
  Environment environment_;
  std::size_t external_link_ = RobotModel::npos;
  std::unique_ptr<Engine> engine_;

  std::array<double, kMaxJoints> hinge_torque_nm_{};  // u = angle_sign·τ

  double t_s_ = 0.0;
  std::uint64_t sequence_ = 0;
  bool ready_ = false;
  Status fault_ = Status::ok;
  std::array<char, 256> fault_message_{};
};

}  // namespace zmpctl::simbody
