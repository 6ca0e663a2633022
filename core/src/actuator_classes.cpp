// The plausibility classes of actuator blocks (host/actuator_classes.hpp, docs/model.md §6.3).
#include "zmpctl/host/actuator_classes.hpp"

#include <limits>

namespace zmpctl {

namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

double ratio(double a, double b) { return b > 0.0 ? a / b : kInf; }

/// 10–20 W geared DC motors, the class of the paper's robot (Sec. V-A: 2.9 kg, 40 cm). The ranges
/// bracket catalogue data of 10–20 W graphite-brush DC motors of 22–26 mm diameter (rotor inertia
/// 0.5–1.5e-6 kg·m², rated torque 10–30 mN·m, no-load speed 5000–12000 rpm, winding thermal time
/// constant 5–30 s) behind 2- to 4-stage planetary gearheads of 30–300:1 (70–85 % efficiency,
/// 0.5–1.5° backlash) and, for pulley-driven joints, timing-belt stages.
ActuatorClass geared_dc_10_20w() {
  ActuatorClass c{"geared_dc_10_20w",
                  "10-20 W geared DC motors (graphite-brush motors of 22-26 mm diameter with planetary gearheads), "
                  "the paper's robot class",
                  "catalogue ranges of 10-20 W brushed DC gearmotors (zmpctl's table, docs/model.md 6.3)",
                  {}};
  auto rule = [&](const char* key, const char* quantity, const char* unit, double lo, double hi, bool when_given,
                  double (*v)(const Actuator&), const char* need0 = "", const char* need1 = "") {
    ActuatorClassRule r;
    r.key = key;
    r.quantity = quantity;
    r.unit = unit;
    r.min = lo;
    r.max = hi;
    r.only_when_given = when_given;
    r.value = v;
    r.needs[0] = need0;
    r.needs[1] = need1;
    c.rules.push_back(r);
  };
  // Needed: a drive of this class has every one of these (the defaults are an ideal source).
  rule("gear_ratio", "gear ratio N", "", 20.0, 300.0, false, [](const Actuator& a) { return a.gear_ratio; });
  rule(
      "rotor_inertia_kgm2", "reflected inertia N^2*J_r", "kg m^2", 0.003, 0.05, false,
      [](const Actuator& a) { return a.reflected_inertia_kgm2(); }, "gear_ratio");
  rule("efficiency", "gear efficiency", "", 0.6, 0.85, false, [](const Actuator& a) { return a.efficiency; });
  rule("peak_torque_nm", "peak torque at the joint", "N m", 3.0, 8.0, false,
       [](const Actuator& a) { return a.peak_torque_nm; });
  rule(
      "coulomb_nm", "Coulomb friction as a fraction of peak_torque_nm", "", 0.03, 0.10, false,
      [](const Actuator& a) { return ratio(a.coulomb_nm, a.peak_torque_nm); }, "peak_torque_nm");
  // The current loop of a driver for these motors: electrical time constants L/R of 0.05–0.5 ms,
  // closed-loop current bandwidths of 30 Hz–1.6 kHz.
  rule("lag_s", "current-loop time constant", "s", 1e-4, 5e-3, false, [](const Actuator& a) { return a.lag_s; });
  // Checked when written (and not 0, the key's "none").
  rule("viscous_nms_per_rad", "viscous friction at the joint", "N m s/rad", 0.0, 0.05, true,
       [](const Actuator& a) { return a.viscous_nms_per_rad; });
  // From the command to the D/A of an I/O computer: up to a few 1 ms control periods.
  rule("delay_s", "transport delay", "s", 0.0, 5e-3, true, [](const Actuator& a) { return a.delay_s; });
  rule(
      "continuous_torque_nm", "continuous torque as a fraction of peak_torque_nm", "", 0.2, 1.0, true,
      [](const Actuator& a) { return ratio(a.continuous_torque_nm, a.peak_torque_nm); }, "peak_torque_nm");
  rule("thermal_time_constant_s", "winding thermal time constant", "s", 5.0, 1000.0, true,
       [](const Actuator& a) { return a.thermal_time_constant_s; });
  // 5000–12000 rpm at the motor through 30–300:1.
  rule("no_load_speed_radps", "no-load speed at the joint", "rad/s", 2.0, 30.0, true,
       [](const Actuator& a) { return a.no_load_speed_radps; });
  rule(
      "stiction_nm", "breakaway torque as a multiple of coulomb_nm", "", 1.0, 2.0, true,
      [](const Actuator& a) { return ratio(a.stiction_nm, a.coulomb_nm); }, "coulomb_nm");
  rule("stiffness_nm_per_rad", "transmission (belt) stiffness", "N m/rad", 50.0, 500.0, true,
       [](const Actuator& a) { return a.stiffness_nm_per_rad; });
  rule("damping_nms_per_rad", "transmission damping", "N m s/rad", 0.0, 1.0, true,
       [](const Actuator& a) { return a.damping_nms_per_rad; });
  rule("backlash_rad", "backlash", "deg", 0.2, 1.5, true,
       [](const Actuator& a) { return a.backlash_rad * kDegPerRad; });
  rule("encoder_counts_per_rev", "encoder counts per motor revolution", "", 400.0, 4000.0, true,
       [](const Actuator& a) { return a.encoder_counts_per_rev; });
  rule("dac_bits", "D/A (or PWM) resolution", "bits", 8.0, 16.0, true,
       [](const Actuator& a) { return static_cast<double>(a.dac_bits); });
  return c;
}

}  // namespace

const std::vector<ActuatorClass>& actuator_classes() {
  static const std::vector<ActuatorClass> classes = {geared_dc_10_20w()};
  return classes;
}

const ActuatorClass* find_actuator_class(const std::string& name) {
  for (const auto& c : actuator_classes())
    if (name == c.name) return &c;
  return nullptr;
}

std::vector<std::string> actuator_class_names() {
  std::vector<std::string> names;
  for (const auto& c : actuator_classes()) names.emplace_back(c.name);
  return names;
}

}  // namespace zmpctl
