#pragma once
/// @file The balanced initial posture: at rest, every foot flat at its reference placement
/// and the static CoP at a target (0 = the ankle midpoint), computed from the environment so
/// that one scenario serves every slope (docs/model.md §3.3: start at φ = α, P = 0).
#include <array>
#include <span>

#include "zmpctl/environment.hpp"
#include "zmpctl/model.hpp"

namespace zmpctl {

/// Static CoP (ground frame x) of the robot in the given poses under gravity and the
/// constant external force: P = −[Σ r_i × m_i g + r_F × F]_z / R_y (docs/model.md §2.5).
double static_cop(const RobotModel& model, const Environment& env, std::span<const double> theta,
                  std::size_t base_link);

struct PostureResult {
  std::array<double, kMaxJoints> theta_rad{};
  double residual = 0.0;  ///< max |constraint error| at the solution
  bool converged = false;
};

/// Solve for joint angles near @p guess (least change, Gauss–Newton) such that every foot
/// other than the one on @p base_link lies flat at its reference placement and the static
/// CoP equals @p cop_m.
PostureResult balanced_posture(const RobotModel& model, const Environment& env, std::size_t base_link,
                               const std::array<double, kMaxJoints>& guess, double cop_m = 0.0);

}  // namespace zmpctl
