#pragma once
/// @file Plausibility classes of a robot file's actuator blocks (docs/model.md §6.3): for a named
/// motor_class, the range each value of an Actuator must lie in for a drive of that kind. They
/// catch a wrong unit or a typo (a rotor inertia given at the joint instead of the motor, a
/// torque in mN·m) where the physics alone would accept it. Checked once, when the robot file is
/// read (RobotModel::from_json); a block without motor_class is checked for consistency only.
#include <string>
#include <vector>

#include "zmpctl/model.hpp"

namespace zmpctl {

/// One plausibility rule of a class: the quantity value(actuator) must lie in [min, max].
struct ActuatorClassRule {
  const char* key;       ///< the actuator key the rule is reported at (/joints/<i>/actuator/<key>)
  const char* quantity;  ///< what is checked, as the message names it ("reflected inertia N^2*J_r")
  const char* unit;      ///< of min, max and the value ("kg m^2", "of peak_torque_nm", "deg")
  double min = 0.0;
  double max = 0.0;
  /// true: checked only when @p key is written; false: the class needs the key (its default,
  /// an ideal drive, is no drive of this class) and its absence is reported.
  bool only_when_given = false;
  /// The quantity from the actuator's values, in @p unit (e.g. N²·J_r, τ_c/peak, backlash in deg).
  double (*value)(const Actuator&) = nullptr;
  /// The other keys the quantity is computed from (reported missing too), "" terminated.
  const char* needs[3] = {"", "", ""};
};

struct ActuatorClass {
  const char* name;
  const char* description;  ///< what drives it covers
  const char* source;       ///< where its ranges come from
  std::vector<ActuatorClassRule> rules;
};

/// Every known class, in a fixed order.
const std::vector<ActuatorClass>& actuator_classes();
/// The class named @p name, nullptr if there is none.
const ActuatorClass* find_actuator_class(const std::string& name);
/// The known class names, for messages.
std::vector<std::string> actuator_class_names();

}  // namespace zmpctl
