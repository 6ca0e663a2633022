#pragma once
/// @file ControlLaw: State + references → joint torques (CoP balance eq. (4)/(17), weight
/// shift eq. (26)+(38), joint PD, position control).
///
/// Lifecycle: configure(ctx, joints) once (throws ConfigError) → start(state, previous) at
/// each entry into a phase that uses the law (bumpless initialisation) → update per tick.
/// A law writes only the joints it is bound to and marks them `driven`.
#include <span>
#include <string_view>

#include "zmpctl/command.hpp"
#include "zmpctl/reference.hpp"
#include "zmpctl/setup.hpp"
#include "zmpctl/state.hpp"
#include "zmpctl/status.hpp"

namespace zmpctl {

class ControlLaw {
 public:
  virtual ~ControlLaw() = default;
  /// @p joints: the model joint indices this law drives, in the order the law documents
  /// (e.g. [RA, RH, LH, LA] for the weight-shift law). May throw ConfigError.
  virtual void configure(const SetupContext& ctx, std::span<const std::size_t> joints) = 0;
  /// Names of the reference channels the law reads, in the order update() receives them.
  /// The phase binds an interpolator to each; a channel without one reads its start value.
  virtual std::span<const std::string_view> reference_names() const noexcept = 0;
  /// Phase entry: latch the state (θ_d = θ, bumpless integrator so τ is continuous with
  /// @p previous, the torques applied on the last tick).
  virtual void start(const State& state, const JointTorques& previous) noexcept = 0;
  /// One tick: @p refs has one sample per reference_names() entry. No allocation, no throw.
  virtual Status update(const State& state, std::span<const RefSample> refs,
                        JointTorques& out) noexcept = 0;
};

}  // namespace zmpctl
