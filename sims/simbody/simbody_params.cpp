#include "simbody_params.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "zmpctl/plugin_params.hpp"

namespace zmpctl::simbody {

const char* const kParamsSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "title": "simbody backend parameters",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "physics_step_s": {
      "type": "number", "minimum": 1e-6, "maximum": 0.01, "default": 0.0001,
      "description": "lockstep period in s: each advance integrates exactly this long with the torques held; the fixed step, or the largest internal step with error_control; the control period must be a multiple of it"
    },
    "integrator": {
      "type": "string",
      "enum": ["rk2", "rk3", "rkmerson", "rkf", "semi_explicit_euler", "semi_explicit_euler2", "verlet", "explicit_euler", "cpodes"],
      "default": "rkmerson",
      "description": "SimTK integrator: RungeKutta2/3, RungeKuttaMerson (4th order), RungeKuttaFeldberg, SemiExplicitEuler (fixed step only), SemiExplicitEuler2, Verlet, ExplicitEuler (fixed step only), CPodes (BDF, implicit)"
    },
    "error_control": {
      "type": "boolean", "default": true,
      "description": "true: error-controlled internal steps (at most physics_step_s) to the given accuracy, ending exactly at each lockstep time; false: fixed steps of physics_step_s, no error test"
    },
    "accuracy": {
      "type": "number", "exclusiveMinimum": 0, "maximum": 0.1, "default": 1e-06,
      "description": "relative accuracy of the error control (SimTK Integrator::setAccuracy)"
    },
    "constraint_tolerance": {
      "type": "number", "exclusiveMinimum": 0, "maximum": 0.001, "default": 1e-09,
      "description": "tolerance on the weld constraint errors before Simbody projects (Integrator::setConstraintTolerance)"
    },
    "joint_friction_speed_radps": {
      "type": "number", "exclusiveMinimum": 0, "maximum": 1, "default": 0.001,
      "description": "drives (actuator blocks): rotor speed at the joint side in rad/s below which Coulomb friction and stiction are a linear ramp of slope stiction/speed; a joint loaded below its stiction creeps at this speed times load/stiction"
    },
    "contact": {
      "type": "object",
      "additionalProperties": false,
      "default": {},
      "description": "compliant point contact at each load cell (unilateral mode, released feet)",
      "properties": {
        "stiffness_n_per_m": {
          "type": "number", "exclusiveMinimum": 0, "default": 1000000.0,
          "description": "normal stiffness of one contact point in N/m (as the ODE backend)"
        },
        "damping_ns_per_m": {
          "type": "number", "minimum": 0, "default": 2000.0,
          "description": "normal damping of one contact point in N s/m (as the ODE backend)"
        },
        "sphere_radius_m": {
          "type": "number", "minimum": 0, "maximum": 0.05, "default": 0.002,
          "description": "radius of the contact sphere on each load cell in m (0: a point)"
        },
        "friction_stiffness_n_per_m": {
          "type": "number", "exclusiveMinimum": 0, "default": 1000000.0,
          "description": "tangential stick spring of one contact point in N/m (elasto-plastic Coulomb friction)"
        },
        "friction_damping_ns_per_m": {
          "type": "number", "minimum": 0, "default": 2000.0,
          "description": "tangential stick damper of one contact point in N s/m"
        }
      }
    }
  }
})json";

bool has_error_control(IntegratorKind k) noexcept {
  return k != IntegratorKind::semi_explicit_euler && k != IntegratorKind::explicit_euler;
}

const char* to_string(IntegratorKind k) noexcept {
  switch (k) {
    case IntegratorKind::rk2:
      return "rk2";
    case IntegratorKind::rk3:
      return "rk3";
    case IntegratorKind::rkmerson:
      return "rkmerson";
    case IntegratorKind::rkf:
      return "rkf";
    case IntegratorKind::semi_explicit_euler:
      return "semi_explicit_euler";
    case IntegratorKind::semi_explicit_euler2:
      return "semi_explicit_euler2";
    case IntegratorKind::verlet:
      return "verlet";
    case IntegratorKind::explicit_euler:
      return "explicit_euler";
    case IntegratorKind::cpodes:
      return "cpodes";
  }
  return "?";
}

