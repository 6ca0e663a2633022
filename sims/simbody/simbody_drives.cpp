// C++17 translation unit (see simbody_engine.hpp): the drives' rotors, gears and forces.
#include "simbody_drives.hpp"

#include <algorithm>
#include <cmath>

namespace zmpctl::simbody {

using namespace SimTK;

double coulomb_friction_nm(double w, double coulomb_nm, double stiction_nm, double speed_radps) noexcept {
  if (stiction_nm <= 0.0 && coulomb_nm <= 0.0) return 0.0;
  const double s = std::fabs(w);
  // Linear ramp through zero (a viscous slope τ_s/ω_ε): what a smooth ODE can hold a load with.
  if (s <= speed_radps) return -stiction_nm * w / speed_radps;
  // Breakaway: from τ_s at ω_ε down to τ_c (a Stribeck drop with the same speed scale).
  const double g = coulomb_nm + (stiction_nm - coulomb_nm) * std::exp(1.0 - s / speed_radps);
  return w > 0.0 ? -g : g;
}

double transmission_torque_nm(const DriveJoint& d, double x_rad, double xdot_radps) noexcept {
  const double b = d.half_backlash_rad;
  if (x_rad > b) return d.stiffness_nm_per_rad * (x_rad - b) + d.damping_nms_per_rad * xdot_radps;
  if (x_rad < -b) return d.stiffness_nm_per_rad * (x_rad + b) + d.damping_nms_per_rad * xdot_radps;
  return 0.0;  // inside the free play: no contact of the gear teeth, no force, no damping
}

// ---------------------------------------------------------------------------------------------
// Rigid gear.

namespace {
constexpr double kRotorMassKg = 1e-9;
const ConstrainedMobilizerIndex kRotor(0), kLink(1);
const MobilizerQIndex kQ0(0);
}  // namespace

GearCouplerImpl::GearCouplerImpl(SimbodyMatterSubsystem& matter, const MobilizedBody& rotor, const MobilizedBody& link,
                                 double gear_ratio)
    : Implementation(matter, 1, 0, 0), n_(gear_ratio) {
  addConstrainedMobilizer(rotor);  // kRotor
  addConstrainedMobilizer(link);   // kLink
}

void GearCouplerImpl::calcPositionErrors(const State& state, const Array_<Transform, ConstrainedBodyIndex>&,
                                         const Array_<Real, ConstrainedQIndex>& q, Array_<Real>& perr) const {
  perr[0] = getOneQ(state, q, kRotor, kQ0) - n_ * getOneQ(state, q, kLink, kQ0);
}

void GearCouplerImpl::calcPositionDotErrors(const State& state, const Array_<SpatialVec, ConstrainedBodyIndex>&,
                                            const Array_<Real, ConstrainedQIndex>& qdot, Array_<Real>& pverr) const {
  pverr[0] = getOneQDot(state, qdot, kRotor, kQ0) - n_ * getOneQDot(state, qdot, kLink, kQ0);
}

void GearCouplerImpl::calcPositionDotDotErrors(const State& state, const Array_<SpatialVec, ConstrainedBodyIndex>&,
                                               const Array_<Real, ConstrainedQIndex>& qdotdot,
                                               Array_<Real>& paerr) const {
  paerr[0] = getOneQDotDot(state, qdotdot, kRotor, kQ0) - n_ * getOneQDotDot(state, qdotdot, kLink, kQ0);
}

// The transposed Jacobian of perr: λ on the rotor's coordinate, −N·λ on the link's.
void GearCouplerImpl::addInPositionConstraintForces(const State& state, const Array_<Real>& multipliers,
                                                    Array_<SpatialVec, ConstrainedBodyIndex>&,
                                                    Array_<Real, ConstrainedQIndex>& qForces) const {
  addInOneQForce(state, kRotor, kQ0, multipliers[0], qForces);
  addInOneQForce(state, kLink, kQ0, -n_ * multipliers[0], qForces);
}

// ---------------------------------------------------------------------------------------------
// Geared rotor mobilizer: the rotor's coordinate is its angle in joint units, θ_r; it turns
// N·θ_r relative to the parent. Exact motor kinematics with rates on the link's scale (a Pin in
// motor units has rates N times the link's, and the error control then took steps 2.3 times
// smaller on the armature pendulum).

GearedRotorImpl::GearedRotorImpl(SimbodyMatterSubsystem& matter, double gear_ratio)
    : Implementation(matter, 1, 1, 0), n_(gear_ratio) {}

Transform GearedRotorImpl::calcMobilizerTransformFromQ(const State&, int, const Real* q) const {
  return Transform(Rotation(n_ * q[0], ZAxis), Vec3(0.0));
}

SpatialVec GearedRotorImpl::multiplyByHMatrix(const State&, int, const Real* u) const {
  return SpatialVec(Vec3(0.0, 0.0, n_ * u[0]), Vec3(0.0));
}

void GearedRotorImpl::multiplyByHTranspose(const State&, const SpatialVec& F, int, Real* f) const {
  f[0] = n_ * F[0][2];
}

SpatialVec GearedRotorImpl::multiplyByHDotMatrix(const State&, int, const Real*) const {
  return SpatialVec(Vec3(0.0), Vec3(0.0));  // H is constant in F
}

void GearedRotorImpl::multiplyByHDotTranspose(const State&, const SpatialVec&, int, Real* f) const { f[0] = 0.0; }

void GearedRotorImpl::setQToFitTransform(const State&, const Transform& X_FM, int, Real* q) const {
  q[0] = std::atan2(X_FM.R().x()[1], X_FM.R().x()[0]) / n_;
}

void GearedRotorImpl::setUToFitVelocity(const State&, const SpatialVec& V_FM, int, Real* u) const {
  u[0] = V_FM[0][2] / n_;
}

// ---------------------------------------------------------------------------------------------
// Forces.

void DriveForcesImpl::calcForce(const State& state, Vector_<SpatialVec>&, Vector_<Vec3>&,
                                Vector& mobilityForces) const {
  const DriveData& d = data_;
  for (std::size_t j = 0; j < d.n_joints; ++j) {
    const DriveJoint& dj = d.joint[j];
    if (!dj.present) continue;
    const MobilizedBody& link = matter_.getMobilizedBody(dj.link);
    if (!dj.compliant) {
      // Rigid: the rotor turns with the link, friction acts on the joint coordinate.
      const double f =
          coulomb_friction_nm(link.getOneU(state, 0), dj.coulomb_nm, dj.stiction_nm, d.friction_speed_radps);
      if (f != 0.0) link.applyOneMobilityForce(state, MobilizerUIndex(0), f, mobilityForces);
      continue;
    }
    // Two-mass model: the rotor's coordinate is θ_r in joint units, so joint-side torques are its
    // generalised forces (the gear's 1/N at the motor is in its mobilizer, GearedRotorImpl).
    const MobilizedBody& rotor = matter_.getMobilizedBody(dj.rotor);
    const double th_r = rotor.getOneQ(state, 0), w_r = rotor.getOneU(state, 0);
    const double tau_t = transmission_torque_nm(dj, th_r - link.getOneQ(state, 0), w_r - link.getOneU(state, 0));
    const double friction = coulomb_friction_nm(w_r, dj.coulomb_nm, dj.stiction_nm, d.friction_speed_radps);
    rotor.applyOneMobilityForce(state, MobilizerUIndex(0), d.rotor_torque_nm[j] + friction - tau_t, mobilityForces);
    link.applyOneMobilityForce(state, MobilizerUIndex(0), tau_t, mobilityForces);
  }
}

Real DriveForcesImpl::calcPotentialEnergy(const State& state) const {
  const DriveData& d = data_;
  Real energy = 0.0;
  for (std::size_t j = 0; j < d.n_joints; ++j) {
    const DriveJoint& dj = d.joint[j];
    if (!dj.present || !dj.compliant) continue;
    const double x =
        matter_.getMobilizedBody(dj.rotor).getOneQ(state, 0) - matter_.getMobilizedBody(dj.link).getOneQ(state, 0);
    const double e = std::fabs(x) > dj.half_backlash_rad ? std::fabs(x) - dj.half_backlash_rad : 0.0;
    energy += 0.5 * dj.stiffness_nm_per_rad * e * e;
  }
  return energy;
}

// ---------------------------------------------------------------------------------------------
// Construction.

void build_drives(SimbodyMatterSubsystem& matter, GeneralForceSubsystem& forces, const RobotModel& model,
                  const std::array<MobilizedBodyIndex, kMaxLinks>& links, double friction_speed_radps,
                  DriveData& data) {
  data.n_joints = model.joints().size();
  data.friction_speed_radps = friction_speed_radps;
  data.rotor_torque_nm.fill(0.0);
  for (std::size_t j = 0; j < data.n_joints; ++j) {
    const Joint& joint = model.joints()[j];
    DriveJoint& dj = data.joint[j];
    dj = DriveJoint{};
    if (!joint.has_actuator) continue;
    const Actuator& a = joint.actuator;
    dj.present = true;
    dj.compliant = a.compliant();
    dj.has_rotor = dj.compliant || a.rotor_inertia_kgm2 > 0.0;
    dj.gear_ratio = a.gear_ratio;
    dj.coulomb_nm = a.coulomb_nm;
    dj.stiction_nm = std::max(a.stiction_nm, a.coulomb_nm);  // "read as τ_c when absent"
    dj.stiffness_nm_per_rad = a.stiffness_nm_per_rad;
    dj.damping_nms_per_rad = a.damping_nms_per_rad;
    dj.half_backlash_rad = 0.5 * a.backlash_rad;
    dj.link = links[joint.child];
    MobilizedBody& parent = matter.updMobilizedBody(links[joint.parent]);
    const MobilizedBody& link = matter.getMobilizedBody(dj.link);
    if (dj.has_rotor) {
      // The rotor's frame sits at the anchor, J_r about its axis (the other two moments equal: any
      // valid inertia does in the plane). The motor's mass is in the parent link's already; SimTK
      // refuses inertia without mass, so the rotor gets kRotorMassKg at the axis (it moves with
      // the parent: 1e-9 kg more on the parent, no new degree of freedom).
      const double jr = a.rotor_inertia_kgm2;
      const Body::Rigid body(MassProperties(kRotorMassKg, Vec3(0.0), Inertia(jr, jr, jr)));
      MobilizedBody::Custom rotor(parent, new GearedRotorImpl(matter, a.gear_ratio),
                                  Transform(Vec3(joint.anchor_m.x, joint.anchor_m.y, 0.0)), body, Transform());
      dj.rotor = rotor.getMobilizedBodyIndex();
      // θ_r − q = 0: the rotor's coordinate is already in joint units (the gear is its mobilizer).
      if (!dj.compliant) Constraint::Custom gear(new GearCouplerImpl(matter, rotor, link, 1.0));
    }
    // Viscous friction b·θ̇_r at the joint side: on the rotor's coordinate (joint units) when compliant.
    if (a.viscous_nms_per_rad > 0.0) {
      if (dj.compliant)
        Force::MobilityLinearDamper(forces, matter.getMobilizedBody(dj.rotor), MobilizerUIndex(0),
                                    a.viscous_nms_per_rad);
      else Force::MobilityLinearDamper(forces, link, MobilizerUIndex(0), a.viscous_nms_per_rad);
    }
  }
  Force::Custom(forces, new DriveForcesImpl(matter, data));
}

void place_rotors(const SimbodyMatterSubsystem& matter, const DriveData& data, State& state) {
  for (std::size_t j = 0; j < data.n_joints; ++j) {
    const DriveJoint& dj = data.joint[j];
    if (!dj.has_rotor) continue;
    const MobilizedBody& link = matter.getMobilizedBody(dj.link);
    const MobilizedBody& rotor = matter.getMobilizedBody(dj.rotor);
    rotor.setOneQ(state, 0, link.getOneQ(state, 0));
    rotor.setOneU(state, 0, link.getOneU(state, 0));
  }
}

double encoder_q(const SimbodyMatterSubsystem& matter, const DriveData& data, std::size_t j, const State& state) {
  const DriveJoint& dj = data.joint[j];
  if (dj.compliant) return matter.getMobilizedBody(dj.rotor).getOneQ(state, 0);
  return matter.getMobilizedBody(dj.link).getOneQ(state, 0);
}

double encoder_u(const SimbodyMatterSubsystem& matter, const DriveData& data, std::size_t j, const State& state) {
  const DriveJoint& dj = data.joint[j];
  if (dj.compliant) return matter.getMobilizedBody(dj.rotor).getOneU(state, 0);
  return matter.getMobilizedBody(dj.link).getOneU(state, 0);
}

}  // namespace zmpctl::simbody
