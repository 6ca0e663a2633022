#pragma once
/// @file Continuous algebraic Riccati equation AᵀX + XA − XBR⁻¹BᵀX + Q = 0 by the matrix sign
/// function of the Hamiltonian H = [A, −BR⁻¹Bᵀ; −Q, −Aᵀ] (Newton iteration with determinant
/// scaling, Roberts 1971 / Byers 1987), and single-input pole placement (Ackermann).
#include <Eigen/Dense>

#include <complex>
#include <vector>

namespace zmpctl::analyze {

struct CareResult {
  Eigen::MatrixXd x;      ///< the stabilising solution (symmetric)
  Eigen::MatrixXd k;      ///< K = R⁻¹BᵀX: u = −K x
  double residual = 0.0;  ///< ‖AᵀX + XA − XBR⁻¹BᵀX + Q‖_F / max(1, ‖Q‖_F)
  int iterations = 0;
  bool ok = false;  ///< converged, residual small and A − BK Hurwitz
};

CareResult solve_care(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                      const Eigen::MatrixXd& r);

/// K (1 × n) with eig(A + B K) = @p poles for a single input b (n × 1); complex poles must come
/// in conjugate pairs. Throws std::invalid_argument if (A, b) is not controllable.
Eigen::RowVectorXd place_poles(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                               const std::vector<std::complex<double>>& poles);

/// Controllability matrix [B, AB, …, Aⁿ⁻¹B] and its numerical rank.
struct Controllability {
  int rank = 0;
  int states = 0;
  double sigma_min_over_max = 0.0;  ///< of the column-scaled controllability matrix
};
Controllability controllability(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

}  // namespace zmpctl::analyze
