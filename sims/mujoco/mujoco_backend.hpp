#pragma once
// The MuJoCo physics backend (docs/model.md §5): the planar robot of a RobotModel as MJCF generated in
// memory (mujoco_mjcf.hpp), soft sphere-plane contacts at the load cells or weld equalities of
// the feet, one mj_step per physics step. MuJoCo's errors longjmp back (mujoco_guard.hpp); its
// silent reset on divergence (mjWARN_BADQACC: time back to 0) is a run-time fault.
#include <array>
#include <nlohmann/json_fwd.hpp>

#include "mujoco_params.hpp"
#include "zmpctl/backend.hpp"

struct mjModel_;
struct mjData_;

namespace zmpctl::mujoco {

class MujocoBackend final : public Backend {
 public:
  explicit MujocoBackend(const nlohmann::json& params);
  ~MujocoBackend() override;
  MujocoBackend(const MujocoBackend&) = delete;
  MujocoBackend& operator=(const MujocoBackend&) = delete;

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

  void free_engine() noexcept;
  void compile();                           // model_ → m_ (throws)
  void place(const InitialState& initial);  // fresh d_ at rest in @p initial (throws)
  void set_weld(std::size_t foot, bool on) noexcept;
  Status step_once(double t_before_s) noexcept;
  void update_cell_forces() noexcept;
  Pose2 root_pose() const noexcept;

  MujocoParams params_;
  std::size_t external_link_ = RobotModel::npos;
  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;

  // Indices into the compiled model.
  std::array<int, kMaxLinks> body_{};
  std::array<int, kMaxJoints> qpos_adr_{};
  std::array<int, kMaxJoints> dof_adr_{};
  std::array<int, kMaxCells> cell_geom_{};
  std::array<int, kMaxFeet> weld_eq_{};
  int root_qpos_ = 0;  // slide x, slide y, hinge: qpos[root_qpos_ .. +2]
  int root_dof_ = 0;
  int root_hinge_joint_ = 0;
  int ground_geom_ = 0;
  std::array<int, 64> geom_cell_{};  // geom id -> cell index or -1 (sized at compile)

  std::array<double, kMaxJoints> hinge_torque_nm_{};
  std::array<double, kMaxCells> cell_force_n_{};
  std::array<bool, kMaxFeet> welded_{};
  std::array<BuiltLink, kMaxLinks> built_links_{};
  std::array<Vec2, kMaxCells> built_cells_{};

  double t_s_ = 0.0;
  std::uint64_t sequence_ = 0;
  unsigned long warnings_at_reset_ = 0;
};

}  // namespace zmpctl::mujoco
