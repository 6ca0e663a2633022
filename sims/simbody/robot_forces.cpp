#include "robot_forces.hpp"

#include <algorithm>
#include <cmath>

namespace zmpctl::simbody {

using namespace SimTK;

CellContact cell_contact(const SimbodyMatterSubsystem& matter, const RobotForceData& d, std::size_t c,
                         const State& state) {
  CellContact out;
  if (d.cell_disabled[c]) return out;
  const MobilizedBody& body = matter.getMobilizedBody(d.cell_body[c]);
  const ContactParams& p = d.contact;
  const Vec3 centre = body.findStationLocationInGround(state, d.cell_centre_B[c]);
  const double r = p.sphere_radius_m;
  const double depth = r - centre[1];  // δ: penetration of the sphere into y < 0
  out.point_G = Vec3(centre[0], centre[1] - r, 0.0);
  out.slip_x_m = out.point_G[0];
  if (!(depth > 0.0)) return out;
  // Velocity of the body's material point at the contact: v_centre + ω × (−r ŷ).
  const Vec3 vc = body.findStationVelocityInGround(state, d.cell_centre_B[c]);
  const double w = body.getBodyAngularVelocity(state)[2];
  const double vx = vc[0] + w * r, vy = vc[1];
  const double normal = p.stiffness_n_per_m * depth - p.damping_ns_per_m * vy;
  if (!(normal > 0.0)) return out;  // separating faster than the spring pushes: no pull
  out.touching = true;
  out.normal_n = normal;
  const double limit = p.mu * normal;
  const double anchor = d.anchored[c] ? d.anchor_x_m[c] : out.point_G[0];
  const double ft = -p.friction_stiffness_n_per_m * (out.point_G[0] - anchor) - p.friction_damping_ns_per_m * vx;
  out.friction_n = std::clamp(ft, -limit, limit);
  return out;
}

void update_anchors(const SimbodyMatterSubsystem& matter, RobotForceData& d, const State& state) {
  for (std::size_t c = 0; c < d.n_cells; ++c) {
    const CellContact k = cell_contact(matter, d, c, state);
    if (!k.touching) {
      d.anchored[c] = false;
      continue;
    }
    if (!d.anchored[c]) {
      d.anchor_x_m[c] = k.slip_x_m;
      d.anchored[c] = true;
      continue;
    }
    // Stick spring beyond the cone: slide the anchor so that k_t |x − a| = μ N.
    const double stretch = k.slip_x_m - d.anchor_x_m[c];
    const double max_stretch = d.contact.mu * k.normal_n / d.contact.friction_stiffness_n_per_m;
    if (std::fabs(stretch) > max_stretch) d.anchor_x_m[c] = k.slip_x_m - std::copysign(max_stretch, stretch);
  }
}

void RobotForcesImpl::calcForce(const State& state, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&,
                                Vector& mobilityForces) const {
  const RobotForceData& d = data_;
  for (std::size_t j = 0; j < d.n_joints; ++j)
    if (d.hinge_torque_nm[j] != 0.0)
      matter_.getMobilizedBody(d.joint_child[j])
          .applyOneMobilityForce(state, MobilizerUIndex(0), d.hinge_torque_nm[j], mobilityForces);
  if (d.external) {
    const MobilizedBody& b = matter_.getMobilizedBody(d.external_body);
    b.applyForceToBodyPoint(state, d.external_station_B, d.external_force_G, bodyForces);
  }
  for (std::size_t c = 0; c < d.n_cells; ++c) {
    const CellContact k = cell_contact(matter_, d, c, state);
    if (!k.touching) continue;
    const MobilizedBody& b = matter_.getMobilizedBody(d.cell_body[c]);
    const Vec3 station_B = ~b.getBodyTransform(state) * k.point_G;
    b.applyForceToBodyPoint(state, station_B, Vec3(k.friction_n, k.normal_n, 0.0), bodyForces);
  }
}

}  // namespace zmpctl::simbody
