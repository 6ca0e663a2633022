#pragma once
// Closed-loop algebra of the ankle law (4) on the linearised single-link plant (1), paper
// Sec. II, re-derived in docs/model.md §1.3. Header-only and dependency-free so that the
// unit test can include it directly.
//
// Linearisation about the equilibrium (13), x = Δθ, z = Δτ_f:
//   I x'' = (AL − K_p) x − K_d x' + K_f z,    z' = (−K_d x' − K_p x + K_f z)/ℓ     (9), (12)
// gives the characteristic polynomial
//   I ℓ s³ + (K_d ℓ − I K_f) s² + (K_p − A L) ℓ s + K_f A L,
// which is Hurwitz exactly when (5)–(7) hold.
#include <array>

namespace zmpctl::cop_balance {

struct Gains {
  double kd = 30.0;   ///< K_d, N·m·s/rad
  double kp = 500.0;  ///< K_p, N·m/rad
  double kf = 1.0;    ///< K_f, N·m per N·s
};

struct Plant {
  double inertia_kgm2 = 0.0;   ///< I, about the ankle
  double al_nm = 0.0;          ///< A·L, the gravity (+ external force) stiffness, N·m/rad
  double half_length_m = 0.0;  ///< ℓ, ankle to toe/heel contact
};

/// Coefficients {a3, a2, a1, a0} of a3 s³ + a2 s² + a1 s + a0 (docs/model.md §1.3).
inline std::array<double, 4> characteristic_polynomial(const Gains& g, const Plant& p) noexcept {
  const double i = p.inertia_kgm2, l = p.half_length_m, al = p.al_nm;
  return {i * l, g.kd * l - i * g.kf, (g.kp - al) * l, g.kf * al};
}

/// The conditions of Theorem 1.
struct Conditions {
  bool eq5 = false;  ///< K_p > A L > 0
  bool eq6 = false;  ///< (ℓ/I) K_d > K_f > 0
  bool eq7 = false;  ///< (K_d ℓ − K_f I) K_p > K_d ℓ A L
  bool all() const noexcept { return eq5 && eq6 && eq7; }
};

inline Conditions stability_conditions(const Gains& g, const Plant& p) noexcept {
  const double i = p.inertia_kgm2, l = p.half_length_m, al = p.al_nm;
  Conditions c;
  c.eq5 = g.kp > al && al > 0.0;                           // eq. (5)
  c.eq6 = i > 0.0 && (l / i) * g.kd > g.kf && g.kf > 0.0;  // eq. (6)
  c.eq7 = (g.kd * l - g.kf * i) * g.kp > g.kd * l * al;    // eq. (7)
  return c;
}

/// Generic Routh–Hurwitz test of a cubic a3 s³ + a2 s² + a1 s + a0 (a3 > 0): all
/// coefficients positive and a2·a1 > a3·a0. Equivalent to (5)–(7) for the polynomial above.
inline bool cubic_is_hurwitz(const std::array<double, 4>& a) noexcept {
  return a[0] > 0.0 && a[1] > 0.0 && a[2] > 0.0 && a[3] > 0.0 && a[1] * a[2] > a[0] * a[3];
}

/// First-order estimate of the slow closed-loop pole, −K_f A L / ((K_p − A L) ℓ), 1/s
/// (docs/model.md §1.3; the reason the law is slow, paper Sec. V-C).
inline double slow_pole_estimate(const Gains& g, const Plant& p) noexcept {
  return -g.kf * p.al_nm / ((g.kp - p.al_nm) * p.half_length_m);
}

}  // namespace zmpctl::cop_balance
