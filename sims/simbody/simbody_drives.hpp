#pragma once
// The mechanics of a joint's drive in Simbody (model.hpp Actuator, items 6–7; sims/simbody/README.md
// "Drives"): a rotor body, its gear to the link, friction on the rotor side and, with a
// compliant transmission, the spring-damper with backlash between rotor and link. C++17 (it
// includes Simbody.h, see simbody_engine.hpp). Only built for joints with an "actuator" block: a
// robot without one never reaches this file.
//
// Coordinates: every quantity below is in engine hinge coordinates (q = child − parent, the
// mobility force u = angle_sign·τ); friction and the symmetric dead zone are odd functions, so
// angle_sign does not enter them. The rotor's coordinate θ_r is its angle in joint units; its
// mobilizer (GearedRotorImpl) turns the rotor body, which carries J_r itself, by N·θ_r: the kinetic
// energy ½·J_r·(ω_parent + N·θ̇_r)² is ½·N²·J_r·θ̇_r² on a fixed parent (the armature) plus the
// rotor's share of the parent's rotation, O(1/N) of the armature.
#include <Simbody.h>

#include <array>

#include "zmpctl/model.hpp"
#include "zmpctl/types/limits.hpp"

namespace zmpctl::simbody {

/// One joint's drive mechanics, all at the joint side except where said.
struct DriveJoint {
  bool present = false;    ///< the joint has an actuator block
  bool has_rotor = false;  ///< a rotor body exists (J_r > 0 or a compliant transmission)
  bool compliant = false;  ///< two-mass model (k > 0); else the rotor is geared rigidly (a constraint)
  double gear_ratio = 1.0;
  double coulomb_nm = 0.0;
  double stiction_nm = 0.0;
  double stiffness_nm_per_rad = 0.0;
  double damping_nms_per_rad = 0.0;
  double half_backlash_rad = 0.0;
  SimTK::MobilizedBodyIndex link{};   ///< the joint's child link (its Pin)
  SimTK::MobilizedBodyIndex rotor{};  ///< the rotor on the parent (when has_rotor)
};

/// The data the drive force element reads; owned by the engine.
struct DriveData {
  std::size_t n_joints = 0;
  std::array<DriveJoint, kMaxJoints> joint{};
  /// Drive torque u of a compliant joint (engine sign, joint side), held between writes; it acts on
  /// the rotor. Rigid joints keep receiving theirs on the link's Pin (the gear transmits it).
  std::array<double, kMaxJoints> rotor_torque_nm{};
  /// Below this rotor speed (joint side) Coulomb friction and stiction are a linear ramp.
  double friction_speed_radps = 1e-3;
};

/// Regularised Coulomb friction with breakaway stiction at rotor speed @p w (joint side): the
/// friction torque's magnitude g(|w|) with g(s) = τ_s·s/ω_ε for s ≤ ω_ε and
/// g(s) = τ_c + (τ_s − τ_c)·exp(1 − s/ω_ε) above (continuous at ω_ε, → τ_c within a few ω_ε);
/// returns −sign(w)·g(|w|). A load |τ| < τ_s is therefore held at the creep speed ω_ε·|τ|/τ_s.
double coulomb_friction_nm(double w, double coulomb_nm, double stiction_nm, double speed_radps) noexcept;

/// The transmission torque on the link (and −τ_t/N on the rotor, motor side) for the deflection
/// x = θ_r − θ_l and its rate: τ_t = k·dz(x) + c·ẋ outside the dead zone of total width
/// 2·half_backlash, 0 inside (model.hpp item 7).
double transmission_torque_nm(const DriveJoint& d, double x_rad, double xdot_radps) noexcept;

/// A rigid gear: the holonomic equation q_rotor − N·q_link = 0 between two mobilizers (the
/// constraint forces λ on the rotor and −N·λ on the link do no work). The drives use N = 1: the
/// ratio is in the rotor's mobilizer.
/// Cheaper than a CoordinateCoupler (no Function evaluation with temporary Vectors).
class GearCouplerImpl final : public SimTK::Constraint::Custom::Implementation {
 public:
  GearCouplerImpl(SimTK::SimbodyMatterSubsystem& matter, const SimTK::MobilizedBody& rotor,
                  const SimTK::MobilizedBody& link, double gear_ratio);
  Implementation* clone() const override { return new GearCouplerImpl(*this); }

