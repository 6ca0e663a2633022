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

/// A joint's drive as built: the robot file's optional "actuator" block (docs/model.md §6). Every
/// torque, speed, stiffness and friction here is at the joint (output) side of the gear; only
/// rotor_inertia_kgm2 and encoder_counts_per_rev are at the motor. The chain from the controller's
/// commanded joint torque τ_cmd to the link, in this order:
///
///  signal processing, done by the host at every physics step (host/actuator_chain.hpp):
///   1. D/A resolution: τ_cmd rounded to a multiple of 2·peak_torque_nm / 2^dac_bits (0 bits: exact);
///   2. transport delay delay_s (a multiple of the physics step);
///   3. first-order torque lag lag_s (the current loop): τ' = (τ_in − τ)/lag_s, exact ZOH discretisation;
///   4. limits: |τ| ≤ peak_torque_nm; the continuous limit through an I²t state
///      x' = (τ² − x)/thermal_time_constant_s, |τ| ≤ continuous_torque_nm while x ≥ continuous²;
///      the speed–torque line |τ| ≤ peak·(1 − |ω|/no_load_speed_radps) when driving (τ·ω > 0);
///      it caps the torque only (current control: back-EMF adds no damping);
///   5. the gear: the joint receives efficiency·τ;
///  mechanics, realised by each engine by its own means:
///   6. reflected rotor inertia N²·J_r on the joint coordinate (armature), viscous friction
///      viscous_nms_per_rad and Coulomb friction coulomb_nm (breakaway stiction_nm ≥ coulomb_nm),
///      acting on the rotor side;
///   7. the transmission to the link: with stiffness_nm_per_rad > 0 a two-mass model
///      rotor –(k, damping_nms_per_rad, backlash_rad)– link, the rotor a degree of freedom of its own
///      (its inertia N²·J_r in joint coordinates); 0: rigid (the rotor moves with the link).
///  The encoder sits on the motor: θ read is the rotor's angle (= the link's when rigid), quantised
///  to 2π/(encoder_counts_per_rev·N) at the joint (0 counts: exact).
/// A joint without the block is today's ideal torque source (has_actuator false, bit-identical).
struct Actuator {
  std::string motor_class;  ///< named class whose plausibility ranges the values are checked against
  // signal processing (host)
  unsigned dac_bits = 0;                                                  ///< 0: exact command
  double delay_s = 0.0;                                                   ///< transport delay of the command
  double lag_s = 0.0;                                                     ///< current-loop time constant, 0: none
  double peak_torque_nm = std::numeric_limits<double>::infinity();        ///< at the joint
  double continuous_torque_nm = std::numeric_limits<double>::infinity();  ///< RMS limit at the joint
  double thermal_time_constant_s = 20.0;                                  ///< of the I²t state
  double no_load_speed_radps = std::numeric_limits<double>::infinity();   ///< at the joint
  // gear and mechanics (engines)
  double gear_ratio = 1.0;              ///< N, motor turns per joint turn (> 0)
  double efficiency = 1.0;              ///< η in (0, 1]
  double rotor_inertia_kgm2 = 0.0;      ///< J_r at the motor; the joint sees N²·J_r
  double viscous_nms_per_rad = 0.0;     ///< b, at the joint side
  double coulomb_nm = 0.0;              ///< τ_c, at the joint side
  double stiction_nm = 0.0;             ///< breakaway torque τ_s ≥ τ_c (read as τ_c when absent)
  double stiffness_nm_per_rad = 0.0;    ///< transmission k, 0: rigid
  double damping_nms_per_rad = 0.0;     ///< transmission c (with k > 0)
  double backlash_rad = 0.0;            ///< total free play at the joint side (needs k > 0)
  double encoder_counts_per_rev = 0.0;  ///< at the motor, 0: exact

  double reflected_inertia_kgm2() const noexcept { return gear_ratio * gear_ratio * rotor_inertia_kgm2; }
  bool compliant() const noexcept { return stiffness_nm_per_rad > 0.0; }
  /// The encoder's quantum at the joint, 0 if exact.
  double encoder_quantum_rad() const noexcept {
    return encoder_counts_per_rev > 0.0 ? 2.0 * 3.14159265358979323846 / (encoder_counts_per_rev * gear_ratio) : 0.0;
  }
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
  bool has_actuator = false;  ///< false: an ideal torque source (no "actuator" block)
  Actuator actuator;          ///< the drive as built, meaningful when has_actuator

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
  /// The file the description was read from and the JSON pointer of the robot inside it ("" for
  /// a robot file, "/robot" for a scenario's inline robot): every ConfigError about the model
  /// (a backend's refusal, the actuator chain's) names the place the user must edit.
  const std::string& source_file() const noexcept { return source_file_; }
  const std::string& pointer_prefix() const noexcept { return pointer_prefix_; }
  /// The JSON pointer of key @p key of joint @p joint's actuator block, e.g. "/joints/3/actuator/delay_s".
  std::string actuator_pointer(std::size_t joint, const std::string& key) const {
    return pointer_prefix_ + "/joints/" + std::to_string(joint) + "/actuator/" + key;
  }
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
  /// True if any joint has an "actuator" block (a robot as built, not ideal torque sources).
  bool has_actuators() const noexcept {
    for (const auto& j : joints_)
      if (j.has_actuator) return true;
    return false;
  }
  /// The joint whose child is @p link, npos for the root (a link that is no joint's child).
  std::size_t parent_joint_of(std::size_t link) const noexcept { return parent_joint_[link]; }
  /// Links in an order where every parent precedes its children (root first).
  const std::vector<std::size_t>& topological_order() const noexcept { return order_; }
  std::size_t root_link() const noexcept { return order_.front(); }

 private:
  std::string name_;
  std::string source_file_;
  std::string pointer_prefix_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<LoadCell> cells_;
  std::vector<Foot> feet_;
  std::vector<std::size_t> parent_joint_;
  std::vector<std::size_t> order_;
};

}  // namespace zmpctl