namespace {

double positive(const nlohmann::json& j, const char* key, double fallback, const std::string& at) {
  const double v = params::number(j, key, fallback, at);
  if (!(v > 0.0)) params::bad(at + "/" + key, "bad value", "a finite number > 0", j.at(key));
  return v;
}

IntegratorKind integrator_from(const nlohmann::json& j) {
  static const IntegratorKind all[] = {IntegratorKind::rk2,
                                       IntegratorKind::rk3,
                                       IntegratorKind::rkmerson,
                                       IntegratorKind::rkf,
                                       IntegratorKind::semi_explicit_euler,
                                       IntegratorKind::semi_explicit_euler2,
                                       IntegratorKind::verlet,
                                       IntegratorKind::explicit_euler,
                                       IntegratorKind::cpodes};
  if (!j.is_string()) params::bad("/integrator", "bad value", "a string", j);
  for (const IntegratorKind k : all)
    if (j.get<std::string>() == to_string(k)) return k;
  params::bad("/integrator", "unknown integrator",
              "one of rk2, rk3, rkmerson, rkf, semi_explicit_euler, "
              "semi_explicit_euler2, verlet, explicit_euler, cpodes",
              j);
}

}  // namespace

SimbodyParams parse_params(const nlohmann::json& params) {
  SimbodyParams p;
  if (params.is_null()) return p;
  if (!params.is_object()) throw std::invalid_argument("simbody parameters: expected an object");
  p.physics_step_s = positive(params, "physics_step_s", p.physics_step_s, "");
  if (params.contains("integrator")) p.integrator = integrator_from(params.at("integrator"));
  p.error_control = params::boolean(params, "error_control", p.error_control, "");
  // A method without an error estimate cannot honour error_control: refuse instead of
  // silently running it with fixed steps.
  if (p.error_control && !has_error_control(p.integrator)) {
    if (params.contains("error_control"))
      throw ConfigError(ConfigIssue{"", "/error_control", "the integrator has no error control",
                                    "false with integrator \"" + std::string(to_string(p.integrator)) + "\"", "true",
                                    "set error_control to false or pick rkmerson, rk3, verlet ..."});
    p.error_control = false;  // the default of error_control does not apply to fixed-step methods
  }
  if (!p.error_control && p.integrator == IntegratorKind::cpodes)
    throw ConfigError(ConfigIssue{"", "/error_control", "cpodes has no fixed-step mode",
                                  "true with integrator \"cpodes\"", "false",
                                  "set error_control to true or pick a fixed-step method"});
  p.accuracy = positive(params, "accuracy", p.accuracy, "");
  p.constraint_tolerance = positive(params, "constraint_tolerance", p.constraint_tolerance, "");
  p.joint_friction_speed_radps = positive(params, "joint_friction_speed_radps", p.joint_friction_speed_radps, "");
  if (const auto it = params.find("contact"); it != params.end() && !it->is_null()) {
    if (!it->is_object()) params::bad("/contact", "bad value", "an object", *it);
    p.contact_stiffness_n_per_m = positive(*it, "stiffness_n_per_m", p.contact_stiffness_n_per_m, "/contact");
    p.contact_damping_ns_per_m = params::number(*it, "damping_ns_per_m", p.contact_damping_ns_per_m, "/contact");
    p.contact_sphere_radius_m = params::number(*it, "sphere_radius_m", p.contact_sphere_radius_m, "/contact");
    p.friction_stiffness_n_per_m =
        positive(*it, "friction_stiffness_n_per_m", p.friction_stiffness_n_per_m, "/contact");
    p.friction_damping_ns_per_m =
        params::number(*it, "friction_damping_ns_per_m", p.friction_damping_ns_per_m, "/contact");
  }
  return p;
}

}  // namespace zmpctl::simbody
