#include "zmpctl/replay/frame_player.hpp"

namespace zmpctl::replay {

FramePlayer::FramePlayer(std::vector<SensorFrame> frames, std::string source)
    : Backend({"replay", false}), frames_(std::move(frames)), source_(std::move(source)) {}

void FramePlayer::do_load() {
  // Nothing to build: the floor the robot stood on is in the frames already.
}

void FramePlayer::do_reset(const InitialState& initial) {
  (void)initial;  // the recorded run started where it started
  next_ = 0;
}

Status FramePlayer::do_read(SensorFrame& frame) noexcept {
  if (next_ >= frames_.size()) return latch_fault(Status::engine_error, "the recorded frames end here");
  frame = frames_[next_];
  return Status::ok;
}

Status FramePlayer::do_write(const ActuatorCommand& command, const ContactRequest& contacts) noexcept {
  (void)command;  // logged by the runner (frames.csv tau_cmd)
  (void)contacts;
  return Status::ok;
}

Status FramePlayer::do_step(double dt_s) noexcept {
  (void)dt_s;
  ++next_;
  return Status::ok;
}

BackendInfo FramePlayer::do_describe() const {
  BackendInfo info;
  info.name = "replay";
  info.engine = "recorded frames";
  info.engine_version = source_;
  if (stage() != BackendStage::created) {
    // The model as the robot file gives it: nothing else was built.
    for (const Link& l : model().links()) info.links.push_back({l.name, l.mass_kg, l.inertia_kgm2, l.com_m});
    for (const LoadCell& c : model().load_cells()) info.cells.push_back({c.name, c.position_m});
  }
  summarise_mass(info);
  info.counters = {{"frames_recorded", frames_.size()}, {"frames_played", next_}};
  return info;
}

namespace {
void destroy_player(void* p) { delete static_cast<FramePlayer*>(static_cast<Backend*>(p)); }
}  // namespace

PluginPtr<Backend> make_frame_player(std::vector<SensorFrame> frames, std::string source) {
  PluginDeleter deleter;
  deleter.destroy = &destroy_player;
  auto* player = new FramePlayer(std::move(frames), std::move(source));
  return PluginPtr<Backend>(player, std::move(deleter));
}

}  // namespace zmpctl::replay
