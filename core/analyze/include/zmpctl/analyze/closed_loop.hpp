#pragma once
/// @file The closed loop of one phase — plant (planar_dynamics.hpp) in reduced coordinates,
/// the estimator's signals and the laws (law_models.hpp) — evaluated as nonlinear functions
/// and linearised about an equilibrium by central differences.
///
/// Plant state x = [z; v] (z the d coordinates of the constraint manifold's tangent at the
/// operating point, v = z'), input u = τ (one generalised torque per joint), output
/// y = [θ; θ'; cells]:  x' = A x + B u,  y = C x + D u.
/// Laws: state w (integrators), references r:  w' = Aw w + Bw y + Br r,  u = Cw w + Dw y + Dr r.
#include <Eigen/Dense>

#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "zmpctl/analyze/law_models.hpp"
#include "zmpctl/analyze/planar_dynamics.hpp"

namespace zmpctl::analyze {

struct LinearBlocks {
  Eigen::MatrixXd A, B, C, D;
  Eigen::MatrixXd Aw, Bw, Br, Cw, Dw, Dr;
};

/// A continuous (A, B_r) or discrete (Ad, Bd_r) closed loop with outputs.
struct ClosedLoopMatrices {
  Eigen::MatrixXd A, Br;
};

class ClosedLoop {
 public:
  /// @p theta_entry: the posture at phase entry (on the constraint manifold after projection);
  /// the laws latch θ_d / φ_d from it.
  ClosedLoop(PlanarDynamics dynamics, EstimatorModel estimator, std::vector<std::unique_ptr<LawModel>> laws,
             Eigen::VectorXd theta_entry);

  std::size_t dof() const noexcept { return static_cast<std::size_t>(basis_.cols()); }
  std::size_t law_states() const noexcept { return nw_; }
  std::size_t refs() const noexcept { return nr_; }
  const PlanarDynamics& dynamics() const noexcept { return dyn_; }
  const EstimatorModel& estimator() const noexcept { return est_; }
  std::vector<std::unique_ptr<LawModel>>& laws() noexcept { return laws_; }
  std::size_t law_state_offset(std::size_t law) const noexcept { return w_offset_[law]; }
  std::size_t law_ref_offset(std::size_t law) const noexcept { return r_offset_[law]; }

  /// Newton on [z'' = 0, w' = 0] for the references @p r; recentres the coordinates there.
  /// Returns false (with @p why) if it does not converge.
  bool solve_equilibrium(const Eigen::VectorXd& r, std::string& why);

  /// Operating point (after solve_equilibrium).
  const Eigen::VectorXd& theta() const noexcept { return theta0_; }
  const Eigen::VectorXd& w() const noexcept { return w0_; }
  const Eigen::VectorXd& r() const noexcept { return r0_; }
  const Eigen::MatrixXd& basis() const noexcept { return basis_; }
  /// Torques and measurement at the operating point.
  Eigen::VectorXd torque() const;
  Measurement measurement() const;

  LinearBlocks linearize() const;
  /// Joints some law drives (rows of u that can be non-zero).
  std::vector<std::size_t> driven() const;

  /// Nonlinear pieces (public for tests and the design code).
  Measurement measure(const Eigen::VectorXd& z, const Eigen::VectorXd& v, const Eigen::VectorXd* cells) const;
  Eigen::VectorXd law_output(const Eigen::VectorXd& w, const Eigen::VectorXd& r, const Measurement& y) const;
  Eigen::VectorXd law_rate(const Eigen::VectorXd& w, const Eigen::VectorXd& r, const Measurement& y) const;
  Eigen::VectorXd theta_at(const Eigen::VectorXd& z) const;

 private:
  void recentre(const Eigen::VectorXd& theta);
  PlanarDynamics dyn_;
  EstimatorModel est_;
  std::vector<std::unique_ptr<LawModel>> laws_;
  std::vector<std::size_t> w_offset_, r_offset_;
  std::size_t nw_ = 0, nr_ = 0;
  Eigen::VectorXd theta0_, w0_, r0_;
  Eigen::MatrixXd basis_;  // N: n × d, orthonormal, tangent at theta0_
};

/// Continuous closed loop from the blocks: state [x; w].
ClosedLoopMatrices continuous_closed_loop(const LinearBlocks& b);
/// The same with channel @p joint of u scaled by @p gain (loop-at-a-time gain margin).
Eigen::MatrixXd continuous_closed_loop_scaled(const LinearBlocks& b, std::size_t joint, double gain);
/// Discrete closed loop at the control period with the zero-order hold: state
/// [x; w; u_prev(driven)], the load cells read at tick k from the previous tick's torques.
ClosedLoopMatrices discrete_closed_loop(const LinearBlocks& b, double period_s, const std::vector<std::size_t>& driven);
/// ZOH discretisation of (A, B): Φ = e^{AT}, Γ = ∫ e^{As} ds B.
void zoh(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double period_s, Eigen::MatrixXd& phi,
         Eigen::MatrixXd& gamma);

/// Loop broken at joint @p joint's actuator: L(s) = −(c (sI − A)⁻¹ b + d) (negative feedback).
struct OpenLoop {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  Eigen::RowVectorXd c;
  double d = 0.0;
  std::complex<double> at(std::complex<double> s) const;
};
OpenLoop open_loop_at(const LinearBlocks& b, std::size_t joint);

std::vector<std::complex<double>> eigenvalues(const Eigen::MatrixXd& m);

}  // namespace zmpctl::analyze
