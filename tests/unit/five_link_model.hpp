#pragma once
// The 5-link lateral test model shared by the plugin unit tests.
#include <nlohmann/json.hpp>

namespace zmpctl::test {

// The 5-link lateral model of docs/model.md §2.1 (x_f = ℓ_B = 0.07, parallelogram), rooted at the
// body. Joint order RA, RH, LH, LA; angle signs from the hinge table of docs/model.md §2.2 for the
// parent→child directions used here (leg→foot at the ankles, body→leg at the hips).
inline nlohmann::json five_link_json() {
  return nlohmann::json::parse(R"({
    "name": "five_link_test",
    "links": [
      {"name": "body", "mass_kg": 2.5, "inertia_kgm2": 4.0833e-3, "com_m": [0.0, 0.2]},
      {"name": "right_leg", "mass_kg": 1.25, "inertia_kgm2": 4.1667e-3, "com_m": [-0.07, 0.1]},
      {"name": "left_leg", "mass_kg": 1.25, "inertia_kgm2": 4.1667e-3, "com_m": [0.07, 0.1]},
      {"name": "right_foot", "mass_kg": 0.02, "inertia_kgm2": 1e-6, "com_m": [-0.07, 0.0]},
      {"name": "left_foot", "mass_kg": 0.02, "inertia_kgm2": 1e-6, "com_m": [0.07, 0.0]}
    ],
    "joints": [
      {"name": "right_ankle", "parent": "right_leg", "child": "right_foot", "anchor_m": [-0.07, 0.0],
       "angle_sign": 1, "angle_offset_rad": 0.0},
      {"name": "right_hip", "parent": "body", "child": "right_leg", "anchor_m": [-0.07, 0.2],
       "angle_sign": -1, "angle_offset_rad": 1.5707963267948966},
      {"name": "left_hip", "parent": "body", "child": "left_leg", "anchor_m": [0.07, 0.2],
       "angle_sign": 1, "angle_offset_rad": 1.5707963267948966},
      {"name": "left_ankle", "parent": "left_leg", "child": "left_foot", "anchor_m": [0.07, 0.0],
       "angle_sign": -1, "angle_offset_rad": 0.0}
    ],
    "load_cells": [
      {"name": "RO", "link": "right_foot", "position_m": [-0.09, 0.0]},
      {"name": "RI", "link": "right_foot", "position_m": [-0.05, 0.0]},
      {"name": "LI", "link": "left_foot", "position_m": [0.05, 0.0]},
      {"name": "LO", "link": "left_foot", "position_m": [0.09, 0.0]}
    ],
    "feet": [
      {"name": "right_foot", "link": "right_foot", "inner_cell": "RI", "outer_cell": "RO", "side": "right"},
      {"name": "left_foot", "link": "left_foot", "inner_cell": "LI", "outer_cell": "LO", "side": "left"}
    ]
  })");
}

}  // namespace zmpctl::test
