#pragma once
/// @file State: the estimator's output, consumed by guards and laws. Frames and signs of
/// docs/model.md §0: CoP and CoM x from the ankle midpoint (or the single ankle),
/// positive toward the left foot; φ the sway angle of eq. (20)/(25).
#include <array>
#include <cstdint>

#include "zmpctl/types/limits.hpp"

namespace zmpctl {

enum class Support : std::uint8_t { none, double_support, left, right, single };
const char* to_string(Support s) noexcept;

struct FootState {
  double force_n = 0.0;   ///< total vertical force on the foot's cells
  double cop_m = 0.0;     ///< the foot's own CoP (x, ground frame); 0 when unloaded
  bool loaded = false;    ///< contact with hysteresis
  double height_m = 0.0;  ///< sole height above the ground, from kinematics
};

struct State {
  double t_s = 0.0;
  std::array<double, kMaxJoints> theta_rad{};        ///< θ_i
  std::array<double, kMaxJoints> theta_dot_radps{};  ///< filtered θ'_i
  std::array<double, kMaxCells> cell_force_n{};      ///< as measured
  double force_total_n = 0.0;                        ///< F_all, eq. (19)
  double cop_m = 0.0;                                ///< P_CoP, eq. (14)/(18); held at its last value with no load
  bool cop_valid = false;
  double phi_rad = 0.0;  ///< sway angle φ, eq. (25)
  double phi_dot_radps = 0.0;
  double com_x_m = 0.0;  ///< CoM x from kinematics (estimate, from encoders)
  double com_y_m = 0.0;
  double cop_static_m = 0.0;  ///< the CoP of the robot at rest: CoM projected along gravity onto the ground (y = 0)
  std::array<FootState, kMaxFeet> feet{};
  Support support = Support::none;
};

}  // namespace zmpctl
