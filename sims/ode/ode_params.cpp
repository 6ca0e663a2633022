#include "ode_params.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace zmpctl::ode {

const char* const kParamsSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "title": "ode backend parameters",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "physics_step_s": {
      "type": "number", "minimum": 1e-6, "maximum": 0.01, "default": 0.0001,
      "description": "fixed dWorldStep size in s; the control period must be a multiple of it"
    },
    "erp": {
      "type": "number", "exclusiveMinimum": 0, "maximum": 1, "default": 0.2,
      "description": "global error reduction parameter of the joints (hinges, welds)"
    },
    "cfm": {
      "type": "number", "minimum": 0, "maximum": 0.001, "default": 1e-10,
      "description": "global constraint force mixing of the joints"
    },
    "contact": {
      "type": "object",
      "additionalProperties": false,
      "default": {},
      "description": "ground contact at each load cell (unilateral mode, released feet)",
      "properties": {
        "stiffness_n_per_m": {
          "type": "number", "exclusiveMinimum": 0, "default": 1000000.0,
          "description": "normal stiffness of one contact point in N/m"
        },
        "damping_ns_per_m": {
          "type": "number", "minimum": 0, "default": 2000.0,
          "description": "normal damping of one contact point in N s/m"
        },
        "sphere_radius_m": {
          "type": "number", "exclusiveMinimum": 0, "maximum": 0.05, "default": 0.002,
          "description": "radius of the contact sphere on each load cell in m"
        }
      }
    }
  }
})json";

namespace {

double number_or(const nlohmann::json& obj, const char* key, double fallback, bool strictly_positive,
                 const std::string& where) {
  const auto it = obj.find(key);
  if (it == obj.end()) return fallback;
  if (!it->is_number()) throw std::invalid_argument(where + key + ": expected a number");
  const double v = it->get<double>();
  if (!std::isfinite(v) || v < 0.0 || (strictly_positive && v == 0.0))
    throw std::invalid_argument(where + key + ": expected a finite number " + (strictly_positive ? "> 0" : ">= 0") +
                                ", found " + it->dump());
  return v;
}

}  // namespace

OdeParams parse_params(const nlohmann::json& params) {
  OdeParams p;
  if (params.is_null()) return p;
  if (!params.is_object()) throw std::invalid_argument("ode parameters: expected an object");
  p.physics_step_s = number_or(params, "physics_step_s", p.physics_step_s, true, "/");
  p.erp = number_or(params, "erp", p.erp, true, "/");
  p.cfm = number_or(params, "cfm", p.cfm, false, "/");
  if (p.erp > 1.0) throw std::invalid_argument("/erp: expected a number in (0, 1]");
  if (const auto it = params.find("contact"); it != params.end() && !it->is_null()) {
    if (!it->is_object()) throw std::invalid_argument("/contact: expected an object");
    p.contact_stiffness_n_per_m = number_or(*it, "stiffness_n_per_m", p.contact_stiffness_n_per_m, true, "/contact/");
    p.contact_damping_ns_per_m = number_or(*it, "damping_ns_per_m", p.contact_damping_ns_per_m, false, "/contact/");
    p.contact_sphere_radius_m = number_or(*it, "sphere_radius_m", p.contact_sphere_radius_m, true, "/contact/");
  }
  return p;
}

}  // namespace zmpctl::ode
