#pragma once
// Reading a joint's optional "actuator" block of a robot file (docs/model.md §6) into an
// Actuator: every field, the consistency checks between them, and the plausibility ranges of the
// block's motor_class (host/actuator_classes.hpp). Internal to the core (model.cpp).
#include "json_reader.hpp"
#include "zmpctl/model.hpp"

namespace zmpctl::detail {

/// Reads the key "actuator" of the joint read by @p joint into @p out. Returns whether the key is
/// there; every problem is an issue in @p joint's list, at /joints/<i>/actuator/<key>.
bool read_actuator_block(JsonReader& joint, Actuator& out);

}  // namespace zmpctl::detail
