// Phase templates: a left/right phase is written once and mirrored (docs/model.md §0: x → −x),
// checked against the mirrored phase written out by hand.
#include <doctest/doctest.h>

#include "../../core/src/phase_templates.hpp"
#include "zmpctl/error.hpp"

using nlohmann::json;
using namespace zmpctl;

TEST_CASE("mirror: names swap sides, lateral thresholds and CoP references flip, joint angles do not") {
  const json stance_left = json::parse(R"({
    "laws": {
      "stance_ankle": {"plugin": "cop_balance", "joints": ["left_ankle"],
                       "params": {"toe_cell": "left_inner", "heel_cell": "left_outer"}},
      "support_hip": {"plugin": "joint_pd", "joints": ["left_hip"],
                      "references": {"angle": {"plugin": "raised_cosine",
                                               "params": {"segments": [{"delta": 0.3, "duration_s": 5}], "then_rate": -0.1}}}},
      "shift": {"plugin": "cop_weight_shift", "joints": ["right_ankle", "right_hip", "left_hip", "left_ankle"],
                "references": {"cop": {"plugin": "linear", "params": {"segments": [{"to": 0.06, "duration_s": 5}], "then_rate": 0.01}}}}
    },
    "weld": ["left_foot"],
    "exits": [{"to": "hold_left", "when": {"any": [{"touchdown": "right_foot", "min_height_m": 0.005},
                                                    {"signal": "cop", "above": 0.055},
                                                    {"signal": "theta.left_hip", "above": 2.0},
                                                    {"signal": "foot.left_foot.cop", "below": 0.04}]}}]
  })");
  const json expected = json::parse(R"({
    "laws": {
      "stance_ankle": {"plugin": "cop_balance", "joints": ["right_ankle"],
                       "params": {"toe_cell": "right_inner", "heel_cell": "right_outer"}},
      "support_hip": {"plugin": "joint_pd", "joints": ["right_hip"],
                      "references": {"angle": {"plugin": "raised_cosine",
                                               "params": {"segments": [{"delta": 0.3, "duration_s": 5}], "then_rate": -0.1}}}},
      "shift": {"plugin": "cop_weight_shift", "joints": ["left_ankle", "left_hip", "right_hip", "right_ankle"],
                "references": {"cop": {"plugin": "linear", "params": {"segments": [{"to": -0.06, "duration_s": 5}], "then_rate": -0.01}}}}
    },
    "weld": ["right_foot"],
    "exits": [{"to": "hold_right", "when": {"any": [{"touchdown": "left_foot", "min_height_m": 0.005},
                                                     {"signal": "cop", "below": -0.055},
                                                     {"signal": "theta.right_hip", "above": 2.0},
                                                     {"signal": "foot.right_foot.cop", "above": -0.04}]}}]
  })");
  CHECK(detail::mirror_phase(stance_left) == expected);
  CHECK(detail::mirror_phase(detail::mirror_phase(stance_left)) == stance_left);  // an involution
}

TEST_CASE("base + override: copy a phase and change one value; own keys replace the base's") {
  const json phases = json::parse(R"({
    "shift_left": {"description": "d", "laws": {"shift": {"plugin": "p", "references": {"cop": {"plugin": "linear",
                   "params": {"segments": [{"to": 0.06, "duration_s": 5}]}}}}},
                   "exits": [{"to": "stance_left", "when": {"signal": "cop", "above": 0.055}}]},
    "settle": {"base": "shift_left", "override": {"laws.shift.references.cop.params.segments.0.to": 0.0},
               "exits": [{"to": "end", "when": {"after_s": 8}}]},
    "shift_right": {"base": "shift_left", "mirror": true}
  })");
  IssueList issues;
  const json out = detail::expand_phase_templates(phases, "s.json", issues);
  REQUIRE(issues.empty());
  CHECK(out["settle"]["laws"]["shift"]["references"]["cop"]["params"]["segments"][0]["to"] == 0.0);
  CHECK(out["settle"]["exits"][0]["to"] == "end");
  CHECK(!out["settle"].contains("base"));
  CHECK(out["shift_right"]["exits"][0]["to"] == "stance_right");
  CHECK(out["shift_right"]["exits"][0]["when"]["below"] == -0.055);
  CHECK(out["shift_left"] == phases["shift_left"]);
}

TEST_CASE("template errors: unknown base with did-you-mean, cycles, bad override paths") {
  const json phases = json::parse(R"({
    "a": {"base": "shift_lefy"},
    "shift_left": {"laws": {}},
    "b": {"base": "c"}, "c": {"base": "b"},
    "d": {"base": "shift_left", "override": {"laws.nope.x": 1}}
  })");
  IssueList issues;
  (void)detail::expand_phase_templates(phases, "s.json", issues);
  bool base = false, cycle = false, path = false;
  for (const auto& i : issues.issues()) {
    base = base || (i.pointer == "/phases/a/base" && i.hint == "did you mean \"shift_left\"?");
    cycle = cycle || i.message == "phase templates form a cycle";
    path = path || (i.pointer == "/phases/d/override/laws.nope.x");
  }
  CHECK(base);
  CHECK(cycle);
  CHECK(path);
}
