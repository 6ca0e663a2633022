#pragma once
/// @file The whole sampled loop of one phase as the runner executes it: the linearised plant
/// (closed_loop.hpp, every joint the phase's contacts leave free) with the joints' actuators,
/// stepped at the physics step under the command held over the control period (zero-order hold,
/// exact discretisation by the matrix exponential), the sensors' delays as delay states, and the
/// laws' forward-Euler integrators at the control period.
///
/// Tick state ξ = [X; p; w; delay states], X = [x; lag states; actuator transport-delay registers]
/// at the physics-step level, p the torque applied in the last physics step (the load cells of
/// tick k see it), w the law integrators. ξ⁺ = Φ ξ + Γ u, u = K ξ (deviations from the operating
/// point; references are inputs and do not enter the stability of Φ + Γ K).
///
/// Delays are split into whole control ticks (a delay line of ticks) and whole physics steps
/// (the measurement sampled that many physics steps before the tick, inside the previous tick):
/// the finer discretisation, exact for delays that are multiples of the physics step.
#include <Eigen/Dense>

#include <complex>
#include <cstddef>
#include <vector>

#include "zmpctl/analyze/closed_loop.hpp"

namespace zmpctl::analyze {

/// A delay in whole control ticks plus whole physics steps (< substeps per tick).
struct DelaySplit {
  std::size_t ticks = 0, substeps = 0;
  std::size_t total_steps(std::size_t substeps_per_tick) const noexcept { return ticks * substeps_per_tick + substeps; }
};
/// @p delay_s rounded to the nearest physics step, then split.
DelaySplit split_delay(double delay_s, double physics_step_s, std::size_t substeps_per_tick);
DelaySplit split_steps(std::size_t steps, std::size_t substeps_per_tick);

/// The linear part of a joint's drive (zmpctl/model.hpp Actuator): the reflected inertia N²·J_r
/// and the viscous friction on the joint coordinate, the first-order torque lag as a state, the
/// transport delay in whole physics steps. Coulomb friction and stiction are left out (no
/// linearisation about rest), the D/A quantum and encoder quantum too.
struct JointDrive {
  double reflected_inertia_kgm2 = 0.0, viscous_nms_per_rad = 0.0, lag_s = 0.0;
  std::size_t delay_steps = 0;
};
std::vector<JointDrive> joint_drives(const RobotModel& model, double physics_step_s);

struct WholeLoopSpec {
  double physics_step_s = 1e-4;
  std::size_t substeps = 1;  ///< physics steps per control tick: control period = substeps · physics_step_s
  DelaySplit encoder_delay, cell_delay;
  std::vector<JointDrive> drives;  ///< per joint; empty: ideal torque sources
  double period_s() const noexcept { return physics_step_s * static_cast<double>(substeps); }
};

struct WholeLoop {
  Eigen::MatrixXd phi, gamma, k;
  std::vector<std::size_t> driven;
  double period_s = 0.0;
  Eigen::Index plant_states = 0;  ///< rows of X
  /// The loop cut where the laws read their (delayed) measurement: closed() = Φ_ol + B_ν C_ν.
  Eigen::MatrixXd phi_ol, nu_b, nu_c;
  Eigen::MatrixXd closed() const { return phi + gamma * k; }
};

/// @p mass_matrix_reduced: Nᵀ M N at the operating point (reflected inertia is added to it).
WholeLoop build_whole_loop(const LinearBlocks& b, const Eigen::MatrixXd& basis,
                           const Eigen::MatrixXd& mass_matrix_reduced, const std::vector<std::size_t>& driven,
                           const WholeLoopSpec& spec);

double spectral_radius(const Eigen::MatrixXd& m);

/// The smallest uniform delay of N control ticks (N real) added where the laws read the
/// measurement that puts a closed-loop root on the unit circle: with G(z) = C_ν (zI − Φ_ol)⁻¹ B_ν,
/// det(I − z^{−N} G(z)) = 0 at z = e^{iθ} needs an eigenvalue μ of G with |μ| = 1 and
/// N θ = arg μ (mod 2π). For delays too long for a delay line of states; fractions of a tick are
/// interpolated (exact in whole ticks).
struct DelayCrossing {
  bool found = false;
  double ticks = 0.0, theta = 0.0;  ///< N, and ωT at the crossing
};
DelayCrossing uniform_delay_crossing(const WholeLoop& w);

/// Loop broken at joint @p joint's actuator input, the other joints closed:
/// L(z) = −K_j (zI − Φ − Γ S_j K)⁻¹ Γ e_j (negative feedback: closed by v = K_j ξ).
std::complex<double> loop_transfer(const WholeLoop& w, std::size_t joint, std::complex<double> z);

/// Margins of the loop broken at one actuator, from L on the unit circle.
struct DiscreteMargins {
  std::size_t joint = 0;
  double gain_low = 0.0, gain_high = 0.0;  ///< stable for actuator gains in (gain_low, gain_high) (eigenvalues)
  bool high_unbounded = false;
  double phase_margin_deg = 0.0, crossover_radps = 0.0, delay_margin_s = 0.0;  ///< at the worst gain crossover
  bool has_crossover = false;
  std::vector<std::array<double, 2>> phase_crossovers;  ///< ω, gain margin factor 1/|L| there
};
DiscreteMargins discrete_margins(const WholeLoop& w, std::size_t joint);

}  // namespace zmpctl::analyze

namespace zmpctl::analyze {

/// Everything a whole loop is built from, so that the searches can rebuild it with another delay
/// or control period.
struct WholeLoopInputs {
  LinearBlocks blocks;
  Eigen::MatrixXd basis, mass_matrix_reduced;
  std::vector<std::size_t> driven;
  WholeLoopSpec spec;
  WholeLoop build(const WholeLoopSpec& s) const {
    return build_whole_loop(blocks, basis, mass_matrix_reduced, driven, s);
  }
  bool stable(const WholeLoopSpec& s) const { return spectral_radius(build(s).closed()) < 1.0; }
};

/// The smallest sensor delay added to both the encoders and the load cells, in whole physics
/// steps, that makes the loop unstable: doubling from one tick, then bisection over physics
/// steps (assumes one stability boundary in the delay, as for the loops here).
struct CriticalDelay {
  bool nominal_stable = false, found = false;
  std::size_t first_unstable_steps = 0, last_stable_steps = 0;  ///< added physics steps
};
CriticalDelay critical_delay(const WholeLoopInputs& in, std::size_t max_added_steps);

/// The largest control period (a whole number of physics steps; the sensor delay kept in ticks)
/// with a stable loop: doubling from the nominal period, then bisection.
struct LargestPeriod {
  bool nominal_stable = false, found = false;
  std::size_t last_stable_substeps = 0, first_unstable_substeps = 0;
};
LargestPeriod largest_stable_period(const WholeLoopInputs& in, std::size_t max_substeps);

}  // namespace zmpctl::analyze
