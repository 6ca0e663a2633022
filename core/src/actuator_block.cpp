// A joint's "actuator" block (actuator_block.hpp).
#include "actuator_block.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "zmpctl/host/actuator_classes.hpp"

namespace zmpctl::detail {

namespace {

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "\"" : ", \"") + n + "\"";
  return s;
}

/// A whole number in [lo, hi] (bit and count fields): read as a number, then refused if fractional.
double whole_number(JsonReader& r, const std::string& key, double lo, double hi, const std::string& hint) {
  const double x = r.number(key, 0.0, Range::between(lo, hi), hint);
  if (x != std::floor(x)) {
    r.error(key, "not a whole number", "a whole number in [" + num(lo) + ", " + num(hi) + "]", "number " + num(x),
            hint);
    return 0.0;
  }
  return x;
}

/// The plausibility rules of @p cls against @p a (only when the block is otherwise sound).
void check_class(JsonReader& r, const ActuatorClass& cls, const Actuator& a) {
  const std::string where =
      std::string("motor class \"") + cls.name + "\" (" + cls.description + "; ranges: " + cls.source + ")";
  const std::string hint =
      "check the value and its unit (torques, speeds and frictions at the joint, the rotor inertia at the motor); "
      "if the drive is of another kind, pick another motor_class (known: " +
      joined(actuator_class_names()) + ") or leave motor_class out to skip these ranges";
  for (const auto& rule : cls.rules) {
    const bool given = r.has(rule.key);
    if (!given) {
      if (!rule.only_when_given)
        r.error(rule.key, std::string("missing key needed by motor class \"") + cls.name + "\"",
                std::string(rule.quantity) + " in [" + num(rule.min) + ", " + num(rule.max) + "]" +
                    (*rule.unit ? std::string(" ") + rule.unit : "") + ", " + where,
                "nothing", "a drive of this class has one; the default is an ideal drive");
      continue;
    }
    bool inputs = true;
    for (const char* need : rule.needs)
      if (*need && !r.has(need)) inputs = false;  // reported by that key's own rule
    if (!inputs) continue;
    const double v = rule.value(a);
    if (rule.only_when_given && v == 0.0) continue;  // the key's "none"
    if (v >= rule.min && v <= rule.max) continue;
    const std::string unit = *rule.unit ? std::string(" ") + rule.unit : "";
    r.error(rule.key, std::string("outside the plausible range of motor class \"") + cls.name + "\"",
            std::string(rule.quantity) + " in [" + num(rule.min) + ", " + num(rule.max) + "]" + unit + ", " + where,
            std::string(rule.quantity) + " = " + num(v) + unit, hint);
  }
}

}  // namespace

