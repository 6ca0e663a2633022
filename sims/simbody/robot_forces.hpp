#pragma once
// The robot's non-gravity forces as one SimTK Force::Custom: the joint (hinge) torques held
// between writes, the constant external force, and the compliant ground contact at each load
// cell (docs/model.md §5): a sphere of radius r on the cell against the plane y = 0, with a linear
// spring-damper normal force N = max(0, k δ + c δ') (unilateral, no adhesion, as ODE's soft
// contact) and elasto-plastic Coulomb friction along x: a stick spring to an anchor point on
// the ground, F_t = −k_t (x − a) − c_t x', saturated at |F_t| ≤ μ N; the anchor slides when the
// spring force exceeds μ N (it is moved by update_anchors() after every lockstep step, so a foot
// on a slope with tan α < μ holds without creep and one with tan α > μ slips with
// g (sin α − μ cos α)). Everything is held in fixed arrays: calcForce allocates nothing.
#include <Simbody.h>

#include <array>

#include "zmpctl/types/limits.hpp"

namespace zmpctl::simbody {

struct ContactParams {
  double stiffness_n_per_m = 1e6;
  double damping_ns_per_m = 2e3;
  double sphere_radius_m = 0.002;
  double friction_stiffness_n_per_m = 1e6;
  double friction_damping_ns_per_m = 2e3;
  double mu = 1.0;
};

/// Contact state of one cell in a given State: the ground's force on the foot, at the lowest
/// point of the sphere.
struct CellContact {
  bool touching = false;
  double normal_n = 0.0;    ///< N ≥ 0 (y)
  double friction_n = 0.0;  ///< F_t (x)
  SimTK::Vec3 point_G;      ///< where the force acts, Ground frame
  double slip_x_m = 0.0;    ///< x of the contact point, for the anchor update
};

/// The data the force element works on; owned by the backend, read by calcForce.
struct RobotForceData {
  std::size_t n_joints = 0;
  std::array<SimTK::MobilizedBodyIndex, kMaxJoints> joint_child{};
  std::array<double, kMaxJoints> hinge_torque_nm{};  // u = angle_sign·τ (child +u, parent −u)

  std::size_t n_cells = 0;
  std::array<SimTK::MobilizedBodyIndex, kMaxCells> cell_body{};
  std::array<SimTK::Vec3, kMaxCells> cell_centre_B{};  // sphere centre, body frame
  std::array<bool, kMaxCells> cell_disabled{};         // the foot is welded: no contact
  std::array<double, kMaxCells> anchor_x_m{};          // friction anchor on the ground
  std::array<bool, kMaxCells> anchored{};              // anchor valid (cell was touching)
  ContactParams contact;

  bool external = false;
  SimTK::MobilizedBodyIndex external_body{};
  SimTK::Vec3 external_station_B{};
  SimTK::Vec3 external_force_G{};
};

/// Contact force of cell @p c in @p state (realized to Velocity).
CellContact cell_contact(const SimTK::SimbodyMatterSubsystem& matter, const RobotForceData& d, std::size_t c,
                         const SimTK::State& state);

/// After a step: move the friction anchors of slipping cells to the edge of the friction cone,
/// forget those of cells that left the ground. @p state realized to Velocity.
void update_anchors(const SimTK::SimbodyMatterSubsystem& matter, RobotForceData& d, const SimTK::State& state);

class RobotForcesImpl final : public SimTK::Force::Custom::Implementation {
 public:
  RobotForcesImpl(const SimTK::SimbodyMatterSubsystem& matter, const RobotForceData& data)
      : matter_(matter), data_(data) {}
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
  const RobotForceData& data_;
};

}  // namespace zmpctl::simbody
