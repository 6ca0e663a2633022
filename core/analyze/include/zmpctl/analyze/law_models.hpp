#pragma once
/// @file Continuous-time models of the law plugins' control equations and of the estimator's
/// signals, for the linear analysis. Each model restates its plugin's update() exactly
/// (plugins/law_*/): the output is computed from the state before the integrator step, and
/// the integrators are the plugins' forward-Euler sums, here as their rates.
#include <Eigen/Dense>

#include <memory>
#include <string>
#include <vector>

#include "zmpctl/model.hpp"

namespace zmpctl::analyze {

/// What the laws read: θ, θ', the load cells, and the estimator's derived signals.
struct Measurement {
  Eigen::VectorXd theta, theta_dot, cells;
  double phi = 0.0, phi_dot = 0.0, cop = 0.0, force_total = 0.0;
  std::vector<double> foot_force;
};

/// The estimator's formulas (cop_estimator): CoP eq. (14)/(18) from the cells' reference x,
/// φ = (Σθ_plus − Σθ_minus)/(n_plus + n_minus) eq. (25), per-foot forces.
struct EstimatorModel {
  std::vector<std::size_t> plus, minus;
  std::vector<double> cell_x;
  std::vector<std::size_t> cell_foot;  ///< foot of each cell (npos: none)
  std::size_t feet = 0;
  double velocity_filter_hz = 0.0;  ///< not modelled when > 0 (reported)
  void derive(Measurement& m) const;
};

/// One law: n states w, n refs r; output() adds its torques, rate() gives w'.
class LawModel {
 public:
  virtual ~LawModel() = default;
  virtual std::size_t states() const = 0;
  virtual std::size_t refs() const { return 0; }
  /// Torques (generalised, conjugate to θ) added into @p tau. Reads θ, θ', φ, φ' only.
  virtual void output(const double* w, const double* r, const Measurement& y, Eigen::VectorXd& tau) const = 0;
  /// Integrator rates. May read every signal (cells, CoP).
  virtual void rate(const double* w, const double* r, const Measurement& y, double* w_rate) const = 0;
  /// Latch the phase-entry values (θ_d, φ_d) from the measurement at entry.
  virtual void latch(const Measurement& entry) = 0;
  /// Gains by name ("kp", "kd", "kf"); unknown names are ignored by set_gain.
  virtual double gain(const std::string& name) const = 0;
  virtual void set_gain(const std::string& name, double value) = 0;
  /// Joints it drives.
  virtual std::vector<std::size_t> joints() const = 0;
};

/// cop_balance, eq. (4), (8): τ = −K_d θ' + K_p(θ_d − θ) + K_f τ_f, τ_f' = F_H − F_T.
struct CopBalanceParams {
  std::size_t joint = 0, toe = 0, heel = 0;
  double kd = 30.0, kp = 500.0, kf = 1.0;
};
std::unique_ptr<LawModel> make_cop_balance(const CopBalanceParams& p);

/// cop_weight_shift, eq. (26) with the Jacobian (33)–(36) and the distribution (38)/HIPW:
/// τ_φ = −K_d φ' + K_p(φ_d − φ) + K_f τ_f, τ_f' = P_d − P, Jᵀτ = τ_φ.
struct WeightShiftParams {
  std::array<std::size_t, 4> joints{};  ///< [RA, RH, LH, LA] (paper order)
  double half_body_m = 0.07, leg_m = 0.2, half_stance_m = 0.07;
  double kd = 5.0, kp = 10.0, kf = 100.0;
  bool hip_weighted = true;
  double w_min = 0.02;
};
std::unique_ptr<LawModel> make_weight_shift(const WeightShiftParams& p);

/// joint_pd / joint_position about a constant reference (θ_ref = θ at entry):
/// τ = K_p(θ_ref − θ) − K_d θ'.
struct JointPdParams {
  std::size_t joint = 0;
  double kp = 0.0, kd = 0.0;
};
std::unique_ptr<LawModel> make_joint_pd(const JointPdParams& p);

/// landed_load (the stance ankle in the HOLD after touchdown): τ = −K_d θ' + K_p(θ_0 − θ) + τ_I,
/// τ_I' = −s K_i (F_L − F_d), F_L the landed foot's load (the clamp ±e_max is inactive at rest).
struct LandedLoadParams {
  std::size_t joint = 0, landed_foot = 1;
  double side = 1.0;  ///< s: +1 if the landed foot lies on the T side of the stance foot
  double kd = 30.0, kp = 500.0, ki = 1.0, target_n = 2.0;
};
std::unique_ptr<LawModel> make_landed_load(const LandedLoadParams& p);

}  // namespace zmpctl::analyze
