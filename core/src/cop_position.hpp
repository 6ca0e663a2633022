#pragma once
// CoP positions written relative to the robot's feet, resolved once at load time.
//
// Wherever a scenario gives a CoP position (a "cop" reference's "value" and its segments'
// "to", a guard or a success check on the signal "cop" or "cop_static" with "above"/"below",
// initial.cop_m) it may write, instead of a number in the CoP frame (docs/conventions.md):
//   {"foot": "left", "offset_m": -0.01}   the named foot's centre plus an offset (CoP frame,
//                                          positive toward the left foot)
//   {"foot": "left", "fraction": 0.8}     that far of the way from the midpoint of the two
//                                          feet's centres (0) to the named foot's centre (1)
// A foot's centre is the midpoint of its inner and outer load cell; "foot" is a foot's name
// ("left_foot") or its side ("left"). The result must lie in the support polygon (between the
// outermost cells). It is rounded to the nanometre, so that a geometry written in decimals
// resolves to the very double of the same number written out (0.07 - 0.01 -> 0.06).
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "zmpctl/error.hpp"
#include "zmpctl/model.hpp"

namespace zmpctl::detail {

/// True if @p v is written in the foot-relative form (an object with a "foot" key).
bool is_foot_relative(const nlohmann::json& v);

/// The left/right mirror of a CoP position (number or foot-relative form, whose "foot" string
/// the template mirror has already swapped): the number, or the offset, negated.
void mirror_cop_position(nlohmann::json& v);

/// Resolve one foot-relative CoP position against @p robot; issues name @p file and @p pointer.
std::optional<double> resolve_cop_position(const nlohmann::json& v, const RobotModel& robot, const std::string& file,
                                           const std::string& pointer, IssueList& issues);

/// Replace every foot-relative CoP position in the (template-expanded) @p phases object, the
/// @p success array and @p initial object by its number. @p robot nullptr: the robot did not load
/// (its own error is enough); the forms are then replaced by 0 so that nothing else reports them.
void resolve_cop_positions(nlohmann::json& phases, nlohmann::json* success, nlohmann::json* initial,
                           const RobotModel* robot, const std::string& file, IssueList& issues);

}  // namespace zmpctl::detail
