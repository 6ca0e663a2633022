#include "zmpctl/kinematics.hpp"

#include <array>

namespace zmpctl {

namespace {

/// Walks the (undirected) joint tree from @p start without crossing @p blocked_joint,
/// calling visit(link, via_joint, from_link) for every link reached (start first, with
/// via_joint = npos). Fixed arrays only: no allocation.
template <class Visit>
void walk_tree(const RobotModel& model, std::size_t start, std::size_t blocked_joint, Visit&& visit) {
  std::array<std::size_t, kMaxLinks> queue{};
  std::array<bool, kMaxLinks> seen{};
  std::size_t head = 0, tail = 0;
  queue[tail++] = start;
  seen[start] = true;
  visit(start, RobotModel::npos, RobotModel::npos);
  const auto& joints = model.joints();
  while (head < tail) {
    const std::size_t link = queue[head++];
    for (std::size_t j = 0; j < joints.size(); ++j) {
      if (j == blocked_joint) continue;
      std::size_t other = RobotModel::npos;
      if (joints[j].parent == link) other = joints[j].child;
      else if (joints[j].child == link) other = joints[j].parent;
      if (other == RobotModel::npos || seen[other]) continue;
      seen[other] = true;
      queue[tail++] = other;
      visit(other, j, link);
    }
  }
}

}  // namespace

void forward_kinematics(const RobotModel& model, std::size_t base_link, const Pose2& base_pose,
                        std::span<const double> theta, LinkPoses& out) noexcept {
  const auto& joints = model.joints();
  walk_tree(model, base_link, RobotModel::npos, [&](std::size_t link, std::size_t j, std::size_t from) {
    if (j == RobotModel::npos) {
      out[link] = base_pose;
      return;
    }
    const Joint& jt = joints[j];
    const double q = j < theta.size() ? jt.q_from_theta(theta[j]) : 0.0;
    const Pose2& p_from = out[from];
    Pose2 p;
    // The anchor is the same world point seen from both links (reference frames coincide).
    p.angle_rad = (jt.child == link) ? p_from.angle_rad + q : p_from.angle_rad - q;
    p.position = p_from.position + rotate(jt.anchor_m, p_from.angle_rad) - rotate(jt.anchor_m, p.angle_rad);
    out[link] = p;
  });
}

Vec2 center_of_mass(const RobotModel& model, const LinkPoses& poses) noexcept {
  Vec2 sum;
  double m = 0.0;
  const auto& links = model.links();
  for (std::size_t i = 0; i < links.size(); ++i) {
    sum = sum + links[i].mass_kg * poses[i].apply(links[i].com_m);
    m += links[i].mass_kg;
  }
  return m > 0.0 ? (1.0 / m) * sum : Vec2{};
}

SubtreeInertia subtree_inertia(const RobotModel& model, std::size_t joint, bool child_side, const LinkPoses& poses,
                               Vec2 point) noexcept {
  SubtreeInertia s;
  const Joint& jt = model.joints()[joint];
  const auto& links = model.links();
  Vec2 moment;
  walk_tree(model, child_side ? jt.child : jt.parent, joint, [&](std::size_t link, std::size_t, std::size_t) {
    const Vec2 c = poses[link].apply(links[link].com_m);
    const Vec2 r = c - point;
    s.mass_kg += links[link].mass_kg;
    moment = moment + links[link].mass_kg * c;
    s.inertia_about_point_kgm2 += links[link].inertia_kgm2 + links[link].mass_kg * dot(r, r);
  });
  if (s.mass_kg > 0.0) s.com_m = (1.0 / s.mass_kg) * moment;
  return s;
}

bool in_child_subtree(const RobotModel& model, std::size_t joint, std::size_t link) noexcept {
  for (std::size_t guard = 0; guard <= model.links().size(); ++guard) {
    const std::size_t pj = model.parent_joint_of(link);
    if (pj == RobotModel::npos) return false;
    if (pj == joint) return true;
    link = model.joints()[pj].parent;
  }
  return false;
}

void link_rates(const RobotModel& model, std::size_t base_link, const Pose2& base_pose, std::span<const double> theta,
                std::span<const double> theta_dot, LinkRates& out) noexcept {
  constexpr double h = 1e-7;
  std::array<double, kMaxJoints> plus{}, minus{};
  const std::size_t n = model.joints().size();
  for (std::size_t j = 0; j < n; ++j) {
    plus[j] = theta[j] + h * theta_dot[j];
    minus[j] = theta[j] - h * theta_dot[j];
  }
  LinkPoses a{}, b{};
  forward_kinematics(model, base_link, base_pose, std::span<const double>(plus.data(), n), a);
  forward_kinematics(model, base_link, base_pose, std::span<const double>(minus.data(), n), b);
  const auto& links = model.links();
  for (std::size_t i = 0; i < links.size(); ++i) {
    const double inv = 1.0 / (2.0 * h);
    out[i].origin_mps = inv * (a[i].position - b[i].position);
    out[i].com_mps = inv * (a[i].apply(links[i].com_m) - b[i].apply(links[i].com_m));
    out[i].omega_radps = (a[i].angle_rad - b[i].angle_rad) * inv;
  }
}

}  // namespace zmpctl