bool read_actuator_block(JsonReader& joint, Actuator& out) {
  const nlohmann::json* raw = joint.raw("actuator");
  if (!raw) return false;
  IssueList& issues = joint.issues();
  const std::size_t before = issues.issues().size();
  JsonReader r(*raw, joint.file(), joint.pointer_of("actuator"), issues);
  if (!r.ok()) return true;
  constexpr double inf = std::numeric_limits<double>::infinity();
  Actuator a;
  r.allow("description");
  const ActuatorClass* cls = nullptr;
  if (r.has("motor_class")) {
    a.motor_class = r.string("motor_class", "");
    cls = find_actuator_class(a.motor_class);
    if (!cls && r.raw("motor_class")->is_string()) {
      const std::string near = did_you_mean_hint(a.motor_class, actuator_class_names());
      r.error("motor_class", "unknown motor class", "one of " + joined(actuator_class_names()),
              "\"" + a.motor_class + "\"",
              (near.empty() ? std::string() : near + " ") +
                  "(the classes are in core/src/actuator_classes.cpp, docs/model.md 6.3; leave motor_class out "
                  "to skip the plausibility ranges)");
    }
  }
  // Signal processing (the host's chain, model.hpp items 1–5).
  a.dac_bits = static_cast<unsigned>(whole_number(r, "dac_bits", 0.0, 32.0, "bits of the D/A converter; 0: exact"));
  a.delay_s = r.number("delay_s", 0.0, Range::non_negative(), "seconds, a multiple of the physics step");
  a.lag_s = r.number("lag_s", 0.0, Range::non_negative(), "time constant of the current loop in s; 0: none");
  a.peak_torque_nm = r.number("peak_torque_nm", inf, Range::positive(), "N m at the joint (output) side");
  a.continuous_torque_nm = r.number("continuous_torque_nm", inf, Range::positive(), "RMS N m at the joint side");
  a.thermal_time_constant_s =
      r.number("thermal_time_constant_s", a.thermal_time_constant_s, Range::positive(), "s, of the I^2t state");
  a.no_load_speed_radps = r.number("no_load_speed_radps", inf, Range::positive(), "rad/s at the joint side");
  // Gear and mechanics (the engines, items 6–7).
  a.gear_ratio = r.number("gear_ratio", 1.0, Range::positive(), "N, motor turns per joint turn, > 0");
  a.efficiency = r.number("efficiency", 1.0, Range::any(), "the gear's efficiency, in (0, 1]");
  if (r.has("efficiency") && r.raw("efficiency")->is_number() && !(a.efficiency > 0.0 && a.efficiency <= 1.0))
    r.error("efficiency", "out of range", "a number in (0, 1]", "number " + num(a.efficiency),
            "the fraction of the motor's torque the joint receives (e.g. 0.7 for a 3-stage planetary gear)");
  a.rotor_inertia_kgm2 = r.number("rotor_inertia_kgm2", 0.0, Range::non_negative(),
                                  "kg m^2 at the motor (the joint sees N^2*J_r); an inertia cannot be negative");
  a.viscous_nms_per_rad = r.number("viscous_nms_per_rad", 0.0, Range::non_negative(), "N m s/rad at the joint side");
  a.coulomb_nm = r.number("coulomb_nm", 0.0, Range::non_negative(), "N m at the joint side");
  a.stiction_nm =
      r.number("stiction_nm", a.coulomb_nm, Range::non_negative(), "breakaway torque in N m, >= coulomb_nm");
  a.stiffness_nm_per_rad =
      r.number("stiffness_nm_per_rad", 0.0, Range::non_negative(), "N m/rad of the transmission; 0: rigid");
  a.damping_nms_per_rad = r.number("damping_nms_per_rad", 0.0, Range::non_negative(), "N m s/rad of the transmission");
  a.backlash_rad = r.number("backlash_rad", 0.0, Range::non_negative(), "total free play in rad at the joint side");
  a.encoder_counts_per_rev =
      whole_number(r, "encoder_counts_per_rev", 0.0, 1e9, "counts per motor revolution (after quadrature); 0: exact");
  r.finish();

  // Consistency between the values (with or without a class).
  if (r.has("stiction_nm") && a.stiction_nm < a.coulomb_nm)
    r.error("stiction_nm", "breakaway torque below the Coulomb friction", ">= coulomb_nm (" + num(a.coulomb_nm) + ")",
            num(a.stiction_nm),
            "stiction_nm is the torque to start moving, at least coulomb_nm; leave it out to use "
            "coulomb_nm");
  const bool rigid = !(a.stiffness_nm_per_rad > 0.0);
  if (rigid && a.backlash_rad > 0.0)
    r.error("backlash_rad", "backlash needs a compliant transmission", "stiffness_nm_per_rad > 0 with backlash_rad",
            "backlash_rad " + num(a.backlash_rad) + " with a rigid transmission",
            "give the transmission's stiffness_nm_per_rad, or remove backlash_rad");
  if (rigid && a.damping_nms_per_rad > 0.0)
    r.error("damping_nms_per_rad", "transmission damping needs a compliant transmission",
            "stiffness_nm_per_rad > 0 with damping_nms_per_rad",
            "damping_nms_per_rad " + num(a.damping_nms_per_rad) + " with a rigid transmission",
            "give the transmission's stiffness_nm_per_rad, or use viscous_nms_per_rad for friction of a rigid drive");
  if (a.dac_bits > 0 && !std::isfinite(a.peak_torque_nm))
    r.error("dac_bits", "a D/A resolution needs a finite peak torque", "peak_torque_nm with dac_bits",
            std::to_string(a.dac_bits) + " bits without peak_torque_nm",
            "the D/A quantum is 2*peak_torque_nm/2^dac_bits: give peak_torque_nm");
  if (std::isfinite(a.continuous_torque_nm) && a.continuous_torque_nm > a.peak_torque_nm)
    r.error("continuous_torque_nm", "continuous torque above the peak torque",
            "<= peak_torque_nm (" + num(a.peak_torque_nm) + ")", num(a.continuous_torque_nm),
            "the continuous (RMS) limit cannot exceed the peak limit");

  if (cls && issues.issues().size() == before) check_class(r, *cls, a);
  out = a;
  return true;
}

}  // namespace zmpctl::detail
