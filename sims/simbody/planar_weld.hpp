#pragma once
// A planar weld of one body to Ground as a SimTK Constraint::Custom: three holonomic equations
// (x and y of a station on the body, and the body's rotation about z), so that on a planar
// system it removes exactly three mobilities and is never redundant (a 3-D Constraint::Weld
// would add three identically-zero rows against the Planar/Pin tree). The target pose is set
// from the body's pose when the weld is switched on, so switching it on never violates the
// position constraint; only the velocity has to be made consistent (an impulse, see the backend).
#include <Simbody.h>

namespace zmpctl::simbody {

class PlanarWeldImpl final : public SimTK::Constraint::Custom::Implementation {
 public:
  /// @param station_B  the welded point on the body, in the body frame (the foot's sole centre)
  PlanarWeldImpl(SimTK::SimbodyMatterSubsystem& matter, const SimTK::MobilizedBody& body, const SimTK::Vec3& station_B);
  Implementation* clone() const override { return new PlanarWeldImpl(*this); }

  /// Fix the target at the body's current pose in @p state (realized to Position).
  void set_target_from(const SimTK::State& state, const SimTK::MobilizedBody& body);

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

  static constexpr int kGround = 0;  // ConstrainedBodyIndex of Ground
  static constexpr int kBody = 1;    // ConstrainedBodyIndex of the welded body

 private:
  // cos and sin of (ψ − ψ0) for the body's rotation matrix: ψ is the angle of the body's x
  // axis about z, ψ0 the target.
  void angle_error(const SimTK::Rotation& R, double& c, double& s) const;

  SimTK::Vec3 station_B_;
  double x0_ = 0.0, y0_ = 0.0;  // target of the station in Ground
  double c0_ = 1.0, s0_ = 0.0;  // cos ψ0, sin ψ0
};

}  // namespace zmpctl::simbody
