#pragma once
// The MJCF text of a RobotModel (MuJoCo 2.2 XML), generated in memory and loaded through a
// virtual file system. The plane of motion is MuJoCo's x-y plane: x lateral, y up (docs/model.md §0),
// angles about +z; gravity is a vector (the slope as tilted gravity, docs/model.md §1.4) and the
// ground plane's normal is +y.
#include <string>

#include "mujoco_params.hpp"
#include "zmpctl/environment.hpp"
#include "zmpctl/model.hpp"

namespace zmpctl::mujoco {

/// Names the backend looks up in the compiled model.
inline constexpr const char* kGroundGeom = "ground";
inline std::string body_name(std::size_t link) { return "link" + std::to_string(link); }
inline std::string joint_name(std::size_t joint) { return "joint" + std::to_string(joint); }
inline std::string cell_geom_name(std::size_t cell) { return "cell" + std::to_string(cell); }
inline std::string weld_name(std::size_t foot) { return "weld" + std::to_string(foot); }
/// The rotor of joint @p joint's compliant drive: its body and its hinge share the name.
inline std::string rotor_name(std::size_t joint) { return "rotor" + std::to_string(joint); }
/// Mass (kg) and each principal inertia (kg m²) of a rotor's placeholder body: MuJoCo's compiler
/// refuses moving bodies below mjMINVAL = 1e-15; the rotor's inertia is its hinge's armature.
inline constexpr double kRotorBodyMass_kg = 1e-12;
inline constexpr const char* kRootSlideX = "root_x";
inline constexpr const char* kRootSlideY = "root_y";
inline constexpr const char* kRootHinge = "root_angle";

/// The model as MJCF. Each link is a body whose frame sits at the link's CoM (so a weld of a
/// foot acts at its CoM); the root link carries a planar root (slide x, slide y, hinge z, the
/// hinge about the CoM), every joint is a hinge about +z at its anchor. Links have exactly the
/// model's mass, CoM and I_zz (I_xx = I_yy = I_zz: only I_zz acts in the plane); the only geoms
/// are one sphere per load cell, centred r above the cell, and the ground plane, and the
/// collision masks let only the spheres touch the ground. One weld equality per foot
/// (body1 = world, body2 = the foot), inactive until switched on. A joint with an actuator block
/// carries its drive's mechanics (README "Drives"): armature, damping and friction loss on its hinge
/// when rigid; when compliant a rotor body (rotor_name) on the parent with a hinge at the joint's
/// anchor carrying them, coupled to the link by the backend's transmission torque. Without
/// actuator blocks the text is exactly what it was before drives existed.
std::string make_mjcf(const RobotModel& model, const Environment& environment, const MujocoParams& params);

}  // namespace zmpctl::mujoco
