#pragma once
// Parameters of the MuJoCo backend (the "backends.mujoco" block of a scenario) and their JSON
// Schema. physics_step_s means what it means for the other engines; MuJoCo's contacts are
// soft constraints described by a time constant and a damping ratio (solref) and an impedance
// (solimp), not by a stiffness in N/m (README: what the keys mean).
#include <nlohmann/json_fwd.hpp>

namespace zmpctl::mujoco {

/// mjOption.integrator of MuJoCo 2.2.
enum class IntegratorKind {
  euler,    ///< mjINT_EULER: semi-implicit Euler (implicit in the joint damping only)
  rk4,      ///< mjINT_RK4: 4th-order Runge-Kutta
  implicit  ///< mjINT_IMPLICIT: implicit in velocity (2.2)
};
const char* to_string(IntegratorKind k) noexcept;

/// A soft constraint as MuJoCo describes it (solref = [time constant, damping ratio],
/// solimp = [d0, d_width, width, midpoint 0.5, power 2]).
struct SoftConstraint {
  double time_constant_s = 5e-4;    ///< mass-spring-damper time constant; MuJoCo needs >= 2 steps
  double damping_ratio = 1.0;       ///< 1 = critical damping
  double impedance_min = 0.99;      ///< d0: impedance at zero penetration (0..1, 1 = rigid)
  double impedance_max = 0.999;     ///< d_width: impedance at penetration >= width
  double impedance_width_m = 1e-3;  ///< penetration over which the impedance goes d0 -> d_width
};

/// Plain parameters, defaults applied.
struct MujocoParams {
  double physics_step_s = 1e-4;  ///< mjOption.timestep (docs/model.md §5: <= 0.1 ms)
  IntegratorKind integrator = IntegratorKind::euler;
  /// Ground contact of each load cell's sphere (unilateral mode, released feet).
  SoftConstraint contact;
  double contact_sphere_radius_m = 0.002;  ///< sphere on each load cell, touching y = 0 there
  /// The weld equality of a foot (welded mode): stiffer than a contact by default.
  SoftConstraint weld{2e-4, 1.0, 0.999, 0.9999, 1e-3};
  int solver_iterations = 100;      ///< mjOption.iterations
  double solver_tolerance = 1e-10;  ///< mjOption.tolerance
  double impratio = 1.0;            ///< mjOption.impratio (friction-to-normal impedance ratio)
  bool elliptic_cone = false;       ///< mjOption.cone: false = pyramidal (MuJoCo's default)
};

/// Parse @p params (already schema-checked by the host); throws ConfigError for values the
/// schema cannot express (a time constant below two physics steps).
MujocoParams parse_params(const nlohmann::json& params);

/// Capabilities (descriptor and describe() read this one constant).
inline constexpr const char* kCapabilities =
    R"(["unilateral", "welded", "ground_truth", "external_force", "slope", "actuators"])";

/// Draft-07 JSON Schema of the parameters (additionalProperties false at every level).
extern const char* const kParamsSchema;

}  // namespace zmpctl::mujoco
