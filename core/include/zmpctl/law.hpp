#pragma once
/// @file ControlLaw: State + references → joint torques (CoP balance eq. (4)/(17), weight
/// shift eq. (26)+(38), joint PD, position control).
///
/// Lifecycle: configure(ctx, joints) once (throws ConfigError) → start(state,
/// previous) at each entry into a phase that uses the law (bumpless initialisation) → update
/// per tick. The public methods are not virtual: they check the stage, the number of joints
/// and the control period once, then call the protected do_* a law implements. A law writes
/// only the joints it is bound to and marks them `driven`.
#include <array>
#include <span>
#include <string>
#include <string_view>

#include "zmpctl/command.hpp"
#include "zmpctl/reference.hpp"
#include "zmpctl/setup.hpp"
#include "zmpctl/state.hpp"
#include "zmpctl/status.hpp"

namespace zmpctl {

/// What a law declares about itself, checked by ControlLaw::configure.
struct LawTraits {
  const char* name = "";                           ///< plugin name, for messages
  std::size_t joint_count = 1;                     ///< exactly this many joints
  const char* joints_expected = "";                ///< e.g. "one model joint (the stance ankle)"
  const char* joints_hint = "";                    ///< how to fix a wrong joint list
  std::span<const std::string_view> references{};  ///< reference channels (static storage)
};

class ControlLaw {
 public:
  virtual ~ControlLaw() = default;
  ControlLaw(const ControlLaw&) = delete;
  ControlLaw& operator=(const ControlLaw&) = delete;

  /// @p joints: the model joint indices this law drives, in the order the law documents
  /// (e.g. [RA, RH, LH, LA] for the weight-shift law). Checks their number and range and the
  /// control period, keeps a copy of the setup, then calls do_configure. Throws ConfigError.
  /// May be called again (the law is then configured anew).
  void configure(const SetupContext& ctx, std::span<const std::size_t> joints) {
    stage_ = Stage::created;
    setup_.bind(ctx, traits_.name);
    check_joints(joints);
    n_joints_ = joints.size();
    for (std::size_t k = 0; k < n_joints_; ++k) joints_[k] = joints[k];
    do_configure();
    stage_ = Stage::configured;
  }
  /// Names of the reference channels the law reads, in the order update() receives them.
  /// The phase binds an interpolator to each; a channel without one reads its start value.
  std::span<const std::string_view> reference_names() const noexcept { return traits_.references; }
  /// Phase entry: latch the state (θ_d = θ, bumpless integrator so τ is continuous with
  /// @p previous, the torques applied on the last tick). Ignored before configure().
  void start(const State& state, const JointTorques& previous) noexcept {
    if (stage_ == Stage::created) return;
    do_start(state, previous);
    stage_ = Stage::started;
  }
  /// One tick: @p refs has one sample per reference_names() entry. No allocation, no throw.
  /// Status::not_configured before start().
  Status update(const State& state, std::span<const RefSample> refs, JointTorques& out) noexcept {
    if (stage_ != Stage::started) return Status::not_configured;
    return do_update(state, refs, out);
  }
  Stage stage() const noexcept { return stage_; }

 protected:
  explicit ControlLaw(const LawTraits& traits) noexcept : traits_(traits) {}

  /// The setup this law was configured with (a copy), and the joints it drives.
  const PluginSetup& setup() const noexcept { return setup_; }
  const RobotModel& model() const noexcept { return setup_.model(); }
  double dt_s() const noexcept { return setup_.control_period_s(); }
  std::span<const std::size_t> joints() const noexcept { return {joints_.data(), n_joints_}; }
  std::size_t joint() const noexcept { return joints_[0]; }

  /// Bind to the model: may assume setup() is bound, joints() has joint_count valid model
  /// indices and dt_s() > 0. Throws ConfigError.
  virtual void do_configure() = 0;
  /// Phase entry; may assume do_configure succeeded.
  virtual void do_start(const State& state, const JointTorques& previous) noexcept = 0;
  /// One tick; may assume do_start ran. @p refs: one sample per reference channel (or empty).
  virtual Status do_update(const State& state, std::span<const RefSample> refs, JointTorques& out) noexcept = 0;

 private:
  void check_joints(std::span<const std::size_t> joints) const;

  LawTraits traits_;
  PluginSetup setup_;
  std::array<std::size_t, kMaxJoints> joints_{};
  std::size_t n_joints_ = 0;
  Stage stage_ = Stage::created;
};

}  // namespace zmpctl
