#pragma once
/// @file Planar forward kinematics of a RobotModel from paper joint angles θ. Used by the
/// estimator (CoM, foot heights), by backends to place links at reset, and by tests.
/// Allocation-free: results go into caller-owned fixed arrays.
#include <array>
#include <span>

#include "zmpctl/model.hpp"

namespace zmpctl {

using LinkPoses = std::array<Pose2, kMaxLinks>;

/// Poses of all links given the pose of @p base_link and the paper angles θ of every
/// joint (index = joint index). The tree may be walked from any link, so a foot in
/// contact can serve as the base even if it is not the model's root.
void forward_kinematics(const RobotModel& model, std::size_t base_link, const Pose2& base_pose,
                        std::span<const double> theta, LinkPoses& out) noexcept;

/// Centre of mass of the links selected by @p mask (all links when mask is empty), given poses.
Vec2 center_of_mass(const RobotModel& model, const LinkPoses& poses) noexcept;

/// Mass, CoM and inertia about @p point of the links on the child side of @p joint
/// (the subtree that the joint moves when its parent side is held), in the given poses.
struct SubtreeInertia {
  double mass_kg = 0.0;
  Vec2 com_m;
  double inertia_about_point_kgm2 = 0.0;
};
SubtreeInertia subtree_inertia(const RobotModel& model, std::size_t joint, bool child_side, const LinkPoses& poses,
                               Vec2 point) noexcept;

/// True if @p link lies on the child side of @p joint (reached from the joint's child without
/// crossing the joint).
bool in_child_subtree(const RobotModel& model, std::size_t joint, std::size_t link) noexcept;

}  // namespace zmpctl
