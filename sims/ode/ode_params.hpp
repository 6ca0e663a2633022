#pragma once
// Parameters of the ODE backend (the "backends.ode" block of a scenario) and their JSON Schema.
#include <nlohmann/json_fwd.hpp>

namespace zmpctl::ode {

/// Plain parameters, defaults applied (the host validates against kParamsSchema and fills its
/// defaults, nested ones included, before the backend is created).
struct OdeParams {
  double physics_step_s = 1e-4;  ///< fixed dWorldStep size; docs/model.md §5 asks for ≤ 0.1 ms
  double erp = 0.2;              ///< global joint error reduction (hinges, welds, plane)
  double cfm = 1e-10;            ///< global constraint force mixing (ODE's double default)
  /// Ground contact at each load cell as a spring-damper normal constraint (turned into
  /// ODE's soft_erp / soft_cfm for the step, so it does not depend on physics_step_s).
  double contact_stiffness_n_per_m = 1e6;
  double contact_damping_ns_per_m = 2e3;
  double contact_sphere_radius_m = 0.002;  ///< sphere on each load cell, touching y = 0 there
};

/// Parse @p params (already schema-checked by the host); throws std::invalid_argument for
/// values the schema cannot express (kept in step with kParamsSchema).
OdeParams parse_params(const nlohmann::json& params);

/// Draft-07 JSON Schema of the parameters (additionalProperties false at every level).
extern const char* const kParamsSchema;
/// The backend's capabilities, for its descriptor and its describe() alike.
inline constexpr const char* kCapabilities =
    R"(["unilateral", "welded", "ground_truth", "external_force", "slope", "actuators"])";

}  // namespace zmpctl::ode
