#pragma once
// Parameters of the Simbody backend (the "backends.simbody" block of a scenario) and their JSON
// Schema. Keys that mean the same as the ODE backend's have the same names (physics_step_s,
// contact.stiffness_n_per_m, contact.damping_ns_per_m, contact.sphere_radius_m).
#include <nlohmann/json_fwd.hpp>

#include <string>

namespace zmpctl::simbody {

/// Which SimTK integrator advances the system (simmath/*Integrator.h).
enum class IntegratorKind {
  rk2,                   ///< RungeKutta2Integrator (2nd order, error-controlled)
  rk3,                   ///< RungeKutta3Integrator (3rd order, error-controlled)
  rkmerson,              ///< RungeKuttaMersonIntegrator (4th order, 5 stages, error-controlled)
  rkf,                   ///< RungeKuttaFeldbergIntegrator (4/5th order, error-controlled)
  semi_explicit_euler,   ///< SemiExplicitEulerIntegrator (1st order, fixed step only)
  semi_explicit_euler2,  ///< SemiExplicitEuler2Integrator (1st order with a 2nd-order error estimate)
  verlet,                ///< VerletIntegrator (2nd order, error-controlled)
  explicit_euler,        ///< ExplicitEulerIntegrator (1st order, fixed step only)
  cpodes                 ///< CPodesIntegrator, BDF (implicit, variable order, error-controlled)
};

/// True for the integrators that can control their error (error_control may be set).
bool has_error_control(IntegratorKind k) noexcept;
const char* to_string(IntegratorKind k) noexcept;

/// Plain parameters, defaults applied.
struct SimbodyParams {
  /// Lockstep period: advance(dt) integrates exactly dt; with fixed steps this is the step size,
  /// with error control the largest internal step (docs/model.md §5: ≤ 0.1 ms).
  double physics_step_s = 1e-4;
  IntegratorKind integrator = IntegratorKind::rkmerson;
  /// false: fixed steps of physics_step_s (no error test); true: error-controlled internal steps
  /// (at most physics_step_s) to the requested accuracy, still ending exactly at t + dt.
  bool error_control = true;
  double accuracy = 1e-6;              ///< relative accuracy of the error control
  double constraint_tolerance = 1e-9;  ///< weld position/velocity errors (projection threshold)
  /// Compliant point contact at each load cell: linear spring-damper normal, elasto-plastic
  /// (stick anchor) Coulomb friction along x.
  double contact_stiffness_n_per_m = 1e6;
  double contact_damping_ns_per_m = 2e3;
  double contact_sphere_radius_m = 0.002;
  double friction_stiffness_n_per_m = 1e6;  ///< tangential stick spring
  double friction_damping_ns_per_m = 2e3;   ///< tangential stick damper
  /// Drives (actuator blocks): below this rotor speed (joint side) Coulomb friction and stiction
  /// are a linear ramp of slope τ_s/ω_ε, so a joint loaded below τ_s creeps at ω_ε·τ/τ_s
  /// (simbody_drives.hpp). Smaller: less creep, stiffer equations (smaller error-controlled steps).
  double joint_friction_speed_radps = 1e-3;
};

/// Parse @p params (already schema-checked by the host); throws std::invalid_argument for
/// combinations the schema cannot express.
SimbodyParams parse_params(const nlohmann::json& params);

/// Draft-07 JSON Schema of the parameters (additionalProperties false at every level).
extern const char* const kParamsSchema;
/// The backend's capabilities, for its descriptor and its describe() alike.
inline constexpr const char* kCapabilities =
    R"(["unilateral", "welded", "ground_truth", "external_force", "slope", "engine_allocates", "actuators"])";

}  // namespace zmpctl::simbody
