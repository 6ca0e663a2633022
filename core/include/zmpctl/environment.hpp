#pragma once
/// @file Environment of a scenario: slope (as tilted gravity, docs/model.md §1.4), constant
/// external force, friction and contact mode.
#include <string>

#include "zmpctl/types/vec2.hpp"

namespace zmpctl {

enum class ContactMode {
  unilateral,  ///< real contact with friction: the foot can roll, slip or lift
  welded       ///< the foot is fixed to the ground while in contact (paper's assumption)
};

struct Environment {
  double slope_rad = 0.0;                    ///< ground slope α; positive slopes down toward −x
  double gravity_mps2 = 9.81;                ///< magnitude g
  Vec2 external_force_n;                     ///< constant force at the body CoM, ground frame (eq. (50)–(51) form)
  std::string external_force_link = "body";  ///< link the external force acts on
  double friction = 1.0;                     ///< Coulomb coefficient μ
  ContactMode contact = ContactMode::unilateral;

  /// g_vec = g·(−sin α, −cos α) in the slope (ground) frame, docs/model.md §0.
  Vec2 gravity_vector() const noexcept;
};

const char* to_string(ContactMode m) noexcept;

}  // namespace zmpctl
