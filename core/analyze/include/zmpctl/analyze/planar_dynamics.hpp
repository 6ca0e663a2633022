#pragma once
/// @file Planar rigid-body dynamics of a RobotModel with held feet and locked joints, for the
/// linear analysis of `zmpctl analyze` (not for the per-tick path: it allocates).
///
/// Coordinates are the paper angles θ of every joint, the base link (a held foot) fixed at its
/// reference placement. Every other held foot is a 3-row constraint (its pose stays the
/// reference placement, docs/model.md §2.5 welded mode); a locked joint is a 1-row constraint.
/// At rest (θ' = 0) the constrained equations of motion are
///   M(θ) θ'' = Q_g(θ) + τ + Φᵀ λ,   Φ θ'' = 0,
/// with M the mass matrix (Σ m Jvᵀ Jv + I Jωᵀ Jω), Q_g the generalised gravity and external
/// force, Φ the constraint Jacobian and λ the constraint loads (for a held foot: the ground
/// wrench on it about the ground origin). Velocity-quadratic terms are dropped: they do not
/// contribute to a linearisation about rest.
#include <Eigen/Dense>

#include <cstddef>
#include <vector>

#include "zmpctl/environment.hpp"
#include "zmpctl/kinematics.hpp"
#include "zmpctl/model.hpp"

namespace zmpctl::analyze {

struct Contacts {
  std::size_t base_link = 0;               ///< held foot link that the kinematics start from
  std::vector<std::size_t> held_links;     ///< further held foot links
  std::vector<std::size_t> locked_joints;  ///< joints held at their angle in theta_lock
  Eigen::VectorXd theta_lock;              ///< angles of the locked joints (index = joint)
};

/// Result of one evaluation of the constrained dynamics at rest.
struct Accel {
  Eigen::VectorXd theta_ddot;        ///< θ''
  std::vector<double> cell_force_n;  ///< vertical load per cell (0 off the ground)
  bool ok = true;
};

class PlanarDynamics {
 public:
  PlanarDynamics(const RobotModel& model, const Environment& env, Contacts contacts);

  std::size_t joints() const noexcept { return n_; }
  const RobotModel& model() const noexcept { return model_; }
  const Contacts& contacts() const noexcept { return contacts_; }

  /// Link poses for θ, base at its reference placement.
  LinkPoses poses(const Eigen::VectorXd& theta) const;
  /// Constraint residual c(θ): held-foot poses minus reference, locked joints minus lock.
  Eigen::VectorXd constraint(const Eigen::VectorXd& theta) const;
  Eigen::MatrixXd constraint_jacobian(const Eigen::VectorXd& theta) const;
  std::size_t constraint_rows() const noexcept;

  Eigen::MatrixXd mass_matrix(const Eigen::VectorXd& theta) const;
  Eigen::VectorXd gravity_force(const Eigen::VectorXd& theta) const;
  /// Potential energy of gravity and the constant external force.
  double potential(const Eigen::VectorXd& theta) const;

  /// Constrained accelerations at rest and the load cells (held feet from their ground
  /// wrenches, split onto their two cells as a welded foot's are, weld_split.hpp).
  Accel accelerate(const Eigen::VectorXd& theta, const Eigen::VectorXd& tau) const;

  /// Move θ onto the constraint manifold (least change, Gauss–Newton). Returns the residual.
  double project(Eigen::VectorXd& theta) const;

 private:
  void link_jacobians(const Eigen::VectorXd& theta, std::vector<Eigen::MatrixXd>& jv,
                      std::vector<Eigen::RowVectorXd>& jw) const;
  const RobotModel& model_;
  Environment env_;
  Contacts contacts_;
  std::size_t n_ = 0;
  std::size_t ext_link_ = RobotModel::npos;
};

}  // namespace zmpctl::analyze
