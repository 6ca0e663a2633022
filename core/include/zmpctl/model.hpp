#pragma once
/// @file RobotModel: an immutable, engine-neutral description of a planar robot, read from
/// configs/robots/*.json. Every backend builds its engine model from this description.
///
/// Frames (docs/model.md §0): x lateral (toward the robot's left foot), y up, angles CCW
/// about z. All positions are given in the *reference pose*: every link frame coincides with
/// the ground frame and every engine hinge angle q is zero. A link's CoM, a joint's anchor
/// and a load cell's position are therefore both world and link-local coordinates there.
///
/// Joint angles: the engine measures q = (child angle − parent angle), CCW. The paper's
/// angle θ (docs/model.md §2.2) is θ = angle_sign·q + angle_offset_rad, and the generalised
/// torque τ conjugate to θ is applied as the engine hinge torque u = angle_sign·τ.
#include <nlohmann/json_fwd.hpp>

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "zmpctl/types/limits.hpp"
#include "zmpctl/types/vec2.hpp"

namespace zmpctl {

struct Link {
  std::string name;
  double mass_kg = 0.0;
  double inertia_kgm2 = 0.0;  ///< about the CoM, about z
  Vec2 com_m;                 ///< CoM in the reference pose
};

struct Joint {
  std::string name;
  std::size_t parent = 0;   ///< index into links
  std::size_t child = 0;    ///< index into links
  Vec2 anchor_m;            ///< hinge position in the reference pose
  double angle_sign = 1.0;  ///< θ = angle_sign·q + angle_offset_rad  (±1)
  double angle_offset_rad = 0.0;
  double torque_limit_nm = std::numeric_limits<double>::infinity();
  double angle_min_rad = -std::numeric_limits<double>::infinity();  ///< on θ
  double angle_max_rad = std::numeric_limits<double>::infinity();   ///< on θ

  double theta_from_q(double q) const noexcept { return angle_sign * q + angle_offset_rad; }
  double q_from_theta(double theta) const noexcept { return angle_sign * (theta - angle_offset_rad); }
  /// Engine hinge torque (child +u, parent −u) for the generalised torque τ.
  double hinge_torque(double tau) const noexcept { return angle_sign * tau; }
};

/// A contact point that carries a load cell (vertical force sensor).
struct LoadCell {
  std::string name;
  std::size_t link = 0;  ///< index into links (the foot)
  Vec2 position_m;       ///< on the sole (y = 0 in the reference pose)
};

enum class Side { left, right, center };

struct Foot {
  std::string name;
  std::size_t link = 0;         ///< index into links
  std::size_t inner_cell = 0;   ///< index into load_cells (toward the other foot / toe T)
  std::size_t outer_cell = 0;   ///< index into load_cells (heel H)
  std::size_t ankle_joint = 0;  ///< index into joints: the joint attaching this foot
  Side side = Side::center;
};

class RobotModel {
 public:
  /// Parse and check a robot description. Throws ConfigError naming @p file and the JSON
  /// pointer (@p pointer_prefix is prepended, e.g. "/robot" for an inline robot).
  static RobotModel from_json(const nlohmann::json& doc, const std::string& file,
                              const std::string& pointer_prefix = "");
  static RobotModel from_file(const std::string& path);

  const std::string& name() const noexcept { return name_; }
  const std::vector<Link>& links() const noexcept { return links_; }
  const std::vector<Joint>& joints() const noexcept { return joints_; }
  const std::vector<LoadCell>& load_cells() const noexcept { return cells_; }
  const std::vector<Foot>& feet() const noexcept { return feet_; }

  /// Index of a joint / link / cell / foot by name; npos if absent.
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  std::size_t joint_index(const std::string& name) const noexcept;
  std::size_t link_index(const std::string& name) const noexcept;
  std::size_t cell_index(const std::string& name) const noexcept;
  std::size_t foot_index(const std::string& name) const noexcept;
  std::vector<std::string> joint_names() const;
  std::vector<std::string> cell_names() const;
  std::vector<std::string> link_names() const;
  std::vector<std::string> foot_names() const;

  double total_mass_kg() const noexcept;
  /// The joint whose child is @p link, npos for the root (a link that is no joint's child).
  std::size_t parent_joint_of(std::size_t link) const noexcept { return parent_joint_[link]; }
  /// Links in an order where every parent precedes its children (root first).
  const std::vector<std::size_t>& topological_order() const noexcept { return order_; }
  std::size_t root_link() const noexcept { return order_.front(); }

 private:
  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<LoadCell> cells_;
  std::vector<Foot> feet_;
  std::vector<std::size_t> parent_joint_;
  std::vector<std::size_t> order_;
};

}  // namespace zmpctl
