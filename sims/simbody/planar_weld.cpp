#include "planar_weld.hpp"

namespace zmpctl::simbody {

using namespace SimTK;

PlanarWeldImpl::PlanarWeldImpl(SimbodyMatterSubsystem& matter, const MobilizedBody& body, const Vec3& station_B)
    : Implementation(matter, 3, 0, 0), station_B_(station_B) {
  addConstrainedBody(matter.Ground());  // kGround
  addConstrainedBody(body);             // kBody
  setDisabledByDefault(true);
}

void PlanarWeldImpl::set_target_from(const State& state, const MobilizedBody& body) {
  const Transform& X = body.getBodyTransform(state);
  const Vec3 p = X * station_B_;
  x0_ = p[0];
  y0_ = p[1];
  c0_ = X.R().x()[0];  // x axis of the body in Ground: (cos ψ, sin ψ)
  s0_ = X.R().x()[1];
  const double n = std::sqrt(c0_ * c0_ + s0_ * s0_);
  c0_ /= n;
  s0_ /= n;
}

void PlanarWeldImpl::angle_error(const Rotation& R, double& c, double& s) const {
  const double ux = R.x()[0], uy = R.x()[1];
  c = ux * c0_ + uy * s0_;  // cos(ψ − ψ0)
  s = uy * c0_ - ux * s0_;  // sin(ψ − ψ0)
}

// perr = (x − x0, y − y0, sin(ψ − ψ0)): zero at the target, full rank near it.
void PlanarWeldImpl::calcPositionErrors(const State&, const Array_<Transform, ConstrainedBodyIndex>& X_AB,
                                        const Array_<Real, ConstrainedQIndex>&, Array_<Real>& perr) const {
  const Transform& X = X_AB[ConstrainedBodyIndex(kBody)];
  const Vec3 p = X * station_B_;
  double c = 0.0, s = 0.0;
  angle_error(X.R(), c, s);
  perr[0] = p[0] - x0_;
  perr[1] = p[1] - y0_;
  perr[2] = s;
}

// d/dt perr: station velocity, cos(ψ − ψ0)·ω_z.
void PlanarWeldImpl::calcPositionDotErrors(const State& state, const Array_<SpatialVec, ConstrainedBodyIndex>& V_AB,
                                           const Array_<Real, ConstrainedQIndex>&, Array_<Real>& pverr) const {
  const ConstrainedBodyIndex b(kBody);
  const Vec3 v = findStationVelocity(state, V_AB, b, station_B_);
  double c = 0.0, s = 0.0;
  angle_error(getBodyRotationFromState(state, b), c, s);
  pverr[0] = v[0];
  pverr[1] = v[1];
  pverr[2] = c * V_AB[b][0][2];
}

// d²/dt² perr: station acceleration, cos(ψ − ψ0)·α_z − sin(ψ − ψ0)·ω_z².
void PlanarWeldImpl::calcPositionDotDotErrors(const State& state, const Array_<SpatialVec, ConstrainedBodyIndex>& A_AB,
                                              const Array_<Real, ConstrainedQIndex>&, Array_<Real>& paerr) const {
  const ConstrainedBodyIndex b(kBody);
  const Vec3 a = findStationAcceleration(state, A_AB, b, station_B_);
  double c = 0.0, s = 0.0;
  angle_error(getBodyRotationFromState(state, b), c, s);
  const double w = getBodyAngularVelocityFromState(state, b)[2];
  paerr[0] = a[0];
  paerr[1] = a[1];
  paerr[2] = c * A_AB[b][0][2] - s * w * w;
}

// The forces of the multipliers are the transposed Jacobian of perr (as Simbody's built-in
// constraints: +λ on the follower body, −λ on the base).
void PlanarWeldImpl::addInPositionConstraintForces(const State& state, const Array_<Real>& multipliers,
                                                   Array_<SpatialVec, ConstrainedBodyIndex>& bodyForcesInA,
                                                   Array_<Real, ConstrainedQIndex>&) const {
  const ConstrainedBodyIndex b(kBody), g(kGround);
  const Transform& X = getBodyTransformFromState(state, b);
  double c = 0.0, s = 0.0;
  angle_error(X.R(), c, s);
  const Vec3 force(multipliers[0], multipliers[1], 0.0);
  const Vec3 torque(0.0, 0.0, c * multipliers[2]);
  addInStationForce(state, b, station_B_, force, bodyForcesInA);
  addInBodyTorque(state, b, torque, bodyForcesInA);
  addInStationForce(state, g, X * station_B_, -force, bodyForcesInA);
  addInBodyTorque(state, g, -torque, bodyForcesInA);
}

}  // namespace zmpctl::simbody
