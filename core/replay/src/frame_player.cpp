#include "zmpctl/replay/frame_player.hpp"

namespace zmpctl::replay {

FramePlayer::FramePlayer(std::vector<SensorFrame> frames, std::string source)
    : frames_(std::move(frames)), source_(std::move(source)) {}

void FramePlayer::load(const RobotModel& model, const Environment& environment) {
  (void)environment;  // the floor the robot stood on: in the frames already
  links_.clear();
  cells_.clear();
  for (const Link& l : model.links()) links_.push_back({l.name, l.mass_kg, l.inertia_kgm2, l.com_m});
  for (const LoadCell& c : model.load_cells()) cells_.push_back({c.name, c.position_m});
}

void FramePlayer::reset(const InitialState& initial) {
  (void)initial;  // the recorded run started where it started
  next_ = 0;
  ended_ = false;
}

Status FramePlayer::read(SensorFrame& frame) noexcept {
  if (next_ >= frames_.size()) {
    ended_ = true;
    return Status::engine_error;
  }
  frame = frames_[next_];
  return Status::ok;
}

Status FramePlayer::write(const ActuatorCommand& command, const ContactRequest& contacts) noexcept {
  (void)command;  // logged by the runner (frames.csv tau_cmd)
  (void)contacts;
  return Status::ok;
}

Status FramePlayer::advance(double dt_s) noexcept {
  (void)dt_s;
  ++next_;
  return Status::ok;
}

BackendInfo FramePlayer::describe() const {
  BackendInfo info;
  info.name = "replay";
  info.engine = "recorded frames";
  info.engine_version = source_;
  info.links = links_;
  info.cells = cells_;
  summarise_mass(info);
  info.counters = {{"frames_recorded", frames_.size()}, {"frames_played", next_}};
  return info;
}

const char* FramePlayer::fault_message() const noexcept { return ended_ ? "the recorded frames end here" : ""; }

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
