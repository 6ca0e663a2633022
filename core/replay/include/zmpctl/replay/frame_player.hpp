#pragma once
/// @file FramePlayer: a Backend that plays recorded sensor frames back, one per tick, and
/// keeps the commands it is given. With it the Runner runs the controller (estimator, phase
/// machine, laws, actuator limits) on real data without any simulator: `zmpctl replay --mode
/// controller`. It has no physics step (so the run logs t_robot/sequence/flags and
/// frames.csv like the robot) and is not paced. After the last frame read() reports
/// engine_error ("the recorded frames end here"), which ends the run.
#include <string>
#include <vector>

#include "zmpctl/backend.hpp"
#include "zmpctl/host/plugin_loader.hpp"

namespace zmpctl::replay {

class FramePlayer final : public Backend {
 public:
  FramePlayer(std::vector<SensorFrame> frames, std::string source);

  std::size_t frames_played() const noexcept { return next_; }

 private:
  // No physics step (the base's physics_step_s() stays 0): advance(dt) is one do_step(dt),
  // which moves to the next frame.
  void do_load() override;
  void do_reset(const InitialState& initial) override;
  Status do_read(SensorFrame& frame) noexcept override;
  Status do_write(const ActuatorCommand& command, const ContactRequest& contacts) noexcept override;
  Status do_step(double dt_s) noexcept override;
  BackendInfo do_describe() const override;

  std::vector<SensorFrame> frames_;
  std::string source_;
  std::size_t next_ = 0;
};

/// A FramePlayer as the Runner takes it (PluginPtr with a deleter that deletes it).
PluginPtr<Backend> make_frame_player(std::vector<SensorFrame> frames, std::string source);

}  // namespace zmpctl::replay
