#include "mujoco_params.hpp"

#include <nlohmann/json.hpp>
#include <string>

#include "zmpctl/plugin_params.hpp"

namespace zmpctl::mujoco {

#define ZMPCTL_MJ_SOFT_SCHEMA(WHAT, TC, DR, D0, DW, W)                                                               \
  "\"type\": \"object\", \"additionalProperties\": false, \"default\": {}, "                                         \
  "\"description\": \"" WHAT                                                                                         \
  "\", \"properties\": {"                                                                                            \
  "\"time_constant_s\": {\"type\": \"number\", \"exclusiveMinimum\": 0, \"maximum\": 1, \"default\": " TC            \
  ", "                                                                                                               \
  "\"description\": \"solref[0]: time constant of the constraint's mass-spring-damper in s; at least two physics "   \
  "steps\"}, "                                                                                                       \
  "\"damping_ratio\": {\"type\": \"number\", \"exclusiveMinimum\": 0, \"maximum\": 100, \"default\": " DR            \
  ", "                                                                                                               \
  "\"description\": \"solref[1]: damping ratio (1 = critical)\"}, "                                                  \
  "\"impedance_min\": {\"type\": \"number\", \"minimum\": 0.0001, \"maximum\": 0.9999, \"default\": " D0             \
  ", "                                                                                                               \
  "\"description\": \"solimp[0]: impedance at zero violation (0..1; the fraction of the reference acceleration the " \
  "constraint produces; 1 = rigid)\"}, "                                                                             \
  "\"impedance_max\": {\"type\": \"number\", \"minimum\": 0.0001, \"maximum\": 0.9999, \"default\": " DW             \
  ", "                                                                                                               \
  "\"description\": \"solimp[1]: impedance at a violation of impedance_width_m or more\"}, "                         \
  "\"impedance_width_m\": {\"type\": \"number\", \"exclusiveMinimum\": 0, \"maximum\": 0.1, \"default\": " W         \
  ", "                                                                                                               \
  "\"description\": \"solimp[2]: violation over which the impedance rises from impedance_min to impedance_max, in "  \
  "m\"}"

const char* const kParamsSchema =
    "{\"$schema\": \"http://json-schema.org/draft-07/schema#\", \"title\": \"mujoco backend parameters\", "
    "\"type\": \"object\", \"additionalProperties\": false, \"properties\": {"
    "\"physics_step_s\": {\"type\": \"number\", \"exclusiveMinimum\": 0, \"maximum\": 0.01, \"default\": 0.0001, "
    "\"description\": \"mjOption.timestep in s: one mj_step per physics step; the control period must be a multiple of it\"}, "
    "\"integrator\": {\"type\": \"string\", \"enum\": [\"euler\", \"rk4\", \"implicit\"], \"default\": \"euler\", "
    "\"description\": \"mjOption.integrator: euler (semi-implicit), rk4 (4th-order Runge-Kutta), implicit (implicit in velocity)\"}, "
    "\"solver_iterations\": {\"type\": \"integer\", \"minimum\": 1, \"maximum\": 100000, \"default\": 100, "
    "\"description\": \"mjOption.iterations: largest number of constraint solver iterations per step\"}, "
    "\"solver_tolerance\": {\"type\": \"number\", \"minimum\": 0, \"maximum\": 0.001, \"default\": 1e-10, "
    "\"description\": \"mjOption.tolerance: the constraint solver stops when its relative improvement falls below this\"}, "
    "\"impratio\": {\"type\": \"number\", \"minimum\": 0.0001, \"maximum\": 1000, \"default\": 1.0, "
    "\"description\": \"mjOption.impratio: ratio of the friction to the normal impedance (larger: stiffer friction, less creep)\"}, "
    "\"elliptic_cone\": {\"type\": \"boolean\", \"default\": false, "
    "\"description\": \"mjOption.cone: true = elliptic friction cone, false = pyramidal (MuJoCo's default)\"}, "
    "\"contact\": {" ZMPCTL_MJ_SOFT_SCHEMA(
        "soft ground contact of the sphere at each load cell (unilateral mode, released feet)", "0.0005", "1.0",
        "0.99", "0.999", "0.001") ", \"sphere_radius_m\": {\"type\": \"number\", \"exclusiveMinimum\": 0, \"maximum\": 0.05, "
    "\"default\": 0.002, \"description\": \"radius of the contact sphere on each load cell in m (its lowest point is the cell)\"}}}, "
    "\"weld\": {" ZMPCTL_MJ_SOFT_SCHEMA("weld equality of a foot to the ground (welded mode)", "0.0002", "1.0",
                                       "0.999", "0.9999", "0.001") "}}"
    "}}";

#undef ZMPCTL_MJ_SOFT_SCHEMA

const char* to_string(IntegratorKind k) noexcept {
  switch (k) {
    case IntegratorKind::euler:
      return "euler";
    case IntegratorKind::rk4:
      return "rk4";
    case IntegratorKind::implicit:
      return "implicit";
  }
  return "?";
}

namespace {

double positive(const nlohmann::json& j, const char* key, double fallback, const std::string& at) {
  const double v = params::number(j, key, fallback, at);
  if (!(v > 0.0)) params::bad(at + "/" + key, "bad value", "a finite number > 0", j.at(key));
  return v;
}

SoftConstraint soft(const nlohmann::json& params, const char* key, SoftConstraint s, double h) {
  const auto it = params.find(key);
  const std::string at = std::string("/") + key;
  if (it != params.end() && !it->is_null()) {
    if (!it->is_object()) params::bad(at, "bad value", "an object", *it);
    s.time_constant_s = positive(*it, "time_constant_s", s.time_constant_s, at);
    s.damping_ratio = positive(*it, "damping_ratio", s.damping_ratio, at);
    s.impedance_min = positive(*it, "impedance_min", s.impedance_min, at);
    s.impedance_max = positive(*it, "impedance_max", s.impedance_max, at);
    s.impedance_width_m = positive(*it, "impedance_width_m", s.impedance_width_m, at);
  }
  // MuJoCo's reference acceleration is only stable for time constants of two steps or more (it
  // would silently clamp them, mjENBL_REFSAFE): refuse instead of running something else.
  if (s.time_constant_s < 2.0 * h)
    throw ConfigError(ConfigIssue{"", at + "/time_constant_s", "time constant below two physics steps",
                                  "at least 2 * physics_step_s = " + params::num(2.0 * h) + " s",
                                  params::num(s.time_constant_s), "raise time_constant_s or lower physics_step_s"});
  return s;
}

}  // namespace

MujocoParams parse_params(const nlohmann::json& params) {
  MujocoParams p;
  if (params.is_null()) params::bad("", "bad value", "an object", params);
  if (!params.is_object()) params::bad("", "bad value", "an object", params);
  p.physics_step_s = positive(params, "physics_step_s", p.physics_step_s, "");
  if (const auto it = params.find("integrator"); it != params.end()) {
    const std::string k = it->is_string() ? it->get<std::string>() : "";
    if (k == "euler") p.integrator = IntegratorKind::euler;
    else if (k == "rk4") p.integrator = IntegratorKind::rk4;
    else if (k == "implicit") p.integrator = IntegratorKind::implicit;
    else params::bad("/integrator", "unknown integrator", "one of euler, rk4, implicit", *it);
  }
  if (const auto it = params.find("solver_iterations"); it != params.end()) {
    if (!it->is_number_integer() || it->get<long>() < 1)
      params::bad("/solver_iterations", "bad value", "an integer >= 1", *it);
    p.solver_iterations = static_cast<int>(it->get<long>());
  }
  p.solver_tolerance = params::number(params, "solver_tolerance", p.solver_tolerance, "");
  p.impratio = positive(params, "impratio", p.impratio, "");
  p.elliptic_cone = params::boolean(params, "elliptic_cone", p.elliptic_cone, "");
  p.contact = soft(params, "contact", p.contact, p.physics_step_s);
  if (const auto it = params.find("contact"); it != params.end() && it->is_object())
    p.contact_sphere_radius_m = positive(*it, "sphere_radius_m", p.contact_sphere_radius_m, "/contact");
  p.weld = soft(params, "weld", p.weld, p.physics_step_s);
  return p;
}

}  // namespace zmpctl::mujoco
