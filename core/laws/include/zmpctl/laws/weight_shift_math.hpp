#pragma once
// Kinematics and torque distribution of the double-support weight-shift law, paper Sec. III-B
// (eqs. (25), (33)–(38)), with the sign conventions and the "HIPW" choice of the null-space
// vector p of docs/model.md §2.2, §2.4 and §3.2. Header-only and dependency-free so that the
// unit test can include it directly.
//
// Joint order everywhere: θ = [θ_RA, θ_RH, θ_LH, θ_LA] (paper Sec. III-B-3). Ankles are
// inward-positive leg tilts, hips the interior angles of the ankle–hip quadrilateral; the
// generalised torques τ_i are conjugate to θ_i (virtual work Σ τ_i δθ_i).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace zmpctl::weight_shift {

using Vec4 = std::array<double, 4>;
enum : std::size_t { kRA = 0, kRH = 1, kLH = 2, kLA = 3 };

/// Lengths of the closed chain, all in m (docs/model.md §2.1).
struct Geometry {
  double half_body_m = 0.07;    ///< ℓ_B: half the hip-to-hip distance
  double leg_m = 0.20;          ///< L: ankle to hip of each leg
  double half_stance_m = 0.07;  ///< x_f: half the ankle-to-ankle distance
};

/// Gains of eq. (26) (printed as the "gains of (38)", docs/model.md §10.4).
struct Gains {
  double kd = 5.0;    ///< K_d, N·m·s/rad
  double kp = 10.0;   ///< K_p, N·m/rad
  double kf = 100.0;  ///< K_f, N·m per m·s (τ_f integrates a CoP error in m)
};

/// φ = (θ_RA − θ_LA)/2, eq. (25). Also φ' from θ'.
inline double sway_angle(const Vec4& theta) noexcept { return 0.5 * (theta[kRA] - theta[kLA]); }

/// J(θ) of eq. (33)–(36): θ' = J φ'. Depends only on the hip angles (docs/model.md §2.4).
/// Singular when J1 + J3 = 0 (both hips at 0 or π); the result is then not finite.
inline Vec4 jacobian(const Geometry& g, double theta_rh, double theta_lh) noexcept {
  const double j1 = 2.0 * g.half_body_m * std::sin(theta_lh);  // eq. (34)
  const double j2 = g.leg_m * std::sin(theta_lh + theta_rh);   // eq. (35)
  const double j3 = 2.0 * g.half_body_m * std::sin(theta_rh);  // eq. (36)
  const double k = 2.0 / (j1 + j3);                            // eq. (33)
  return {k * j1, k * (j1 - j2), k * (j2 - j3), -k * j3};
}
inline Vec4 jacobian(const Geometry& g, const Vec4& theta) noexcept { return jacobian(g, theta[kRH], theta[kLH]); }

inline double dot(const Vec4& a, const Vec4& b) noexcept {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

/// τ_φ = Jᵀ τ, eq. (37).
inline double generalised_force(const Vec4& jac, const Vec4& tau) noexcept { return dot(jac, tau); }

/// Paper-literal eq. (38) with p = 0: τ = (Jᵀ)* τ_φ, (Jᵀ)* = J/(JᵀJ) (Moore–Penrose).
/// JᵀJ ≥ J_RA² + J_LA² ≥ 2 because J_RA − J_LA = 2 (eq. (28)), so this never divides by 0.
inline Vec4 pseudo_inverse(const Vec4& jac, double tau_phi) noexcept {
  const double s = tau_phi / dot(jac, jac);
  return {s * jac[0], s * jac[1], s * jac[2], s * jac[3]};
}

/// Expected foot-load weights of HIPW (docs/model.md §3.2), from the CoP reference P_d (m):
/// w_R = clip((x_f − P_d)/(2x_f), w_min, 1), w_L = clip((x_f + P_d)/(2x_f), w_min, 1).
struct HipWeights {
  double right = 0.5;
  double left = 0.5;
};
inline HipWeights hip_weights(double half_stance_m, double cop_ref_m, double w_min) noexcept {
  const double two_xf = 2.0 * half_stance_m;
  return {std::clamp((half_stance_m - cop_ref_m) / two_xf, w_min, 1.0),
          std::clamp((half_stance_m + cop_ref_m) / two_xf, w_min, 1.0)};
}

/// HIPW, one particular solution of eq. (37) (i.e. eq. (38) with a chosen p):
/// τ_RA = τ_LA = 0, τ_RH = w_R J_RH τ_φ/D, τ_LH = w_L J_LH τ_φ/D, D = w_R J_RH² + w_L J_LH².
/// Falls back to the pseudo-inverse where D vanishes (both hip entries of J zero).
inline Vec4 hip_weighted(const Vec4& jac, double tau_phi, HipWeights w) noexcept {
  const double d = w.right * jac[kRH] * jac[kRH] + w.left * jac[kLH] * jac[kLH];
  if (!(d > 1e-9 * dot(jac, jac))) return pseudo_inverse(jac, tau_phi);
  return {0.0, w.right * jac[kRH] * tau_phi / d, w.left * jac[kLH] * tau_phi / d, 0.0};
}

}  // namespace zmpctl::weight_shift
