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

/// Velocities of one link: of its frame origin, of its centre of mass, and its angular rate.
struct LinkRate {
  Vec2 origin_mps;
  Vec2 com_mps;
  double omega_radps = 0.0;
};
using LinkRates = std::array<LinkRate, kMaxLinks>;

/// The link velocities produced by the joint rates @p theta_dot with @p base_link at rest in the
/// given posture (what a backend needs to start a run moving: `InitialState::theta_dot_radps`).
/// Poses are differentiated centrally along θ̇ (step 1e-7 s: truncation O(1e-14 |θ̇|³ L),
/// rounding ~1e-9 m/s or rad/s; link angles are linear in θ, so ω has no truncation error).
void link_rates(const RobotModel& model, std::size_t base_link, const Pose2& base_pose, std::span<const double> theta,
                std::span<const double> theta_dot, LinkRates& out) noexcept;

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