  void calcPositionErrors(const SimTK::State& state,
                          const SimTK::Array_<SimTK::Transform, SimTK::ConstrainedBodyIndex>& X_AB,
                          const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& constrainedQ,
                          SimTK::Array_<SimTK::Real>& perr) const override;
  void calcPositionDotErrors(const SimTK::State& state,
                             const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& V_AB,
                             const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& constrainedQDot,
                             SimTK::Array_<SimTK::Real>& pverr) const override;
  void calcPositionDotDotErrors(const SimTK::State& state,
                                const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& A_AB,
                                const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& constrainedQDotDot,
                                SimTK::Array_<SimTK::Real>& paerr) const override;
  void addInPositionConstraintForces(const SimTK::State& state, const SimTK::Array_<SimTK::Real>& multipliers,
                                     SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& bodyForcesInA,
                                     SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qForces) const override;

 private:
  double n_;
};

/// The rotor's mobilizer on the parent: one coordinate θ_r (the rotor's angle in joint units), the
/// rotor turning N·θ_r about z relative to the parent (H = N·ẑ). Its generalised force is a
/// joint-side torque (τ·θ̇_r = (τ/N)·(N·θ̇_r): the motor-side torque is τ/N).
class GearedRotorImpl final : public SimTK::MobilizedBody::Custom::Implementation {
 public:
  GearedRotorImpl(SimTK::SimbodyMatterSubsystem& matter, double gear_ratio);
  Implementation* clone() const override { return new GearedRotorImpl(*this); }
  SimTK::Transform calcMobilizerTransformFromQ(const SimTK::State&, int nq, const SimTK::Real* q) const override;
  SimTK::SpatialVec multiplyByHMatrix(const SimTK::State&, int nu, const SimTK::Real* u) const override;
  void multiplyByHTranspose(const SimTK::State&, const SimTK::SpatialVec& F, int nu, SimTK::Real* f) const override;
  SimTK::SpatialVec multiplyByHDotMatrix(const SimTK::State&, int nu, const SimTK::Real* u) const override;
  void multiplyByHDotTranspose(const SimTK::State&, const SimTK::SpatialVec& F, int nu, SimTK::Real* f) const override;
  void setQToFitTransform(const SimTK::State&, const SimTK::Transform& X_FM, int nq, SimTK::Real* q) const override;
  void setUToFitVelocity(const SimTK::State&, const SimTK::SpatialVec& V_FM, int nu, SimTK::Real* u) const override;

 private:
  double n_;
};

/// Friction (Coulomb/stiction) on the rotor side, the compliant transmission and the drive torque
/// of compliant joints; viscous friction is a Force::MobilityLinearDamper per joint (build_drives).
class DriveForcesImpl final : public SimTK::Force::Custom::Implementation {
 public:
  DriveForcesImpl(const SimTK::SimbodyMatterSubsystem& matter, const DriveData& data) : matter_(matter), data_(data) {}
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
  /// ½·k·dz(x)² of every compliant transmission.
  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
  const DriveData& data_;
};

/// Add the drives of @p model to the system: for each joint with an actuator, a rotor body
/// (GearedRotorImpl on the parent at the anchor, inertia J_r, 1e-9 kg: the link masses already hold
/// the motors), the rigid gear or nothing (compliant), a MobilityLinearDamper of b (on the link's
/// Pin when rigid, on the rotor's coordinate when compliant), and one DriveForcesImpl for all. @p links: the
/// link bodies. Fills @p data, which must outlive the system.
void build_drives(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces, const RobotModel& model,
                  const std::array<SimTK::MobilizedBodyIndex, kMaxLinks>& links, double friction_speed_radps,
                  DriveData& data);

/// Put each rotor where its link is (θ_r = q, θ̇_r = q̇: rigid gear satisfied, compliant
/// transmission undeflected). @p state realized to at least Instance.
void place_rotors(const SimTK::SimbodyMatterSubsystem& matter, const DriveData& data, SimTK::State& state);

/// Encoder angle and rate of joint @p j in engine coordinates, joint units: the rotor's when the
/// transmission is compliant, else the link's.
double encoder_q(const SimTK::SimbodyMatterSubsystem& matter, const DriveData& data, std::size_t j,
                 const SimTK::State& state);
double encoder_u(const SimTK::SimbodyMatterSubsystem& matter, const DriveData& data, std::size_t j,
                 const SimTK::State& state);

}  // namespace zmpctl::simbody
