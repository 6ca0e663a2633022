#pragma once
/// @file Named signals of the State, resolved once at set-up so that guards and references
/// read them per tick without strings: "cop", "cop_valid", "phi", "phi_dot", "com_x",
/// "com_y", "force_total", "theta.<joint>", "theta_dot.<joint>", "cell.<cell>",
/// "foot.<foot>.force", "foot.<foot>.cop", "foot.<foot>.height", "foot.<foot>.loaded".
#include <cstdint>
#include <string>
#include <vector>

#include "zmpctl/model.hpp"
#include "zmpctl/state.hpp"

namespace zmpctl {

class SignalRef {
 public:
  enum class Kind : std::uint8_t {
    cop,
    cop_valid,
    cop_static,
    phi,
    phi_dot,
    com_x,
    com_y,
    force_total,
    theta,
    theta_dot,
    cell,
    foot_force,
    foot_cop,
    foot_height,
    foot_loaded
  };
  SignalRef() = default;
  SignalRef(Kind kind, std::size_t index) : kind_(kind), index_(index) {}

  /// Resolve @p name against @p model; returns false (and leaves *this unchanged) if unknown.
  static bool resolve(const std::string& name, const RobotModel& model, SignalRef& out);
  Kind kind() const noexcept { return kind_; }
  /// Every signal name valid for @p model (for error hints).
  static std::vector<std::string> all_names(const RobotModel& model);

  double read(const State& s) const noexcept {
    switch (kind_) {
      case Kind::cop:
        return s.cop_m;
      case Kind::cop_valid:
        return s.cop_valid ? 1.0 : 0.0;
      case Kind::cop_static:
        return s.cop_static_m;
      case Kind::phi:
        return s.phi_rad;
      case Kind::phi_dot:
        return s.phi_dot_radps;
      case Kind::com_x:
        return s.com_x_m;
      case Kind::com_y:
        return s.com_y_m;
      case Kind::force_total:
        return s.force_total_n;
      case Kind::theta:
        return s.theta_rad[index_];
      case Kind::theta_dot:
        return s.theta_dot_radps[index_];
      case Kind::cell:
        return s.cell_force_n[index_];
      case Kind::foot_force:
        return s.feet[index_].force_n;
      case Kind::foot_cop:
        return s.feet[index_].cop_m;
      case Kind::foot_height:
        return s.feet[index_].height_m;
      case Kind::foot_loaded:
        return s.feet[index_].loaded ? 1.0 : 0.0;
    }
    return 0.0;
  }

 private:
  Kind kind_ = Kind::cop;
  std::size_t index_ = 0;
};

}  // namespace zmpctl
